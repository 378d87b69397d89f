/* Verification: the multibody (ODE + implicit added mass) and single-body
 * (one composite rigid body, exact 6x6 M + A, ARKODE) formulations of the same
 * barge with a rigidly joined tower and a full added-mass matrix with
 * surge-pitch coupling (A15 != 0) must give the same 200 s coupled
 * surge-pitch decay within 0.5 % RMS (Done-when 4 of the core issue). The
 * barge figures are the ITI Energy barge's (mass, inertia, CM) with
 * round-number hydro coefficients of the right size; the tower carries the
 * NREL 5-MW tower and rotor-nacelle masses lumped in one body. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

static hd_model *barge_model(const char *formulation, double dt, const char *fixed) {
  return tu_model(
      "simulation: {dt: %.17g, duration: 200, formulation: %s, fixed_joints: %s}\n"
      "environment: {rho: 1025, g: 9.80665}\n"
      "bodies:\n"
      "  - name: barge\n"
      "    mass: 5.452e6\n"
      "    center_of_mass: [0, 0, -0.281768]\n"
      "    inertia: [7.269e8, 7.269e8, 1.4539e9]\n"
      "    initial_displacement: [4.0, 0, 0, 0, 3.0, 0]\n"
      "    hydro:\n"
      "      reference_point: [0, 0, 0]\n"
      "      stiffness: [[8.0e4, 0, 0, 0, 0, 0],\n"
      "                  [0, 8.0e4, 0, 0, 0, 0],\n"
      "                  [0, 0, 1.608e7, 0, 0, 0],\n"
      "                  [0, 0, 0, 2.8e9, 0, 0],\n"
      "                  [0, 0, 0, 0, 2.8e9, 0],\n"
      "                  [0, 0, 0, 0, 0, 2.0e8]]\n"
      "      added_mass: [[7.491e5, 0, 0, 0, -2.5e6, 0],\n"
      "                   [0, 7.491e5, 0, 2.5e6, 0, 0],\n"
      "                   [0, 0, 1.863e7, 0, 0, 0],\n"
      "                   [0, 2.5e6, 0, 1.260e9, 0, 0],\n"
      "                   [-2.5e6, 0, 0, 0, 1.260e9, 0],\n"
      "                   [0, 0, 0, 0, 0, 1.181e8]]\n"
      "      linear_damping: [1.0e5, 1.0e5, 1.0e6, 2.0e8, 2.0e8, 1.0e7]\n"
      "      constant_force: [0, 0, %.17g, 0, 0, 0]\n"
      "  - name: tower\n"
      "    mass: 6.9746e5\n"
      "    center_of_mass: [0, 0, 64.0]\n"
      "    inertia: [6.0e8, 6.0e8, 4.0e7]\n"
      "joints:\n"
      "  - {name: tower_base, type: fixed, body1: barge, body2: tower}\n",
      dt, formulation, fixed, (5.452e6 + 6.9746e5) * 9.80665);
}

static int record(const hd_model *m, double *surge, double *pitch, int cap) {
  hd_sim *s = tu_sim(m);
  long steps = lround(m->duration / m->dt);
  int n = 0;
  for (long k = 0; k <= steps && n < cap; k++) {
    double q[6];
    hd_sim_body_displacement(s, 0, q);
    surge[n] = q[0];
    pitch[n++] = q[4];
    if (k < steps) assert_int_equal(hd_sim_step(s), 0);
  }
  hd_sim_destroy(s);
  return n;
}

static void compare(double dt, const char *fixed, double *rms_surge, double *rms_pitch) {
  int cap = (int)(200 / dt) + 2;
  double *sm = malloc(sizeof(double) * cap), *pm = malloc(sizeof(double) * cap);
  double *ss = malloc(sizeof(double) * cap), *ps = malloc(sizeof(double) * cap);
  hd_model *mm = barge_model("multibody", dt, fixed), *ms = barge_model("single-body", dt, "weld");
  int n = record(mm, sm, pm, cap), ns = record(ms, ss, ps, cap);
  assert_int_equal(n, ns);
  *rms_surge = tu_rel_rms(sm, ss, n);
  *rms_pitch = tu_rel_rms(pm, ps, n);
  printf("fixed joints %s, dt %.5f s: multibody vs single-body relative RMS: surge %.2e, pitch %.2e\n",
         fixed, dt, *rms_surge, *rms_pitch);
  free(sm);
  free(pm);
  free(ss);
  free(ps);
  hd_model_free(mm);
  hd_model_free(ms);
}

static void barge_tower(const char *fixed) {
  double rs, rp;
  compare(0.0125, fixed, &rs, &rp);
  assert_true(rs < 5e-3);
  assert_true(rp < 5e-3);
  /* Halving dt must bring the multibody path closer: it converges. */
  double rs2, rp2;
  compare(0.00625, fixed, &rs2, &rp2);
  assert_true(rs2 < rs && rp2 < rp);
}

/* The tower welded into the barge's ODE body, and held by an ODE fixed joint. */
static void test_barge_tower_welded(void **state) { barge_tower("weld"); }
static void test_barge_tower_joint(void **state) { barge_tower("constraint"); }

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_barge_tower_welded),
      cmocka_unit_test(test_barge_tower_joint),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
