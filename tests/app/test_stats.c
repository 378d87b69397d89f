/* tests/app/test_stats.c — app/stats.c: the running moments against exact
 * discrete sums (a sampled sine, a discrete uniform distribution) and
 * against the two-pass formulas on random data. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "app/stats.h"

#include <math.h>
#include <stdlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* x_i = c + A cos(2 pi i / N), P whole periods (no repeated end point). For
 * N > 4 the sums of cos, cos^2, cos^3, cos^4 over whole periods are 0,
 * PN/2, 0, 3PN/8, so mean c, std A/sqrt 2, skewness 0, kurtosis
 * (3/8)/(1/4) = 1.5; the maximum first at t = 0, the minimum first at half
 * a period. A large mean with a small spread (a mooring tension) checks
 * the running update's accuracy. */
static void test_sine(void **state) {
  (void)state;
  const int P = 50, N = 96;
  const double c = 1.2e6, A = 3.0e3, dt = 0.05;
  app_stats s;
  app_stats_init(&s);
  for (int i = 0; i < P * N; i++) app_stats_push(&s, i * dt, c + A * cos(2 * M_PI * i / N));
  app_stats_result r = app_stats_get(&s);
  assert_int_equal(r.n, P * N);
  assert_true(rel(r.mean, c) < 1e-13);
  assert_true(rel(r.std, A / sqrt(2.0)) < 1e-9);
  assert_true(fabs(r.skewness) < 1e-9);
  assert_true(rel(r.kurtosis, 1.5) < 1e-9);
  assert_true(r.max == c + A && r.tmax == 0.0);
  assert_true(r.min == c - A);
  assert_true(fabs(r.tmin - 0.5 * N * dt) < 1e-12);
}

/* 0, 1, ..., K-1 (a discrete uniform distribution): mean (K-1)/2, variance
 * (K^2-1)/12, skewness 0, kurtosis 3 - 6(K^2+1)/(5(K^2-1)). */
static void test_uniform(void **state) {
  (void)state;
  const int K = 1001;
  app_stats s;
  app_stats_init(&s);
  for (int i = 0; i < K; i++) app_stats_push(&s, i, (double)((i * 37) % K)); /* any order */
  app_stats_result r = app_stats_get(&s);
  double K2 = (double)K * K;
  assert_true(rel(r.mean, (K - 1) / 2.0) < 1e-14);
  assert_true(rel(r.std, sqrt((K2 - 1) / 12.0)) < 1e-12);
  assert_true(fabs(r.skewness) < 1e-12);
  assert_true(rel(r.kurtosis, 3.0 - 6.0 * (K2 + 1) / (5.0 * (K2 - 1))) < 1e-12);
  assert_true(r.min == 0 && r.tmin == 0 && r.max == K - 1);
  /* (i * 37) % K reaches K - 1 at i = 514 (37 * 514 = 19018 = 18 * 1001 + 1000) */
  assert_true(r.tmax == 514);
}

/* Random skewed data: the running update equals the two-pass formulas. */
static void test_two_pass(void **state) {
  (void)state;
  enum { N = 20000 };
  static double x[N];
  unsigned long long s = 7;
  app_stats st;
  app_stats_init(&st);
  for (int i = 0; i < N; i++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    double u = (double)(s >> 11) / 9007199254740992.0;
    x[i] = 50.0 + exp(3.0 * u); /* skewed, heavy right tail */
    app_stats_push(&st, 0.01 * i, x[i]);
  }
  double mean = 0, m2 = 0, m3 = 0, m4 = 0;
  for (int i = 0; i < N; i++) mean += x[i];
  mean /= N;
  for (int i = 0; i < N; i++) {
    double d = x[i] - mean;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
  }
  m2 /= N, m3 /= N, m4 /= N;
  app_stats_result r = app_stats_get(&st);
  assert_true(rel(r.mean, mean) < 1e-13);
  assert_true(rel(r.std, sqrt(m2)) < 1e-11);
  assert_true(rel(r.skewness, m3 / pow(m2, 1.5)) < 1e-10);
  assert_true(rel(r.kurtosis, m4 / (m2 * m2)) < 1e-10);
}

static void test_degenerate(void **state) {
  (void)state;
  app_stats s;
  app_stats_init(&s);
  app_stats_result r = app_stats_get(&s);
  assert_int_equal(r.n, 0);
  assert_true(isnan(r.mean) && isnan(r.std) && isnan(r.max) && isnan(r.tmin));
  for (int i = 0; i < 10; i++) app_stats_push(&s, i, 4.25);
  r = app_stats_get(&s);
  assert_true(r.mean == 4.25 && r.std == 0 && r.min == 4.25 && r.max == 4.25);
  assert_true(r.tmin == 0 && r.tmax == 0);
  assert_true(isnan(r.skewness) && isnan(r.kurtosis));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sine),
      cmocka_unit_test(test_uniform),
      cmocka_unit_test(test_two_pass),
      cmocka_unit_test(test_degenerate),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
