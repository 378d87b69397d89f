/* Verification: implicit added mass far above the body's own mass
 * (Done-when 3 of the core issue). A light "water piston" whose heave added
 * mass is 1000 times its mass carries a tower through a fixed joint. A lagged
 * added-mass force is unstable here; the implicit probe-and-solve scheme must
 * decay stably, with the period of 2 pi sqrt((m_piston + m_tower + A33)/C33)
 * and the same history as the single-body (ARKODE) formulation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

#define MP 1000.0   /* piston mass, kg */
#define MT 500.0    /* tower mass, kg */
#define A33 1.0e6   /* 1000 x MP */
#define C33 1.0e5
#define G 9.80665

static hd_model *piston_model(const char *formulation, double dt, double duration,
                              const char *disp, const char *fixed) {
  return tu_model(
      "simulation: {dt: %.17g, duration: %.17g, formulation: %s, fixed_joints: %s}\n"
      "environment: {g: %.17g}\n"
      "bodies:\n"
      "  - name: piston\n"
      "    mass: %.17g\n"
      "    inertia: [1000, 1000, 1000]\n"
      "    initial_displacement: %s\n"
      "    hydro:\n"
      "      stiffness: [0, 0, %.17g, 2.0e6, 2.0e6, 0]\n"
      "      added_mass: [1.0e6, 1.0e6, %.17g, 1.0e6, 1.0e6, 1.0e6]\n"
      "      constant_force: [0, 0, %.17g, 0, 0, 0]\n"
      "  - name: tower\n"
      "    mass: %.17g\n"
      "    center_of_mass: [0, 0, 10]\n"
      "    inertia: [16667, 16667, 100]\n"
      "joints:\n"
      "  - {name: base, type: fixed, body1: piston, body2: tower}\n",
      dt, duration, formulation, fixed, G, MP, disp, C33, A33, (MP + MT) * G, MT);
}

/* Run a scene and record channel `dof` (0..5) of the piston. */
static int record(hd_model *m, int dof, double *t, double *y, int cap) {
  hd_sim *s = tu_sim(m);
  int n = 0;
  long steps = lround(m->duration / m->dt);
  for (long k = 0; k <= steps && n < cap; k++) {
    double q[6];
    hd_sim_body_displacement(s, 0, q);
    t[n] = hd_sim_time(s);
    y[n++] = q[dof];
    if (k < steps) assert_int_equal(hd_sim_step(s), 0);
  }
  hd_sim_destroy(s);
  return n;
}

/* fixed: "weld" (one ODE body) or "constraint" (an ODE fixed joint). */
static void heavy_piston_heave(const char *fixed) {
  double T = 2 * M_PI * sqrt((MP + MT + A33) / C33);
  double dt = T / 200, dur = 20 * T + 1;
  int cap = 5000;
  double *t = malloc(sizeof(double) * cap), *ym = malloc(sizeof(double) * cap);
  double *ts = malloc(sizeof(double) * cap), *ys = malloc(sizeof(double) * cap);
  hd_model *mm = piston_model("multibody", dt, dur, "[0, 0, 0.2, 0, 0, 0]", fixed);
  hd_model *ms = piston_model("single-body", dt, dur, "[0, 0, 0.2, 0, 0, 0]", "weld");
  int n = record(mm, 2, t, ym, cap);
  int ns = record(ms, 2, ts, ys, cap);
  assert_int_equal(n, ns);

  double peak = 0;
  for (int i = 0; i < n; i++) peak = fmax(peak, fabs(ym[i]));
  printf("fixed joints %s, A33/M = %.0f: peak |heave| over 20 periods %.6f m (initial 0.2 m)\n", fixed,
         A33 / MP, peak);
  assert_true(peak < 0.2 * 1.001);

  double up[64];
  int nup = tu_upcrossings(t, ym, n, up, 64);
  assert_true(nup >= 20);
  double Tm = (up[19] - up[0]) / 19;
  nup = tu_upcrossings(ts, ys, ns, up, 64);
  double Ts = (up[19] - up[0]) / 19;
  printf("heave period: analytic %.5f s, multibody %.5f s (%.2e), single-body %.5f s (%.2e)\n", T, Tm,
         fabs(Tm - T) / T, Ts, fabs(Ts - T) / T);
  assert_true(fabs(Tm - T) / T < 5e-3);
  assert_true(fabs(Ts - T) / T < 5e-3);
  assert_true(fabs(Tm - Ts) / Ts < 5e-3);
  double rms = tu_rel_rms(ym, ys, n);
  printf("heave multibody vs single-body relative RMS difference %.2e\n", rms);
  assert_true(rms < 5e-3);
  free(t);
  free(ym);
  free(ts);
  free(ys);
  hd_model_free(mm);
  hd_model_free(ms);
}

/* Rotation with the tower's CM 10 m above the piston couples surge and
 * pitch through the joint; the rotational added mass is 1000 x the piston's
 * inertia. The two formulations must agree. */
static void heavy_piston_pitch(const char *fixed) {
  double dt = 0.02, dur = 100;
  int cap = 6000;
  double *t = malloc(sizeof(double) * cap), *ym = malloc(sizeof(double) * cap);
  double *ys = malloc(sizeof(double) * cap);
  hd_model *mm = piston_model("multibody", dt, dur, "[0, 0, 0, 0, 3, 0]", fixed);
  hd_model *ms = piston_model("single-body", dt, dur, "[0, 0, 0, 0, 3, 0]", "weld");
  int n = record(mm, 4, t, ym, cap);
  int ns = record(ms, 4, t, ys, cap);
  assert_int_equal(n, ns);
  double peak = 0;
  for (int i = 0; i < n; i++) peak = fmax(peak, fabs(ym[i]));
  double rms = tu_rel_rms(ym, ys, n);
  printf("fixed joints %s, pitch: peak %.4f deg (initial 3), multibody vs single-body relative RMS %.2e\n",
         fixed, peak * 180 / M_PI, rms);
  assert_true(peak * 180 / M_PI < 3.0 * 1.01);
  assert_true(rms < 5e-3);
  free(t);
  free(ym);
  free(ys);
  hd_model_free(mm);
  hd_model_free(ms);
}

static void test_heavy_piston_heave_welded(void **state) { heavy_piston_heave("weld"); }
static void test_heavy_piston_heave_joint(void **state) { heavy_piston_heave("constraint"); }
static void test_heavy_piston_pitch_welded(void **state) { heavy_piston_pitch("weld"); }
static void test_heavy_piston_pitch_joint(void **state) { heavy_piston_pitch("constraint"); }

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_heavy_piston_heave_welded),
      cmocka_unit_test(test_heavy_piston_heave_joint),
      cmocka_unit_test(test_heavy_piston_pitch_welded),
      cmocka_unit_test(test_heavy_piston_pitch_joint),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
