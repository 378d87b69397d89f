/* Verification of hinge and slider joints with their springs, driven by a
 * short controller kick and then left free. Independent answers:
 *   torsional oscillator on a hinge through the CM:  T = 2 pi sqrt(I / k)
 *   compound pendulum (small swing):                  T = 2 pi sqrt((I + m l^2) / (m g l))
 *   water piston on a vertical slider, A33 = 1000 m:  T = 2 pi sqrt((m + A33) / k) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

typedef struct kick { double until; double w[6]; } kick;

static int kicker(hd_sim *s, double t, void *user) {
  const kick *k = user;
  double zero[6] = {0};
  return hd_sim_set_command_wrench(s, 0, t < k->until ? k->w : zero);
}

/* Period of DOF `dof` of body 0 after the kick, from up-crossings of its
 * value minus its mean over the free part. */
static double free_period(hd_model *m, kick *k, int dof) {
  hd_sim *s = tu_sim(m);
  hd_sim_set_controller(s, kicker, k, 0);
  long steps = lround(m->duration / m->dt);
  double *t = malloc(sizeof(double) * steps), *y = malloc(sizeof(double) * steps);
  int n = 0;
  double mean = 0;
  for (long i = 0; i < steps; i++) {
    assert_int_equal(hd_sim_step(s), 0);
    if (hd_sim_time(s) < k->until + 1.0) continue;
    double q[6];
    hd_sim_body_displacement(s, 0, q);
    t[n] = hd_sim_time(s);
    y[n] = q[dof];
    mean += y[n++];
  }
  mean /= n;
  for (int i = 0; i < n; i++) y[i] -= mean;
  double up[256];
  int nu = tu_upcrossings(t, y, n, up, 256);
  assert_true(nu >= 5);
  double T = (up[nu - 1] - up[0]) / (nu - 1);
  free(t);
  free(y);
  hd_sim_destroy(s);
  return T;
}

static void test_torsion_hinge(void **state) {
  double I = 2.0e4, k = 8.0e4, T = 2 * M_PI * sqrt(I / k);
  hd_model *m = tu_model(
      "simulation: {dt: %.17g, duration: 40}\n"
      "environment: {g: 0}\n"
      "bodies:\n"
      "  - {name: wheel, mass: 100, inertia: [1e4, %.17g, 1e4]}\n"
      "joints:\n"
      "  - {type: hinge, body1: world, body2: wheel, anchor: [0, 0, 0], axis: [0, 1, 0], stiffness: %.17g}\n",
      T / 200, I, k);
  kick kk = {0.3, {0, 0, 0, 0, 2.0e3, 0}};
  double Tm = free_period(m, &kk, 4);
  printf("torsion hinge: T analytic %.6f s, simulated %.6f s (%.2e)\n", T, Tm, fabs(Tm - T) / T);
  assert_true(fabs(Tm - T) / T < 5e-3);
  hd_model_free(m);
}

static void test_pendulum(void **state) {
  double mass = 500, l = 5, Iyy = 200, g = 9.80665;
  double T = 2 * M_PI * sqrt((Iyy + mass * l * l) / (mass * g * l));
  hd_model *m = tu_model(
      "simulation: {dt: %.17g, duration: 60}\n"
      "environment: {g: %.17g}\n"
      "bodies:\n"
      "  - {name: bob, mass: %.17g, center_of_mass: [0, 0, %.17g], inertia: [200, %.17g, 200]}\n"
      "joints:\n"
      "  - {type: hinge, body1: world, body2: bob, anchor: [0, 0, 0], axis: [0, 1, 0]}\n",
      T / 200, g, mass, -l, Iyy);
  /* A 0.2 s push of 100 N m gives a swing of about 0.5 degree. */
  kick kk = {0.2, {0, 0, 0, 0, 100.0, 0}};
  double Tm = free_period(m, &kk, 4);
  printf("pendulum: T analytic %.6f s, simulated %.6f s (%.2e)\n", T, Tm, fabs(Tm - T) / T);
  assert_true(fabs(Tm - T) / T < 5e-3);
  hd_model_free(m);
}

