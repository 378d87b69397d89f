/* tests/app/test_sweep_summary.c — app/sweep_summary.c on records written
 * here with chosen values: the lifetime DELs and AEP against the formulas
 * worked out by hand, the groups' DELs adding up to the lifetime's (their
 * m-th powers), each group's extremes and the case that holds them, a
 * failed and a missing case (listed, lifetime not computed), and the CSV
 * columns. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "app/sweep.h"
#include "app/sweep_summary.h"
#include "plugin/scene_yaml.h"
#include "test_cli_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifndef HD_BUILD_DIR
#define HD_BUILD_DIR "/tmp"
#endif

/* Two groups. "power": speeds 8 and 12 m/s, two seeds each, Weibull bins
 * with edges [6, 10] and [10, 14]; "storm": two cases, weights 1 and 3,
 * fraction 0.1. Channels P (mean only matters: the AEP) and L (DEL, m 3).
 * Statistics over 100 s, N_eq = 100 (1 Hz); lifetime 10 years. */
static const char *sweep_text =
    "scene: x.yaml\n"
    "groups:\n"
    "  - name: power\n"
    "    product: {wind.speed: [8, 12], wind.seed: [1, 2]}\n"
    "    wind_bins: {range: [6, 14]}\n"
    "  - name: storm\n"
    "    fraction: 0.1\n"
    "    cases: [{wind.speed: 40}, {wind.speed: 45, weight: 3}]\n"
    "channels: [P, {name: L, wohler: 3}]\n"
    "lifetime: {years: 10, weibull: {k: 2, mean: 9}, power: P}\n";

static const double Pmean[6] = {2e6, 2.2e6, 4.5e6, 4.7e6, 0, 0};          /* W */
static const double Lmax[6] = {10, 12, 30, 28, 80, 95}, Ltmax[6] = {5, 6, 7, 8, 9, 11};
static const double Lmin[6] = {-1, -2, -3, -4, -50, -40}, Ltmin[6] = {1, 2, 3, 4, 5, 6};
static const double Ldel[6] = {3, 3.5, 6, 6.5, 20, 25};

static char *record(int i, const char *status, const char *message) {
  char *buf = malloc(2048);
  snprintf(buf, 2048,
           "{\"id\": %d, \"hash\": \"0\", \"status\": \"%s\", \"message\": \"%s\", \"window\": 100, \"neq\": 100,\n"
           " \"channels\": [\n"
           "  {\"name\": \"P\", \"unit\": \"W\", \"n\": 8001, \"mean\": %.17g, \"std\": 1, \"min\": 0, \"max\": 1,"
           " \"skewness\": 0, \"kurtosis\": 3, \"tmin\": 0, \"tmax\": 0, \"wohler\": [], \"del\": []},\n"
           "  {\"name\": \"L\", \"unit\": \"N\", \"n\": 8001, \"mean\": 0, \"std\": 1, \"min\": %.17g, \"max\": %.17g,"
           " \"skewness\": null, \"kurtosis\": 3, \"tmin\": %.17g, \"tmax\": %.17g, \"wohler\": [3], \"del\": [%.17g]}]}\n",
           i + 1, status, message, Pmean[i], Lmin[i], Lmax[i], Ltmin[i], Ltmax[i], Ldel[i]);
  return buf;
}

static app_sweep *g_s;
static char g_dir[1024];

