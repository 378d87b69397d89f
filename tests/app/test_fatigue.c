/* tests/app/test_fatigue.c — app/fatigue.c: damage-equivalent loads of a
 * pure sine and of two superposed sines against hand computation (to
 * 1e-9), and the lifetime combination against a second formulation (all
 * cases' cycles pooled with their lifetime counts). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "app/fatigue.h"
#include "app/rainflow.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* Counts x[0 .. n) and returns its DEL for exponent m over neq cycles. */
static double del_of(const double *x, int n, app_rf_method method, app_rf_residue how, double m,
                     double neq) {
  app_rainflow rf;
  app_rainflow_init(&rf, method);
  for (int i = 0; i < n; i++) assert_int_equal(app_rainflow_push(&rf, x[i]), 0);
  assert_int_equal(app_rainflow_finish(&rf, how), 0);
  double d = app_fatigue_del(rf.cycle, rf.ncycle, m, neq);
  app_rainflow_free(&rf);
  return d;
}

/* x = A cos(2 pi t / T), P periods from a peak to a peak, N samples a period.
 * Reversals A, -A, A, ..., A: 2P ranges of 2A. By hand, P cycles of 2A
 * under HALF (the first and last ranges are halves, P - 1 close in between:
 * P - 1 + 2/2) and REPEATED (the residue A -A A closes once more), P + 1
 * under FULL, so DEL = 2A (P / N_eq)^(1/m) and 2A ((P + 1) / N_eq)^(1/m). */
static void test_sine_from_peak(void **state) {
  (void)state;
  const int P = 60, N = 80;
  const double A = 1.5e6;
  int n = P * N + 1;
  double *x = malloc((size_t)n * sizeof *x);
  assert_non_null(x);
  for (int i = 0; i < n; i++) x[i] = A * cos(2.0 * M_PI * i / N);
  const double ms[] = {3, 4, 5, 10, 12};
  for (int method = 0; method < 2; method++)
    for (int k = 0; k < 5; k++) {
      double m = ms[k], neq = 600;
      double hand = 2 * A * pow(P / neq, 1 / m), hand_full = 2 * A * pow((P + 1) / neq, 1 / m);
      assert_true(rel(del_of(x, n, method, APP_RF_HALF, m, neq), hand) < 1e-9);
      assert_true(rel(del_of(x, n, method, APP_RF_REPEATED, m, neq), hand) < 1e-9);
      assert_true(rel(del_of(x, n, method, APP_RF_FULL, m, neq), hand_full) < 1e-9);
    }
  free(x);
}

/* x = A sin(2 pi t / T) from 0 to P periods: reversals 0, A, -A, ..., A,
 * -A, 0. P - 1 cycles of 2A close, the residue 0 A -A 0 leaves halves of A,
 * 2A and A: by hand D = (P - 1/2)(2A)^m + A^m under HALF. Repeated, the
 * residue 0 A -A 0 0 A -A 0 closes A..-A once: P (2A)^m. Exponent 12 on
 * loads of 1e30 checks the overflow guard (S^m alone would be 1e360). */
static void test_sine_from_zero(void **state) {
  (void)state;
  const int P = 25, N = 64;
  const double amps[] = {2.0, 1e30};
  int n = P * N + 1;
  double *x = malloc((size_t)n * sizeof *x);
  assert_non_null(x);
  for (int a = 0; a < 2; a++) {
    double A = amps[a];
    for (int i = 0; i < n; i++) x[i] = A * sin(2.0 * M_PI * i / N);
    const double ms[] = {3, 4, 12};
    for (int k = 0; k < 3; k++) {
      double m = ms[k], neq = 1e7;
      double half = 2 * A * pow(((P - 0.5) + pow(0.5, m)) / neq, 1 / m);
      double rep = 2 * A * pow(P / neq, 1 / m);
      assert_true(rel(del_of(x, n, APP_RF_FOUR_POINT, APP_RF_HALF, m, neq), half) < 1e-9);
      assert_true(rel(del_of(x, n, APP_RF_THREE_POINT, APP_RF_HALF, m, neq), half) < 1e-9);
      assert_true(rel(del_of(x, n, APP_RF_FOUR_POINT, APP_RF_REPEATED, m, neq), rep) < 1e-9);
    }
  }
  free(x);
}

/* y = A cos(th) + a cos(3 th), th = 2 pi t / T, with A < 3a. y' = 0 where
 * sin th = 0 or sin^2 th = (A + 9a) / (12a) (from sin 3th = 3 sin th -
 * 4 sin^3 th), so a period from th = 0 holds the reversals
 *   A + a, -u, u, -(A + a), u, -u, A + a    (at 0, th1, pi - th1, pi, pi + th1, 2 pi - th1, 2 pi)
 * with u = -(A c + a (4c^3 - 3c)), c = cos th1 = sqrt((3a - A) / (12a)).
 * On each flank the ripple u..-u closes a cycle of range 2u (it lies within
 * the flank's ends), and what remains is the sine from peak to peak: P
 * cycles of 2(A + a). So D = P (2(A + a))^m + 2P (2u)^m. The samples are a
 * regular grid plus the exact times of the reversals, so the sampled
 * extremes are the analytic ones. */
