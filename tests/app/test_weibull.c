/* tests/app/test_weibull.c — app/weibull.c: the scale from the mean against
 * Gamma(3/2) = sqrt(pi)/2 (k = 2, by hand) and against the mean integrated
 * numerically (a second formulation, any k), bins against the CDF by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "app/weibull.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

static void test_rayleigh_scale(void **state) {
  (void)state;
  /* k = 2: mean = c Gamma(3/2) = c sqrt(pi) / 2 */
  double c = app_weibull_scale(2.0, 10.0);
  assert_true(rel(c, 20.0 / sqrt(M_PI)) < 1e-14);
  assert_true(rel(app_weibull_cdf(2.0, c, c), 1.0 - exp(-1.0)) < 1e-15);
  assert_true(app_weibull_cdf(2.0, c, 0.0) == 0.0 && app_weibull_cdf(2.0, c, -3.0) == 0.0);
  assert_true(isnan(app_weibull_scale(0.0, 10.0)) && isnan(app_weibull_scale(2.0, -1.0)));
}

/* mean = integral of (1 - F(v)) dv from 0 to infinity, by Simpson's rule on
 * [0, 30 c] (the tail beyond is below exp(-30^k)). */
static void test_mean_integrated(void **state) {
  (void)state;
  const double ks[] = {1.5, 2.0, 2.5, 3.3};
  for (int i = 0; i < 4; i++) {
    double k = ks[i], mean = 8.5, c = app_weibull_scale(k, mean);
    int n = 200000;
    double h = 30.0 * c / n, sum = 0;
    for (int j = 0; j <= n; j++) {
      double f = 1.0 - app_weibull_cdf(k, c, j * h);
      sum += (j == 0 || j == n ? 1 : (j % 2 ? 4 : 2)) * f;
    }
    assert_true(rel(sum * h / 3.0, mean) < 1e-9);
  }
}

/* Speeds 4, 6, ..., 24: bin edges 3, 5, ..., 25 by default; each bin
 * exp(-(lo/c)^2) - exp(-(hi/c)^2); all together F(25) - F(3). With the
 * edges given (cut-in 3, cut-out 25) the same. */
static void test_bins(void **state) {
  (void)state;
  double v[11], p[11];
  for (int i = 0; i < 11; i++) v[i] = 4 + 2 * i;
  double c = app_weibull_scale(2.0, 10.0), sum = 0;
  assert_int_equal(app_weibull_bins(2.0, c, v, 11, NAN, NAN, p), 0);
  for (int i = 0; i < 11; i++) {
    double lo = v[i] - 1, hi = v[i] + 1;
    assert_true(rel(p[i], exp(-pow(lo / c, 2)) - exp(-pow(hi / c, 2))) < 1e-12);
    sum += p[i];
  }
  assert_true(rel(sum, exp(-pow(3 / c, 2)) - exp(-pow(25 / c, 2))) < 1e-13);
  double q[11];
  assert_int_equal(app_weibull_bins(2.0, c, v, 11, 3.0, 25.0, q), 0);
  for (int i = 0; i < 11; i++) assert_true(rel(q[i], p[i]) < 1e-14);
  /* uneven speeds: 5 and 11 meet at 8; the first bin starts at 2 */
  double w[2] = {5, 11}, r[2];
  assert_int_equal(app_weibull_bins(2.0, c, w, 2, NAN, NAN, r), 0);
  assert_true(rel(r[0], exp(-pow(2 / c, 2)) - exp(-pow(8 / c, 2))) < 1e-12);
  assert_true(rel(r[1], exp(-pow(8 / c, 2)) - exp(-pow(14 / c, 2))) < 1e-12);
  /* a lower edge below zero starts at zero: 1 and 5 give [0, 3] */
  double z[2] = {1, 5};
  assert_int_equal(app_weibull_bins(2.0, c, z, 2, NAN, NAN, r), 0);
  assert_true(rel(r[0], 1.0 - exp(-pow(3 / c, 2))) < 1e-12);
}

static void test_bad_bins(void **state) {
  (void)state;
  double p[3], c = app_weibull_scale(2, 10);
  double down[3] = {4, 3, 5}, same[2] = {4, 4}, one[1] = {8};
  assert_int_equal(app_weibull_bins(2, c, down, 3, NAN, NAN, p), -1);
  assert_int_equal(app_weibull_bins(2, c, same, 2, NAN, NAN, p), -1);
  assert_int_equal(app_weibull_bins(2, c, one, 1, NAN, NAN, p), -1);
  assert_int_equal(app_weibull_bins(2, c, one, 1, 7, 9, p), 0);
  assert_true(rel(p[0], exp(-pow(7 / c, 2)) - exp(-pow(9 / c, 2))) < 1e-12);
  assert_int_equal(app_weibull_bins(2, c, one, 1, 9, 12, p), -1); /* lo above the speed */
  assert_int_equal(app_weibull_bins(2, c, one, 0, NAN, NAN, p), -1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rayleigh_scale),
      cmocka_unit_test(test_mean_integrated),
      cmocka_unit_test(test_bins),
      cmocka_unit_test(test_bad_bins),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
