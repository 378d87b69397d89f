/* The share of B's area beyond a database's table (hd_irf_tail_fraction,
 * hydro/radiation_irf.c) against a closed form, and its report in
 * `hydrode hydro-info`.
 *
 * B(w) = w^2 / (1 + w^2)^(5/2): its whole area is 1/3 (w = tan t gives
 * int sin^2 t cos t dt over [0, pi/2]) and the area up to W is
 * W^3 / (3 (1 + W^2)^(3/2)), so the share beyond W = 5 is
 * 1 - 125 / 26^(3/2) = 5.71 %; it falls like w^-3. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hydro/radiation_irf.h"
#include "test_cli_util.h"
#include "test_util.h"

static double bfun(double w) { return w * w / pow(1 + w * w, 2.5); }

static void test_tail_fraction(void **st) {
  (void)st;
  enum { N = 100 };
  double w[N], B[N];
  for (int k = 0; k < N; k++) {
    w[k] = 0.05 * (k + 1);
    B[k] = bfun(w[k]);
  }
  double p, f = hd_irf_tail_fraction(w, B, N, 1, &p), exact = 1 - 125 / pow(26, 1.5);
  printf("  share beyond 5 rad/s %.4f %% (exact %.4f %%), tail exponent %.3f (local slope at 5: %.3f)\n",
         100 * f, 100 * exact, p, 5.0 * 25 / 26 - 2); /* -d ln B / d ln w = 5 w^2/(1+w^2) - 2 */
  assert_true(fabs(f / exact - 1) < 0.15);
  assert_true(p > 2.5 && p < 3.0);
  /* Without a tail: 0 beyond the table's end. */
  double Bz[N];
  for (int k = 0; k < N; k++) Bz[k] = k < 90 ? B[k] : 0;
  assert_true(isnan(hd_irf_tail_fraction(w, Bz, N, 1, &p)));
  /* A sign change near the end, and a B still growing: no estimate. */
  B[N - 2] = -B[N - 2];
  assert_true(isnan(hd_irf_tail_fraction(w, B, N, 1, &p)));
  for (int k = 0; k < N; k++) B[k] = w[k];
  assert_true(isnan(hd_irf_tail_fraction(w, B, N, 1, &p)) && p < 0);
  assert_true(isnan(hd_irf_tail_fraction(w, B, 2, 1, &p)));
}

/* hydro-info on a one-body database whose six B_ii are the function above
 * up to 2 and 5 rad/s. At 2 rad/s B is not yet in its w^-3 decay (local
 * slope -2, steeper beyond): the power-law estimate then says more than the
 * truth (42 % for 28 %), only a warning that the table stops too early. */
static void test_hydro_info(void **st) {
  (void)st;
  char dir[700], path[800];
  snprintf(dir, sizeof dir, "%s/tests/radiation_irf", HD_BUILD_DIR);
  char cmd[800];
  snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
  assert_int_equal(system(cmd), 0);
  const double wmax[2] = {2.0, 5.0};
  for (int c = 0; c < 2; c++) {
    snprintf(path, sizeof path, "%s/db%d.1", dir, c);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    int nw = (int)lround(wmax[c] / 0.05);
    for (int k = nw; k >= 1; k--) {
      double ww = 0.05 * k;
      for (int i = 1; i <= 6; i++) fprintf(f, "%.12e %d %d %.9e %.9e\n", 2 * M_PI / ww, i, i, 1.0, bfun(ww) / (1025 * ww));
    }
    fclose(f);
    snprintf(path, sizeof path, "hydro-info '%s/db%d'", dir, c);
    cli_result r = run_cli(dir, path);
    assert_int_equal(r.code, 0);
    const char *t = strstr(r.out, "B beyond the table");
    assert_non_null(t);
    double share = 0;
    const char *s = strstr(t, "(surge)");
    assert_non_null(s);
    assert_int_equal(sscanf(s + 7, "%lf", &share), 1);
    double exact = 1 - pow(wmax[c], 3) / pow(1 + wmax[c] * wmax[c], 1.5);
    printf("  table to %.0f rad/s: hydro-info says %.2f %% beyond it (exact %.2f %%)\n", wmax[c], share, 100 * exact);
    if (c == 1) assert_true(fabs(share / (100 * exact) - 1) < 0.15);
    else assert_true(share > 100 * exact && share < 200 * exact);
    result_free(&r);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_tail_fraction), cmocka_unit_test(test_hydro_info)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