static void test_two_sines(void **state) {
  (void)state;
  const double A = 1.0e6, a = 0.5e6;
  const int P = 30, N = 200;
  double c = sqrt((3 * a - A) / (12 * a)), th1 = acos(c);
  double u = -(A * c + a * (4 * c * c * c - 3 * c));
  assert_true(u > 0);
  int cap = P * (N + 4) + 1, n = 0;
  double *x = malloc((size_t)cap * sizeof *x);
  assert_non_null(x);
  const double turn[4] = {th1, M_PI - th1, M_PI + th1, 2 * M_PI - th1};
  for (int p = 0; p < P; p++) {
    int t = 0;
    for (int i = 0; i < N; i++) {
      double th = 2 * M_PI * i / N;
      while (t < 4 && turn[t] <= th) {
        if (turn[t] < th) x[n++] = A * cos(turn[t]) + a * cos(3 * turn[t]);
        t++;
      }
      x[n++] = A * cos(th) + a * cos(3 * th);
    }
    while (t < 4) {
      x[n++] = A * cos(turn[t]) + a * cos(3 * turn[t]);
      t++;
    }
  }
  x[n++] = A + a;
  const double ms[] = {3, 4, 8};
  for (int k = 0; k < 3; k++) {
    double m = ms[k], neq = 3600;
    double hand = pow((P * pow(2 * (A + a), m) + 2 * P * pow(2 * u, m)) / neq, 1 / m);
    for (int method = 0; method < 2; method++) {
      assert_true(rel(del_of(x, n, method, APP_RF_HALF, m, neq), hand) < 1e-9);
      assert_true(rel(del_of(x, n, method, APP_RF_REPEATED, m, neq), hand) < 1e-9);
    }
  }
  free(x);
}

/* Lifetime DEL from per-case DELs = DEL of every case's cycles pooled, each
 * counted w_c times, over the lifetime's equivalent count. */
static void test_lifetime_pooled(void **state) {
  (void)state;
  enum { NC = 4 };
  app_rainflow rf[NC];
  double del[NC], neq[NC] = {600, 600, 1200, 300}, w[NC] = {1e4, 2.5e3, 0, 7e3};
  unsigned long long s = 99;
  int total = 0;
  const double m = 4, neq_life = 6.3e8;
  for (int c = 0; c < NC; c++) {
    app_rainflow_init(&rf[c], APP_RF_FOUR_POINT);
    double x = 0;
    for (int i = 0; i < 3000; i++) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      x = 0.9 * x + ((double)(s >> 11) / 9007199254740992.0 - 0.5) * (c + 1) * 1e5;
      assert_int_equal(app_rainflow_push(&rf[c], x), 0);
    }
    assert_int_equal(app_rainflow_finish(&rf[c], APP_RF_HALF), 0);
    del[c] = app_fatigue_del(rf[c].cycle, rf[c].ncycle, m, neq[c]);
    total += rf[c].ncycle;
  }
  app_cycle *pool = malloc((size_t)total * sizeof *pool);
  assert_non_null(pool);
  int k = 0;
  for (int c = 0; c < NC; c++)
    for (int i = 0; i < rf[c].ncycle; i++) {
      pool[k] = rf[c].cycle[i];
      pool[k++].count *= w[c];
    }
  double pooled = app_fatigue_del(pool, total, m, neq_life);
  double life = app_fatigue_del_lifetime(del, neq, w, NC, m, neq_life);
  assert_true(rel(life, pooled) < 1e-12);
  /* the case of weight 0 does not count */
  assert_true(w[2] == 0 && del[2] > 0);
  for (int c = 0; c < NC; c++) app_rainflow_free(&rf[c]);
  free(pool);
}

static void test_bad_input(void **state) {
  (void)state;
  app_cycle c = {2, 0, 1};
  assert_true(isnan(app_fatigue_del(&c, 1, 0, 10)));
  assert_true(isnan(app_fatigue_del(&c, 1, 3, 0)));
  assert_true(app_fatigue_del(&c, 0, 3, 10) == 0);
  /* one cycle of 2 over 8 equivalent cycles, m = 3: 2 (1/8)^(1/3) = 1 */
  assert_true(rel(app_fatigue_del(&c, 1, 3, 8), 1.0) < 1e-15);
  double d = 1, q = 1, w = 1;
  assert_true(isnan(app_fatigue_del_lifetime(&d, &q, &w, 1, 3, -1)));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sine_from_peak),
      cmocka_unit_test(test_sine_from_zero),
      cmocka_unit_test(test_two_sines),
      cmocka_unit_test(test_lifetime_pooled),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
