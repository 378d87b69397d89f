/* The quasi-static mooring of a scene: the ITI barge's 8 catenary chains
 * (layout from the published figures: fairleads at (+-20, +-20, -4) m, each
 * anchor 397.15 m away horizontally, 22.5 deg off the nearest axis, 150 m
 * water; chain 0.0809 m, 130.403 kg/m, EA 589 MN, 473.312 m) against MAP's
 * published static solution at zero offset (T = 274,367 N), the surge
 * restoring curve, and named errors for bad lines. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

static char scene_text[16384];

/* The scene with `length` for every line, the barge welded to the world
 * (weld = 1) or free, displaced by `surge` (its fairleads moved by it: a
 * welded body has no initial displacement). */
static const char *iti_scene(double length, int weld, double surge) {
  int n = snprintf(scene_text, sizeof scene_text,
                   "simulation: {dt: 0.05, duration: 1, platform: barge}\n"
                   "environment: {rho: 1025, g: 9.80665, water_depth: 150}\n"
                   "bodies:\n"
                   "  - {name: barge, mass: 6.149e6, inertia: [3e9, 3e9, 1.5e9]}\n"
                   "%s"
                   "mooring:\n"
                   "  line_types:\n"
                   "    - {name: chain, diameter: 0.0809, mass_per_length: 130.403, EA: 5.89e8}\n"
                   "  lines:\n",
                   weld ? "joints: [{type: fixed, body1: world, body2: barge}]\n" : "");
  for (int c = 0; c < 4; c++) {
    double sx = (c == 0 || c == 3) ? 1 : -1, sy = c < 2 ? 1 : -1;
    for (int k = 0; k < 2; k++) {
      /* From the corner (sx 20, sy 20), outwards at 22.5 deg from the x or y axis. */
      double a = k == 0 ? 22.5 : 67.5, ax = 20 + 397.15 * cos(a * M_PI / 180), ay = 20 + 397.15 * sin(a * M_PI / 180);
      n += snprintf(scene_text + n, sizeof scene_text - n,
                    "    - {type: chain, body: barge, fairlead: [%g, %g, -4], anchor: [%.6f, %.6f, -150], length: %.17g}\n",
                    20 * sx + surge, 20 * sy, sx * ax, sy * ay, length);
    }
  }
  return scene_text;
}

static hd_model *load(const char *text, char *err, size_t n) {
  return hd_model_parse(text, strlen(text), "iti_mooring.yaml", NULL, 0, err, n);
}

static void test_iti_static_tensions(void **state) {
  char err[512];
  hd_model *m = load(iti_scene(473.312, 1, 0), err, sizeof err);
  if (!m) fail_msg("%s", err);
  hd_sim *s = tu_sim(m);
  double T = 274367, vertical = 0;
  for (int k = 1; k <= 8; k++) {
    char name[32];
    snprintf(name, sizeof name, "FairTen%d", k);
    double t = hd_sim_channel_value(s, hd_sim_channel_index(s, name));
    printf("FairTen%d = %.1f N (MAP %.0f N, %+.3f %%)\n", k, t, T, 100 * (t / T - 1));
    assert_true(fabs(t / T - 1) < 1e-3);
    snprintf(name, sizeof name, "AnchTen%d", k);
    assert_true(hd_sim_channel_value(s, hd_sim_channel_index(s, name)) < t);
  }
  vertical = -hd_sim_channel_value(s, hd_sim_channel_index(s, "PtfmMoorFzi"));
  printf("total vertical mooring load %.0f N (8 x MAP's V = %.0f N)\n", vertical, 8 * 257299.0);
  assert_true(fabs(vertical / (8 * 257299.0) - 1) < 1e-3);
  /* Symmetric layout: no net horizontal force or yaw moment. */
  assert_true(fabs(hd_sim_channel_value(s, hd_sim_channel_index(s, "PtfmMoorFxi"))) < 1e-6 * vertical);
  assert_true(fabs(hd_sim_channel_value(s, hd_sim_channel_index(s, "PtfmMoorMzi"))) < 1e-6 * vertical * 20);
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_surge_curve(void **state) {
  char err[512];
  double prev = INFINITY, prev_slope = 0;
  for (double x = -20; x <= 20.001; x += 2.5) {
    hd_model *m = load(iti_scene(473.312, 1, x), err, sizeof err);
    if (!m) fail_msg("%s", err);
    hd_sim *s = tu_sim(m);
    double fx = hd_sim_channel_value(s, hd_sim_channel_index(s, "PtfmMoorFxi"));
    printf("surge %+5.1f m: mooring Fx %+.1f N\n", x, fx);
    assert_true(fx < prev); /* restoring: monotonic decreasing */
    if (prev != INFINITY) {
      double slope = (prev - fx) / 2.5;
      assert_true(slope > 0);
      if (prev_slope > 0) assert_true(fabs(slope / prev_slope - 1) < 0.5); /* smooth */
      prev_slope = slope;
    }
    prev = fx;
    hd_sim_destroy(s);
    hd_model_free(m);
  }
}

static void test_bad_lines(void **state) {
  char err[512] = "";
  hd_model *m = load(iti_scene(100, 1, 0), err, sizeof err);
  assert_non_null(m);
  assert_null(hd_sim_create(m, err, sizeof err));
  printf("%s\n", err);
  assert_non_null(strstr(err, "mooring line 'line1'"));
  hd_model_free(m);
  const char *bad_type = "simulation: {dt: 0.1, duration: 1}\nbodies: [{name: b, mass: 1, inertia: [1, 1, 1]}]\n"
                         "mooring:\n  line_types: [{name: chain, diameter: 0.1, mass_per_length: 100, EA: 1e8}]\n"
                         "  lines: [{type: rope, body: b, fairlead: [0, 0, 0], anchor: [100, 0, -50], length: 120}]\n";
  assert_null(load(bad_type, err, sizeof err));
  assert_non_null(strstr(err, "mooring.lines[0].type: no line type named 'rope'"));
  const char *bad_ea = "simulation: {dt: 0.1, duration: 1}\nbodies: [{name: b, mass: 1, inertia: [1, 1, 1]}]\n"
                       "mooring:\n  line_types: [{name: chain, diameter: 0.1, mass_per_length: 100, EA: 0}]\n"
                       "  lines: [{type: chain, body: b, fairlead: [0, 0, 0], anchor: [100, 0, -50], length: 120}]\n";
  assert_null(load(bad_ea, err, sizeof err));
  assert_non_null(strstr(err, "mooring.line_types[0].EA"));
  const char *bad_len = "simulation: {dt: 0.1, duration: 1}\nbodies: [{name: b, mass: 1, inertia: [1, 1, 1]}]\n"
                        "mooring:\n  line_types: [{name: chain, diameter: 0.1, mass_per_length: 100, EA: 1e8}]\n"
                        "  lines: [{type: chain, body: b, fairlead: [0, 0, 0], anchor: [100, 0, -50], length: -1}]\n";
  assert_null(load(bad_len, err, sizeof err));
  assert_non_null(strstr(err, "mooring.lines[0].length"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_iti_static_tensions),
      cmocka_unit_test(test_surge_curve),
      cmocka_unit_test(test_bad_lines),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
