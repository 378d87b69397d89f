/* Verification of the relative-velocity viscous drag (hydro.drag).
 * Independent answers: 1/2 rho Cd A U^2 in a steady current; the same law on
 * deep-water Airy particle velocities (with Wheeler stretching) computed
 * here; and the closed-form coast-down v(t) = v0 / (1 + c v0 t / (m + A)). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

#define RHO 1025.0
#define AREA 180.0
#define CD 1.0

static void test_current_on_fixed_body(void **state) {
  hd_model *m = tu_model(
      "simulation: {dt: 0.01, duration: 1}\n"
      "environment: {rho: %g, current: [1.5, 0]}\n"
      "bodies:\n"
      "  - name: pile\n"
      "    mass: 1000\n"
      "    inertia: [1, 1, 1]\n"
      "    hydro: {drag: [{point: [0, 0, -2], area: [%g, %g, 0], cd: [%g, %g, 0]}]}\n"
      "joints: [{type: fixed, body1: world, body2: pile}]\n",
      RHO, AREA, AREA, CD, CD);
  hd_sim *s = tu_sim(m);
  for (int k = 0; k < 10; k++) assert_int_equal(hd_sim_step(s), 0);
  double F = 0.5 * RHO * CD * AREA * 1.5 * 1.5;
  double fx = hd_sim_channel_value(s, hd_sim_channel_index(s, "PtfmDragFxi"));
  double my = hd_sim_channel_value(s, hd_sim_channel_index(s, "PtfmDragMyi"));
  printf("current 1.5 m/s: drag %.6e N (expected %.6e), moment about origin %.6e N m (expected %.6e)\n", fx, F,
         my, -2 * F);
  assert_true(fabs(fx - F) < 1e-9 * F);
  assert_true(fabs(my + 2 * F) < 1e-9 * F);
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_waves_on_fixed_body(void **state) {
  double H = 2, T = 8, g = 9.80665, w = 2 * M_PI / T, k = w * w / g, z = -2; /* deep: tanh(kh) = 1 */
  hd_model *m = tu_model(
      "simulation: {dt: 0.05, duration: 40}\n"
      "environment: {rho: %g, g: %.17g, water_depth: 5000}\n"
      "waves: {type: regular, height: %g, period: %g}\n"
      "bodies:\n"
      "  - name: pile\n"
      "    mass: 1000\n"
      "    inertia: [1, 1, 1]\n"
      "    hydro: {drag: [{point: [0, 0, %g], area: [%g, %g, 0], cd: [%g, %g, 0]}]}\n"
      "joints: [{type: fixed, body1: world, body2: pile}]\n",
      RHO, g, H, T, z, AREA, AREA, CD, CD);
  hd_sim *s = tu_sim(m);
  int ch = hd_sim_channel_index(s, "PtfmDragFxi");
  double worst = 0, peak = 0;
  for (int n = 0; n < 800; n++) {
    double t = hd_sim_time(s), eta = H / 2 * cos(w * t);
    /* Deep water (kh ~ 300), Wheeler stretching z' = (z - eta) h / (h + eta). */
    double zs = (z - eta) * 5000 / (5000 + eta);
    double u = H / 2 * w * exp(k * zs) * cos(w * t);
    double F = 0.5 * RHO * CD * AREA * fabs(u) * u;
    worst = fmax(worst, fabs(hd_sim_channel_value(s, ch) - F));
    peak = fmax(peak, fabs(F));
    assert_int_equal(hd_sim_step(s), 0);
  }
  printf("regular wave drag: peak %.4e N, max deviation from the closed form %.2e N\n", peak, worst);
  assert_true(worst < 1e-6 * peak);
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_coast_down(void **state) {
  double mass = 2.0e5, A11 = 5.0e4, v0 = 2.0, c = 0.5 * RHO * CD * AREA;
  hd_model *m = tu_model(
      "simulation: {dt: 0.005, duration: 60}\n"
      "environment: {rho: %g, g: 0}\n"
      "bodies:\n"
      "  - name: hull\n"
      "    mass: %g\n"
      "    inertia: [1e6, 1e6, 1e6]\n"
      "    initial_velocity: [%g, 0, 0, 0, 0, 0]\n"
      "    hydro:\n"
      "      added_mass: [%g, 0, 0, 0, 0, 0]\n"
      "      drag: [{point: [0, 0, 0], area: [%g, 0, 0], cd: [%g, 0, 0]}]\n",
      RHO, mass, v0, A11, AREA, CD);
  hd_sim *s = tu_sim(m);
  double worst = 0;
  for (int n = 0; n < 12000; n++) {
    double t = hd_sim_time(s), v = hd_sim_body_state(s, 0)->vel[0];
    double ve = v0 / (1 + c * v0 * t / (mass + A11));
    worst = fmax(worst, fabs(v - ve) / v0);
    assert_int_equal(hd_sim_step(s), 0);
  }
  printf("coast-down under quadratic drag: max |v - v_exact| / v0 = %.2e over 60 s\n", worst);
  assert_true(worst < 1e-4);
  hd_sim_destroy(s);
  hd_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_current_on_fixed_body),
      cmocka_unit_test(test_waves_on_fixed_body),
      cmocka_unit_test(test_coast_down),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
