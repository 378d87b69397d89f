/* tests/app/test_rainflow.c — app/rainflow.c against the worked example of
 * ASTM E1049-85 (Reapproved 2011), section 5.4.4, Fig. 6 and Table 4: the
 * load history -2, 1, -3, 5, -1, 3, -4, 4, -2 counts to ranges 3 (0.5
 * cycles), 4 (1.5), 6 (0.5), 8 (1.0) and 9 (0.5), nothing at the other
 * integer ranges 1..10 (the table as quoted in iamlikeme/rainflow issue 4,
 * and the history of MathWorks' rainflow reference page, which samples it
 * as half-cosines between the reversals, as here). The same history
 * repeated (section 5.4.5), and the residue counted whole, are worked by
 * hand below. Then the equivalence of the three- and four-point rules
 * (McInnes and Meehan 2008) on random series, and the edge cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "app/rainflow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double astm[] = {-2, 1, -3, 5, -1, 3, -4, 4, -2};
#define NASTM ((int)(sizeof astm / sizeof astm[0]))

/* Counts the series and sums the counts per integer range 0..10. */
static void histogram(const double *x, int n, app_rf_method method, app_rf_residue how,
                      double hist[11], app_rainflow *rf) {
  app_rainflow_init(rf, method);
  for (int i = 0; i < n; i++) assert_int_equal(app_rainflow_push(rf, x[i]), 0);
  assert_int_equal(app_rainflow_finish(rf, how), 0);
  for (int r = 0; r <= 10; r++) hist[r] = 0.0;
  for (int i = 0; i < rf->ncycle; i++) {
    double r = rf->cycle[i].range;
    assert_true(r == floor(r) && r >= 0 && r <= 10);
    hist[(int)r] += rf->cycle[i].count;
  }
}

static void expect_hist(const double got[11], const double want[11]) {
  for (int r = 0; r <= 10; r++) {
    if (got[r] != want[r]) fprintf(stderr, "range %d: %g cycles, expected %g\n", r, got[r], want[r]);
    assert_true(got[r] == want[r]);
  }
}

/* Table 4 of the standard, both rules. */
static void test_astm_table4(void **state) {
  (void)state;
  const double want[11] = {0, 0, 0, 0.5, 1.5, 0, 0.5, 0, 1.0, 0.5, 0};
  for (int method = 0; method < 2; method++) {
    double h[11];
    app_rainflow rf;
    histogram(astm, NASTM, (app_rf_method)method, APP_RF_HALF, h, &rf);
    expect_hist(h, want);
    /* By the standard's steps: one whole cycle, E-F (-1 to 3: range 4,
     * mean 1), and the halves A-B, B-C, C-D, D-G, G-H, H-I in that order
     * (means -0.5, -1, 1, 0.5, 0, 1). */
    static const double half_mean[6] = {-0.5, -1, 1, 0.5, 0, 1};
    int nfull = 0, nhalf = 0;
    for (int i = 0; i < rf.ncycle; i++) {
      if (rf.cycle[i].count == 1.0) {
        assert_true(rf.cycle[i].range == 4.0 && rf.cycle[i].mean == 1.0);
        nfull++;
      } else {
        assert_true(nhalf < 6 && rf.cycle[i].mean == half_mean[nhalf]);
        nhalf++;
      }
    }
    assert_int_equal(nfull, 1);
    assert_int_equal(nhalf, 6);
    app_rainflow_free(&rf);
  }
}

/* The history as a sampled signal (MathWorks' construction: half-cosines of
 * 512 samples between the reversals): the turning-point filter finds the
 * reversals again, so the counts are Table 4's. */
