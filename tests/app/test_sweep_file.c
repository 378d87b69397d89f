/* tests/app/test_sweep_file.c — app/sweep_file.c, sweep_override.c and
 * sweep_prob.c: the expansion of a sweep file into cases (order, ids,
 * labels, the overrides each case gets and their text), the probabilities
 * against the Weibull CDF written out by hand, and every kind of bad input
 * with the file, line, column and key it names. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "app/sweep.h"
#include "app/sweep_override.h"
#include "plugin/scene_yaml.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifndef HD_BUILD_DIR
#define HD_BUILD_DIR "/tmp"
#endif

static char g_path[1024];

/* Writes the sweep text to a file in the build folder and loads it. */
static app_sweep *load_text(const char *text, const char *const *sets, int nset, char *err, size_t errlen) {
  snprintf(g_path, sizeof g_path, "%s/test_sweep_file_%ld.yaml", HD_BUILD_DIR, (long)getpid());
  FILE *f = fopen(g_path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  app_sweep *s = app_sweep_load(g_path, sets, nset, err, errlen);
  remove(g_path);
  return s;
}

static app_sweep *load_ok(const char *text) {
  char err[2048] = "";
  app_sweep *s = load_text(text, NULL, 0, err, sizeof err);
  if (!s) fprintf(stderr, "unexpected failure: %s\n", err);
  assert_non_null(s);
  return s;
}

/* The message for bad text: it must start "FILE:LINE:COL: KEY: " and hold `what`. */
static void expect_error(const char *text, int line, int col, const char *key, const char *what) {
  char err[2048] = "", want[1400];
  app_sweep *s = load_text(text, NULL, 0, err, sizeof err);
  if (s) fprintf(stderr, "accepted:\n%s", text);
  assert_null(s);
  snprintf(want, sizeof want, "%s:%d:%d: %s%s", g_path, line, col, key, key[0] ? ": " : "");
  if (strncmp(err, want, strlen(want)) || !strstr(err, what))
    fprintf(stderr, "got:      %s\nexpected: %s...%s\n", err, want, what);
  assert_true(strncmp(err, want, strlen(want)) == 0);
  assert_non_null(strstr(err, what));
}

static const char *ov_text(const app_sweep_case *c, int i) { return c->ov[i].text; }

/* product: the first key slowest; set: first, cases: after the product;
 * the command line's --set last in every case. */
static void test_expansion(void **state) {
  (void)state;
  const char *text =
      "scene: scenes/x.yaml\n"
      "set:\n"
      "  simulation.duration: 600\n"
      "  render: null\n"
      "product:\n"
      "  wind.speed: [4, 6, 8]\n"
      "  wind.seed: [1, 2]\n"
      "cases:\n"
      "  - {wind.speed: 11.4, waves: {type: none}, weight: 2}\n"
      "  - {outputs.channels: [\"FairTen*\", GenPwr], title: \"a, b: c\"}\n";
  const char *sets[1] = {"simulation.dt=0.01"};
  char err[1024];
  app_sweep *s = load_text(text, sets, 1, err, sizeof err);
  assert_non_null(s);
  assert_int_equal(s->ncase, 8);
  assert_int_equal(s->ngroup, 1);
  assert_string_equal(s->group[0].name, "all");
  /* the scene path is relative to the sweep file's folder */
  char want[1100];
  snprintf(want, sizeof want, "%s/scenes/x.yaml", HD_BUILD_DIR);
  assert_string_equal(s->scene, want);
  static const char *const labels[6] = {"wind.speed=4 wind.seed=1", "wind.speed=4 wind.seed=2",
                                        "wind.speed=6 wind.seed=1", "wind.speed=6 wind.seed=2",
                                        "wind.speed=8 wind.seed=1", "wind.speed=8 wind.seed=2"};
  char label[512];
  for (int i = 0; i < 6; i++) {
    const app_sweep_case *c = &s->cases[i];
    assert_int_equal(c->id, i + 1);
    app_sweep_case_label(c, label, sizeof label);
    assert_string_equal(label, labels[i]);
    assert_int_equal(c->nov, 5);
    assert_string_equal(ov_text(c, 0), "simulation.duration=600");
    assert_string_equal(ov_text(c, 1), "render=null");
    assert_true(c->ov[1].drop && !c->ov[0].drop && !c->ov[0].varies && c->ov[2].varies);
    assert_string_equal(ov_text(c, 4), "simulation.dt=0.01");
    assert_true(c->weight == 1.0);
  }
  const app_sweep_case *c = &s->cases[6];
  assert_int_equal(c->nov, 5);
  assert_string_equal(ov_text(c, 2), "wind.speed=11.4");
  assert_string_equal(ov_text(c, 3), "waves={type: none}");
  assert_true(c->weight == 2.0);
  c = &s->cases[7];
  assert_string_equal(ov_text(c, 2), "outputs.channels=[\"FairTen*\", GenPwr]");
  assert_string_equal(ov_text(c, 3), "title=\"a, b: c\"");
  /* where each varying override stands in the file */
  assert_int_equal(s->cases[0].ov[2].line, 6);
  assert_int_equal(s->cases[7].ov[3].line, 10);
  app_sweep_free(s);
}

/* The emitted text parses back into the same tree (the override parser of
 * the scene loader is the reader), also for the awkward scalars. */
static void test_override_round_trip(void **state) {
  (void)state;
  const char *doc =
      "a: {x: [1, -2.5e3, \"q\\\"uote\", 'single', plain text, \"c, d\", \"k: v\", \"#h\", \"-\", '']}\n";
  char err[512];
  hd_ynode *src = hd_yaml_parse(doc, strlen(doc), "doc", err, sizeof err);
  assert_non_null(src);
  app_override o;
  assert_int_equal(app_override_from_node(&o, "a", hd_ynode_get(src, "a"), 1), 0);
  const char *base = "a: 0\n";
  hd_ynode *dst = hd_yaml_parse(base, strlen(base), "base", err, sizeof err);
  assert_non_null(dst);
  if (hd_yaml_override(dst, o.text, err, sizeof err)) fprintf(stderr, "%s\n", err);
  assert_int_equal(hd_yaml_override(dst, o.text, err, sizeof err), 0);
  const hd_ynode *x0 = hd_ynode_get(hd_ynode_get(src, "a"), "x");
  const hd_ynode *x1 = hd_ynode_get(hd_ynode_get(dst, "a"), "x");
  assert_non_null(x1);
  assert_int_equal(x1->n, x0->n);
  for (int i = 0; i < x0->n; i++) {
    assert_string_equal(x1->item[i]->text, x0->item[i]->text);
    assert_int_equal(x1->item[i]->quoted, x0->item[i]->quoted);
  }
  app_override_free(&o);
  hd_ynode_free(src);
  hd_ynode_free(dst);
  /* null in its spellings drops; a quoted 'null' is a string */
  const char *nulls = "a: null\nb: ~\nc:\nd: 'null'\ne: NULL\n";
  hd_ynode *n = hd_yaml_parse(nulls, strlen(nulls), "n", err, sizeof err);
  assert_true(app_yaml_is_null(hd_ynode_get(n, "a")) && app_yaml_is_null(hd_ynode_get(n, "b")) &&
              app_yaml_is_null(hd_ynode_get(n, "c")) && !app_yaml_is_null(hd_ynode_get(n, "d")) &&
              app_yaml_is_null(hd_ynode_get(n, "e")));
  hd_ynode_free(n);
}

/* Groups, their fractions and wind bins; probabilities by hand. Weibull k
 * 2, mean 10: c = 20 / sqrt(pi). Group "power": speeds 4 (two seeds,
 * weights 1 and 3), 12 and 20, range [3, 25]: bins [3, 8], [8, 16],
 * [16, 25], fraction 0.9. Group "parked": two cases, weights 1 and 1,
 * fraction 0.1: 0.05 each. */
static void test_groups_probabilities(void **state) {
  (void)state;
  const char *text =
      "scene: x.yaml\n"
      "name: dlc\n"
      "groups:\n"
      "  - name: power\n"
      "    fraction: 0.9\n"
      "    set: {turbine.controller.type: baseline}\n"
      "    cases:\n"
      "      - {wind.speed: 4, wind.seed: 1}\n"
      "      - {wind.speed: 4, wind.seed: 2, weight: 3}\n"
      "    product: {wind.speed: [12, 20]}\n"
      "    wind_bins: {range: [3, 25]}\n"
      "  - name: parked\n"
      "    fraction: 0.1\n"
      "    product: {wind.speed: [30], turbine.brake.torque: [1e5, 2e5]}\n"
      "lifetime: {years: 25, weibull: {k: 2, mean: 10}}\n";
  app_sweep *s = load_ok(text);
  assert_string_equal(s->name, "dlc");
  assert_int_equal(s->ngroup, 2);
  assert_int_equal(s->ncase, 6);
  /* product first, then cases, within a group */
  char label[256];
  app_sweep_case_label(&s->cases[0], label, sizeof label);
  assert_string_equal(label, "wind.speed=12");
  app_sweep_case_label(&s->cases[2], label, sizeof label);
  assert_string_equal(label, "wind.speed=4 wind.seed=1");
  assert_string_equal(s->cases[0].ov[0].text, "turbine.controller.type=baseline");
  assert_int_equal(s->cases[4].group, 1);
  assert_true(s->years == 25 && s->weibull && s->weibull_k == 2);
  double c = 20 / sqrt(M_PI);
  assert_true(fabs(s->weibull_c - c) < 1e-13 * c);
  double p[6];
  char err[512];
  assert_int_equal(app_sweep_probabilities(s, p, err, sizeof err), 0);
#define BIN(a, b) (exp(-pow((a) / c, 2)) - exp(-pow((b) / c, 2)))
  double want[6] = {0.9 * BIN(8, 16), 0.9 * BIN(16, 25), 0.9 * BIN(3, 8) / 4, 0.9 * BIN(3, 8) * 3 / 4, 0.05, 0.05};
  for (int i = 0; i < 6; i++) {
    if (fabs(p[i] - want[i]) > 1e-14) fprintf(stderr, "case %d: %.17g, by hand %.17g\n", i + 1, p[i], want[i]);
    assert_true(fabs(p[i] - want[i]) <= 1e-14);
  }
  app_sweep_free(s);
}

/* channels, statistics, fatigue and lifetime settings as read. */
static void test_settings(void **state) {
  (void)state;
  const char *text =
      "scene: x.yaml\n"
      "cases: [{wind.speed: 8}]\n"
      "channels: [GenPwr, {name: RotThrust, wohler: [4, 10]}, {name: FairTen1, wohler: 3}]\n"
      "statistics: {start: 60, keep: [mean, max, tmax]}\n"
      "fatigue: {method: three-point, residuals: repeated, equivalent_frequency: 2}\n"
      "lifetime: {weibull: {k: 2.2, scale: 11}}\n";
  app_sweep *s = load_ok(text);
  assert_int_equal(s->nchannel, 3);
  assert_string_equal(s->channel[1].name, "RotThrust");
  assert_int_equal(s->channel[1].nwohler, 2);
  assert_true(s->channel[1].wohler[1] == 10 && s->channel[2].wohler[0] == 3 && s->channel[0].nwohler == 0);
  assert_true(s->start == 60);
  assert_int_equal(s->keep, APP_STAT_MEAN | APP_STAT_MAX | APP_STAT_TMAX);
  assert_int_equal(s->method, APP_RF_THREE_POINT);
  assert_int_equal(s->residue, APP_RF_REPEATED);
  assert_true(s->neq == 0 && s->neq_frequency == 2);
  assert_true(s->years == 20 && s->weibull_c == 11);
  assert_true(fabs(s->weibull_mean - 11 * tgamma(1 + 1 / 2.2)) < 1e-12);
  assert_int_equal(s->power, 0); /* GenPwr by default when listed */
  app_sweep_free(s);
  /* defaults */
  s = load_ok("scene: x.yaml\ncases: [{wind.speed: 8}]\n");
  assert_int_equal(s->keep, APP_STAT_ALL);
  assert_true(s->start == 0 && s->neq_frequency == 1 && s->method == APP_RF_FOUR_POINT &&
              s->residue == APP_RF_HALF && !s->lifetime && s->power == -1);
  app_sweep_free(s);
}

static void test_errors(void **state) {
  (void)state;
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nchanels: [GenPwr]\n", 3, 1, "chanels", "unknown key");
  expect_error("cases: [{a: 1}]\n", 1, 1, "(top level)", "missing required key 'scene'");
  expect_error("scene: x.yaml\n", 1, 1, "(top level)", "no cases");
  expect_error("scene: x.yaml\nproduct:\n  wind.speed: 8\n", 3, 15, "product.wind.speed", "non-empty list");
  expect_error("scene: x.yaml\nproduct:\n  wind.speed: []\n", 3, 15, "product.wind.speed", "non-empty list");
  expect_error("scene: x.yaml\ncases:\n  - {wind speed: 3}\n", 3, 6, "cases[0].wind speed", "not a scene key path");
  expect_error("scene: x.yaml\ncases:\n  - {a: 1, weight: -1}\n", 3, 20, "cases[0].weight", "must be >= 0");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nchannels: [GenPwr, {name: X, wohler: [0]}]\n", 3, 38,
               "channels[1].wohler", "must be > 0");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nchannels: [GenPwr, genpwr]\n", 3, 20, "channels[1]", "listed twice");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nstatistics: {keep: [mean, median]}\n", 3, 27, "statistics.keep[1]",
               "unknown statistic 'median'");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nfatigue: {method: five-point}\n", 3, 19, "fatigue.method",
               "four-point or three-point");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nfatigue: {equivalent_cycles: 600, equivalent_frequency: 1}\n", 3, 57,
               "fatigue.equivalent_frequency", "not both");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nfatigue: {equivalent_cycles: 600}\nlifetime: {years: 20}\n", 4, 11,
               "lifetime", "give equivalent_cycles here too");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nchannels: [RotSpeed]\nlifetime: {power: GenPwr}\n", 4, 19,
               "lifetime.power", "not among channels");
  expect_error("scene: x.yaml\ncases: [{wind.speed: 8}]\nwind_bins: {}\n", 1, 1, "wind_bins", "lifetime.weibull");
  expect_error("scene: x.yaml\ncases: [{wind.seed: 8}]\nwind_bins: {}\nlifetime: {weibull: {k: 2, mean: 10}}\n", 3, 12,
               "wind_bins", "case 1 (wind.seed=8) gives no wind speed");
  expect_error("scene: x.yaml\ncases: [{wind.speed: 30}]\nwind_bins: {range: [3, 25]}\n"
               "lifetime: {weibull: {k: 2, mean: 10}}\n", 3, 12, "wind_bins", "outside range [3, 25]");
  expect_error("scene: x.yaml\ncases: [{a: 1}]\nlifetime: {weibull: {k: 2}}\n", 3, 21, "lifetime.weibull",
               "give the mean wind speed");
  expect_error("scene: x.yaml\nproduct: {a: [1]}\ngroups:\n  - {name: g, cases: [{a: 1}]}\n", 2, 1, "product",
               "inside each group");
  expect_error("scene: x.yaml\ngroups:\n  - {name: g, cases: [{a: 1}]}\n  - {name: g, cases: [{a: 2}]}\n", 4, 12,
               "groups[1].name", "a second group named 'g'");
  expect_error("scene: x.yaml\ngroups:\n  - {name: g}\n", 3, 5, "groups[0]", "no cases");
  expect_error("scene: x.yaml\ngroups:\n  - {name: 'a b', cases: [{a: 1}]}\n", 3, 12, "groups[0].name", "may hold only");
  expect_error("scene: x.yaml\nproduct: {a: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10], b: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10],"
               " c: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10], d: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10], e: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10,"
               " 11]}\n", 2, 10,
               "product", "more than 100000 cases");
  expect_error("scene: x.yaml\ncases: [{a: 1}\n", 3, 1, "", "YAML syntax error");
  /* the command line's --set */
  char err[512];
  const char *bad[1] = {"novalue"};
  assert_null(load_text("scene: x.yaml\ncases: [{a: 1}]\n", bad, 1, err, sizeof err));
  assert_non_null(strstr(err, "--set 'novalue': expected KEY=VALUE"));
  /* a file that is not there */
  assert_null(app_sweep_load("/nonexistent/sweep.yaml", NULL, 0, err, sizeof err));
  assert_non_null(strstr(err, "/nonexistent/sweep.yaml: cannot open"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_expansion),
      cmocka_unit_test(test_override_round_trip),
      cmocka_unit_test(test_groups_probabilities),
      cmocka_unit_test(test_settings),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