static void test_piston_slider(void **state) {
  double mass = 1000, A33 = 1.0e6, k = 2.0e5, T = 2 * M_PI * sqrt((mass + A33) / k);
  hd_model *m = tu_model(
      "simulation: {dt: %.17g, duration: 300}\n"
      "environment: {g: 0}\n"
      "bodies:\n"
      "  - name: piston\n"
      "    mass: %.17g\n"
      "    inertia: [100, 100, 100]\n"
      "    hydro:\n"
      "      added_mass: [1.0e6, 1.0e6, %.17g, 1.0e5, 1.0e5, 1.0e5]\n"
      "joints:\n"
      "  - {type: slider, body1: world, body2: piston, axis: [0, 0, 1], stiffness: %.17g}\n",
      T / 200, mass, A33, k);
  kick kk = {1.0, {0, 0, 1.0e4, 0, 0, 0}};
  double Tm = free_period(m, &kk, 2);
  printf("piston on slider, A33/m = %.0f: T analytic %.6f s, simulated %.6f s (%.2e)\n", A33 / mass, T, Tm,
         fabs(Tm - T) / T);
  assert_true(fabs(Tm - T) / T < 5e-3);
  hd_model_free(m);
}

/* Damped torsion about a hinge, held by the world or by a very heavy free
 * body (joint between two ODE bodies): the free decay's logarithmic
 * decrement is 2 pi zeta / sqrt(1 - zeta^2), zeta = c / (2 sqrt(k I)). */
static void damped_hinge(int between_bodies) {
  double I = 2.0e4, k = 8.0e4, zeta = 0.05, c = 2 * zeta * sqrt(k * I), wn = sqrt(k / I);
  double Td = 2 * M_PI / (wn * sqrt(1 - zeta * zeta));
  hd_model *m = between_bodies
      ? tu_model("simulation: {dt: %.17g, duration: 30}\n"
                 "environment: {g: 0}\n"
                 "bodies:\n"
                 "  - {name: wheel, mass: 100, inertia: [1e4, %.17g, 1e4]}\n"
                 "  - {name: hub, mass: 1e9, inertia: [1e14, 1e14, 1e14]}\n"
                 "joints:\n"
                 "  - {type: hinge, body1: hub, body2: wheel, axis: [0, 1, 0], stiffness: %.17g, damping: %.17g}\n",
                 Td / 400, I, k, c)
      : tu_model("simulation: {dt: %.17g, duration: 30}\n"
                 "environment: {g: 0}\n"
                 "bodies:\n"
                 "  - {name: wheel, mass: 100, inertia: [1e4, %.17g, 1e4]}\n"
                 "joints:\n"
                 "  - {type: hinge, body1: world, body2: wheel, axis: [0, 1, 0], stiffness: %.17g, damping: %.17g}\n",
                 Td / 400, I, k, c);
  kick kk = {0.1, {0, 0, 0, 0, 5.0e3, 0}};
  hd_sim *s = tu_sim(m);
  hd_sim_set_controller(s, kicker, &kk, 0);
  long steps = lround(m->duration / m->dt);
  double peaks[64], prev = 0, prev2 = 0;
  int np = 0;
  for (long i = 0; i < steps; i++) {
    assert_int_equal(hd_sim_step(s), 0);
    double q[6];
    hd_sim_body_displacement(s, 0, q);
    if (hd_sim_time(s) > 1.0 && prev > prev2 && prev > q[4] && np < 64) peaks[np++] = prev;
    prev2 = prev;
    prev = q[4];
  }
  assert_true(np >= 4);
  double delta = log(peaks[0] / peaks[3]) / 3, expect = 2 * M_PI * zeta / sqrt(1 - zeta * zeta);
  printf("damped hinge (%s): log decrement %.5f, analytic %.5f (%.2e)\n", between_bodies ? "two bodies" : "world",
         delta, expect, fabs(delta / expect - 1));
  assert_true(fabs(delta / expect - 1) < 1e-2);
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_damped_hinge_world(void **state) { damped_hinge(0); }
static void test_damped_hinge_bodies(void **state) { damped_hinge(1); }

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_torsion_hinge),
      cmocka_unit_test(test_pendulum),
      cmocka_unit_test(test_piston_slider),
      cmocka_unit_test(test_damped_hinge_world),
      cmocka_unit_test(test_damped_hinge_bodies),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