static int setup(void **state) {
  (void)state;
  snprintf(g_dir, sizeof g_dir, "%s/test_sweep_summary_%ld", HD_BUILD_DIR, (long)getpid());
  mkdir(g_dir, 0777);
  char path[1100];
  snprintf(path, sizeof path, "%s/s.yaml", g_dir);
  FILE *f = fopen(path, "w");
  fputs(sweep_text, f);
  fclose(f);
  char err[1024];
  g_s = app_sweep_load(path, NULL, 0, err, sizeof err);
  if (!g_s) fprintf(stderr, "%s\n", err);
  return g_s ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  app_sweep_free(g_s);
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

static double jnum(const hd_ynode *map, const char *key) {
  const hd_ynode *n = hd_ynode_get(map, key);
  assert_non_null(n);
  return strcmp(n->text, "null") ? strtod(n->text, NULL) : NAN;
}

static hd_ynode *read_json(const char *name, char **text) {
  char path[1200], err[512];
  snprintf(path, sizeof path, "%s/%s", g_dir, name);
  *text = slurp(path);
  hd_ynode *root = hd_yaml_parse(*text, strlen(*text), path, err, sizeof err);
  if (!root) fprintf(stderr, "%s\n", err);
  assert_non_null(root);
  return root;
}

static void test_complete(void **state) {
  (void)state;
  char *rec[6];
  for (int i = 0; i < 6; i++) rec[i] = record(i, "ok", "");
  char err[512];
  FILE *out = tmpfile();
  assert_int_equal(app_sweep_summary(g_s, rec, g_dir, out, err, sizeof err), 0);
  fclose(out);
  /* By hand: c = 9 / Gamma(1.5) = 18 / sqrt(pi); P[6,10] and P[10,14] split
   * over two seeds; storm 0.1 x 1/4 and 0.1 x 3/4. */
  double c = 18 / sqrt(M_PI);
  double b1 = exp(-pow(6 / c, 2)) - exp(-pow(10 / c, 2)), b2 = exp(-pow(10 / c, 2)) - exp(-pow(14 / c, 2));
  double p[6] = {b1 / 2, b1 / 2, b2 / 2, b2 / 2, 0.025, 0.075};
  double T = 10 * 365.25 * 86400, Nlife = T; /* 1 Hz */
  double D = 0, Dg[2] = {0, 0}, E = 0;
  for (int i = 0; i < 6; i++) {
    double d = p[i] * (T / 100) * 100 * pow(Ldel[i], 3);
    D += d;
    Dg[i < 4 ? 0 : 1] += d;
    E += p[i] * Pmean[i];
  }
  double del = cbrt(D / Nlife), aep = 8766 * E / 1e6;
  char *text;
  hd_ynode *root = read_json("summary.json", &text);
  const hd_ynode *life = hd_ynode_get(root, "lifetime");
  assert_string_equal(hd_ynode_get(life, "complete")->text, "true");
  assert_true(fabs(jnum(life, "aep_MWh") - aep) < 1e-12 * aep);
  assert_true(fabs(jnum(hd_ynode_get(hd_ynode_get(life, "del"), "L"), "m3") - del) < 1e-12 * del);
  assert_true(fabs(jnum(life, "probability") - (b1 + b2 + 0.1)) < 1e-14);
  const hd_ynode *cases = hd_ynode_get(root, "case_list");
  for (int i = 0; i < 6; i++) assert_true(fabs(jnum(cases->item[i], "probability") - p[i]) < 1e-15);
  /* groups: their DELs cubed add up to the lifetime's; the extremes */
  const hd_ynode *groups = hd_ynode_get(root, "groups");
  double sum3 = 0;
  for (int g = 0; g < 2; g++) {
    double dg = jnum(hd_ynode_get(hd_ynode_get(groups->item[g], "lifetime_del"), "L"), "m3");
    assert_true(fabs(dg - cbrt(Dg[g] / Nlife)) < 1e-12 * dg);
    sum3 += dg * dg * dg;
  }
  assert_true(fabs(sum3 - del * del * del) < 1e-12 * sum3);
  const hd_ynode *e0 = hd_ynode_get(hd_ynode_get(groups->item[0], "extremes"), "L");
  assert_true(jnum(e0, "max") == 30 && jnum(e0, "max_case") == 3 && jnum(e0, "max_time") == 7);
  assert_true(jnum(e0, "min") == -4 && jnum(e0, "min_case") == 4 && jnum(e0, "min_time") == 4);
  assert_true(fabs(jnum(e0, "mean_of_max") - 20) < 1e-15 && fabs(jnum(e0, "mean_of_min") + 2.5) < 1e-15);
  const hd_ynode *e1 = hd_ynode_get(hd_ynode_get(groups->item[1], "extremes"), "L");
  assert_true(jnum(e1, "max") == 95 && jnum(e1, "max_case") == 6 && jnum(e1, "min") == -50 && jnum(e1, "min_case") == 5);
  hd_ynode_free(root);
  free(text);
  /* summary.csv: the header and the first row as laid out */
  char path[1200];
  snprintf(path, sizeof path, "%s/summary.csv", g_dir);
  char *csv = slurp(path);
  const char *head =
      "id,group,status,probability,wind.speed,wind.seed,"
      "P.mean [W],P.std [W],P.min [W],P.max [W],P.skewness [-],P.kurtosis [-],P.tmin [s],P.tmax [s],"
      "L.mean [N],L.std [N],L.min [N],L.max [N],L.skewness [-],L.kurtosis [-],L.tmin [s],L.tmax [s],L.DEL_m3 [N],"
      "message\n";
  assert_true(strncmp(csv, head, strlen(head)) == 0);
  char row[512];
  snprintf(row, sizeof row, "\n1,power,ok,%.10g,8,1,2000000,1,0,1,0,3,0,0,0,1,-1,10,,3,1,5,3,\n", p[0]);
  assert_non_null(strstr(csv, row));
  assert_non_null(strstr(csv, "\n6,storm,ok,0.075,45,,0,"));
  free(csv);
  for (int i = 0; i < 6; i++) free(rec[i]);
}

/* Case 2 failed (a message with a comma), case 5 has no record: both
 * listed, and no lifetime values from the other four. */
static void test_incomplete(void **state) {
  (void)state;
  char *rec[6];
  for (int i = 0; i < 6; i++) rec[i] = i == 1 ? record(i, "failed", "x.yaml:3:1: a, b") : i == 4 ? NULL : record(i, "ok", "");
  char err[512], *report = NULL;
  size_t len = 0;
  FILE *out = open_memstream(&report, &len);
  assert_int_equal(app_sweep_summary(g_s, rec, g_dir, out, err, sizeof err), 2);
  fclose(out);
  assert_non_null(strstr(report, "6 cases: 4 finished, 1 failed, 1 not run"));
  assert_non_null(strstr(report, "case 2 (wind.speed=8 wind.seed=2): x.yaml:3:1: a, b"));
  assert_non_null(strstr(report, "case 5 (wind.speed=40): not run yet"));
  assert_non_null(strstr(report, "lifetime: not computed"));
  free(report);
  char *text;
  hd_ynode *root = read_json("summary.json", &text);
  const hd_ynode *life = hd_ynode_get(root, "lifetime");
  assert_string_equal(hd_ynode_get(life, "complete")->text, "false");
  assert_true(isnan(jnum(life, "aep_MWh")));
  assert_string_equal(hd_ynode_get(hd_ynode_get(root, "case_list")->item[4], "status")->text, "missing");
  /* the extremes of a group come from its finished cases only */
  const hd_ynode *e1 = hd_ynode_get(hd_ynode_get(hd_ynode_get(root, "groups")->item[1], "extremes"), "L");
  assert_true(jnum(e1, "max") == 95 && jnum(e1, "max_case") == 6 && jnum(e1, "mean_of_max") == 95);
  hd_ynode_free(root);
  free(text);
  char path[1200];
  snprintf(path, sizeof path, "%s/summary.csv", g_dir);
  char *csv = slurp(path);
  assert_non_null(strstr(csv, "\n2,power,failed,"));
  assert_non_null(strstr(csv, ",\"x.yaml:3:1: a, b\"\n"));
  assert_non_null(strstr(csv, "\n5,storm,missing,0.025,40,,"));
  free(csv);
  for (int i = 0; i < 6; i++) free(rec[i]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_complete),
      cmocka_unit_test(test_incomplete),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