static void test_astm_sampled(void **state) {
  (void)state;
  const int per = 512;
  int n = (NASTM - 1) * per + 1;
  double *y = malloc((size_t)n * sizeof *y);
  assert_non_null(y);
  for (int k = 0; k + 1 < NASTM; k++)
    for (int j = 0; j < per; j++)
      y[k * per + j] = -0.5 * (astm[k + 1] - astm[k]) * cos(M_PI * j / per) + 0.5 * (astm[k] + astm[k + 1]);
  y[n - 1] = astm[NASTM - 1];
  const double want[11] = {0, 0, 0, 0.5, 1.5, 0, 0.5, 0, 1.0, 0.5, 0};
  double h[11];
  app_rainflow rf;
  histogram(y, n, APP_RF_FOUR_POINT, APP_RF_HALF, h, &rf);
  expect_hist(h, want);
  app_rainflow_free(&rf);
  free(y);
}

/* Section 5.4.5 by hand: the history repeated starts at its largest peak
 * D = 5 and wraps around: 5 -1 3 -4 4 -2 (I and A, both -2, merge) 1 -3 5.
 * Three-point counting of that sequence: -1..3 closes (4), then -2..1 (3),
 * then 4..-3 (7), then 5..-4 (9): one cycle each of ranges 3, 4, 7 and 9.
 * The residue counted whole instead: the closed E-F (4) plus the residue
 * ranges 3, 4, 8, 9, 8, 6 as whole cycles. */
static void test_astm_residue_treatments(void **state) {
  (void)state;
  const double repeated[11] = {0, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0};
  const double full[11] = {0, 0, 0, 1, 2, 0, 1, 0, 2, 1, 0};
  for (int method = 0; method < 2; method++) {
    double h[11];
    app_rainflow rf;
    histogram(astm, NASTM, (app_rf_method)method, APP_RF_REPEATED, h, &rf);
    expect_hist(h, repeated);
    app_rainflow_free(&rf);
    histogram(astm, NASTM, (app_rf_method)method, APP_RF_FULL, h, &rf);
    expect_hist(h, full);
    app_rainflow_free(&rf);
  }
}

static int cycle_cmp(const void *a, const void *b) {
  const app_cycle *x = a, *y = b;
  if (x->count != y->count) return x->count < y->count ? -1 : 1;
  if (x->range != y->range) return x->range < y->range ? -1 : 1;
  if (x->mean != y->mean) return x->mean < y->mean ? -1 : 1;
  return 0;
}

/* Random series without ties: both rules give the same cycles, bit for
 * bit, under every residue treatment (McInnes and Meehan's equivalence).
 * And the treatments are consistent: FULL counts the same ranges as HALF
 * with every half made whole. */
static void test_three_four_point_equivalent(void **state) {
  (void)state;
  unsigned long long s = 12345;
  for (int trial = 0; trial < 40; trial++) {
    int n = 200 + 97 * trial;
    double *x = malloc((size_t)n * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < n; i++) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      /* A random walk plus noise: residues of very different lengths. */
      double u = (double)(s >> 11) / 9007199254740992.0 - 0.5;
      x[i] = (i ? x[i - 1] * 0.97 : 0) + u;
    }
    double damage_half = 0, damage_full_from_half = 0;
    for (int how = 0; how < 3; how++) {
      app_rainflow a, b;
      app_rainflow_init(&a, APP_RF_FOUR_POINT);
      app_rainflow_init(&b, APP_RF_THREE_POINT);
      for (int i = 0; i < n; i++) {
        assert_int_equal(app_rainflow_push(&a, x[i]), 0);
        assert_int_equal(app_rainflow_push(&b, x[i]), 0);
      }
      assert_int_equal(app_rainflow_finish(&a, (app_rf_residue)how), 0);
      assert_int_equal(app_rainflow_finish(&b, (app_rf_residue)how), 0);
      assert_int_equal(a.ncycle, b.ncycle);
      qsort(a.cycle, (size_t)a.ncycle, sizeof *a.cycle, cycle_cmp);
      qsort(b.cycle, (size_t)b.ncycle, sizeof *b.cycle, cycle_cmp);
      assert_memory_equal(a.cycle, b.cycle, (size_t)a.ncycle * sizeof *a.cycle);
      double d = 0;
      for (int i = 0; i < a.ncycle; i++) d += a.cycle[i].count * pow(a.cycle[i].range, 3);
      if (how == APP_RF_HALF) {
        damage_half = d;
        damage_full_from_half = 0;
        for (int i = 0; i < a.ncycle; i++) damage_full_from_half += pow(a.cycle[i].range, 3);
      } else if (how == APP_RF_FULL) {
        assert_true(fabs(d - damage_full_from_half) <= 1e-12 * d);
        assert_true(d >= damage_half);
      }
      app_rainflow_free(&a);
      app_rainflow_free(&b);
    }
    free(x);
  }
}

/* Edge cases, each counted by hand. */
static void test_edges(void **state) {
  (void)state;
  app_rainflow rf;
  double h[11];
  /* nothing, one sample, a constant: no cycles */
  app_rainflow_init(&rf, APP_RF_FOUR_POINT);
  assert_int_equal(app_rainflow_finish(&rf, APP_RF_HALF), 0);
  assert_int_equal(rf.ncycle, 0);
  app_rainflow_free(&rf);
  const double one[] = {3};
  histogram(one, 1, APP_RF_FOUR_POINT, APP_RF_HALF, h, &rf);
  assert_int_equal(rf.ncycle, 0);
  app_rainflow_free(&rf);
  const double flat[] = {2, 2, 2, 2};
  histogram(flat, 4, APP_RF_THREE_POINT, APP_RF_REPEATED, h, &rf);
  assert_int_equal(rf.ncycle, 0);
  app_rainflow_free(&rf);
  /* a ramp: half a cycle of its rise; repeated, one whole (it falls back) */
  const double ramp[] = {0, 1, 2, 3};
  histogram(ramp, 4, APP_RF_FOUR_POINT, APP_RF_HALF, h, &rf);
  assert_int_equal(rf.ncycle, 1);
  assert_true(h[3] == 0.5);
  app_rainflow_free(&rf);
  histogram(ramp, 4, APP_RF_FOUR_POINT, APP_RF_REPEATED, h, &rf);
  assert_true(h[3] == 1.0);
  app_rainflow_free(&rf);
  /* a plateau at the peak is one reversal: 0 2 0 is one cycle of 2 in halves */
  const double plateau[] = {0, 1, 2, 2, 2, 1, 0};
  histogram(plateau, 7, APP_RF_THREE_POINT, APP_RF_HALF, h, &rf);
  assert_int_equal(rf.ncycle, 2);
  assert_true(h[2] == 1.0);
  app_rainflow_free(&rf);
  /* a start that keeps rising is not a reversal of its own: 0 1 -1 has
   * ranges 1 and 2 */
  const double start[] = {0, 0.5, 1, -1};
  histogram(start, 4, APP_RF_FOUR_POINT, APP_RF_HALF, h, &rf);
  assert_true(h[1] == 0.5 && h[2] == 0.5 && rf.ncycle == 2);
  app_rainflow_free(&rf);
  /* equal ranges close (the standard's X >= Y; the four-point rule's
   * closed interval): 0 5 1 3 1 closes 1..3 (X = Y = 2) as a whole cycle,
   * the halves 0..5 and 5..1 remain */
  const double tie[] = {0, 5, 1, 3, 1};
  for (int method = 0; method < 2; method++) {
    histogram(tie, 5, (app_rf_method)method, APP_RF_HALF, h, &rf);
    assert_int_equal(rf.ncycle, 3);
    assert_true(rf.cycle[0].count == 1.0 && rf.cycle[0].range == 2.0);
    assert_true(h[5] == 0.5 && h[4] == 0.5);
    app_rainflow_free(&rf);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_astm_table4),
      cmocka_unit_test(test_astm_sampled),
      cmocka_unit_test(test_astm_residue_treatments),
      cmocka_unit_test(test_three_four_point_equivalent),
      cmocka_unit_test(test_edges),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
