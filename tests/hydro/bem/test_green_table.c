/* The tabulated wave integral and Green function (hydro/bem/green_table.c)
 * against the accurate implementation (green_deep.c, itself checked against
 * quadrature of the defining integrals in test_green_deep.c) on a dense
 * random and structured set of points: the free surface Y = 0, the vertical
 * axis X = 0, the tables' edges and the switch to the far-field expansion;
 * near the origin and far beyond the tables against closed-form limits
 * computed here; the tables built by several threads at once. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "hydro/bem/bem_internal.h"

static const double tol = 1e-6; /* the bound: |error| < tol max(1, |value|) */

static double rel(double a, double ref) { return fabs(a - ref) / fmax(1.0, fabs(ref)); }

/* Deterministic uniform numbers in [0, 1) (xorshift), the same on every platform. */
static uint64_t rng_state = 88172645463325252ull;
static double uniform(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return (rng_state >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct {
  double eF, eFX; /* worst errors */
  double wF[2], wFX[2];
  long n;
} worst;

static void check_point(worst *w, double X, double Y) {
  double F, FX, Ff, FXf;
  hd_bem_wave_integral(X, Y, &F, &FX);
  hd_bem_wave_integral_fast(X, Y, &Ff, &FXf);
  double e1 = rel(Ff, F), e2 = rel(FXf, FX);
  if (!(e1 <= w->eF)) {
    w->eF = e1;
    w->wF[0] = X;
    w->wF[1] = Y;
  }
  if (!(e2 <= w->eFX)) {
    w->eFX = e2;
    w->wFX[0] = X;
    w->wFX[1] = Y;
  }
  w->n++;
}

static void report(const char *what, const worst *w) {
  printf("  %-34s %7ld points: F %.2e at (%g, %g), dF/dX %.2e at (%g, %g)\n", what, w->n, w->eF,
         w->wF[0], w->wF[1], w->eFX, w->wFX[0], w->wFX[1]);
  assert_true(w->eF < tol);
  assert_true(w->eFX < tol);
}

/* ---- thread-safe first use: first in the list, before any table exists ---- */

static void *first_use(void *arg) {
  double *out = arg;
  hd_bem_wave_integral_fast(2.5, 0.7, &out[0], &out[1]);
  hd_bem_wave_integral_fast(11.0, 0.2, &out[2], &out[3]);
  hd_bem_wave_integral_fast(35.0, 4.0, &out[4], &out[5]);
  return NULL;
}

static void test_threads_first_use(void **state) {
  (void)state;
  enum { NT = 4 };
  pthread_t th[NT];
  double out[NT][6];
  for (int k = 0; k < NT; k++) assert_int_equal(pthread_create(&th[k], NULL, first_use, out[k]), 0);
  for (int k = 0; k < NT; k++) pthread_join(th[k], NULL);
  double again[6];
  first_use(again);
  for (int k = 0; k < NT; k++)
    for (int c = 0; c < 6; c++) assert_true(out[k][c] == again[c]);
}

/* ---- F and dF/dX against the accurate implementation ---- */

static void test_random(void **state) {
  (void)state;
  worst all = {0}, near = {0}, barge = {0};
  /* the whole target domain X in [0, 200], Y in [0, 100] */
  for (int k = 0; k < 60000; k++) check_point(&all, 200 * uniform(), 100 * uniform());
  /* where the tables are: rho < 25, Y < 25, uniformly and log-spaced toward the origin */
  for (int k = 0; k < 80000; k++) check_point(&near, 25 * uniform(), 25 * uniform());
  for (int k = 0; k < 40000; k++) {
    /* X down to 1e-5 (the accurate routine's own small-X treatment below 1e-6
     * is not a reference), Y down to 1e-8 */
    check_point(&near, pow(10, -5 + 6.5 * uniform()), pow(10, -8 + 9.5 * uniform()));
  }
  /* what a barge mesh produces: R up to 60 m, depth sum up to 20 m, K 0.004 ... 1.6 */
  for (int k = 0; k < 40000; k++) {
    double K = 0.004 * pow(400, uniform());
    check_point(&barge, K * 60 * uniform(), K * 20 * uniform());
  }
  report("random, X < 200, Y < 100", &all);
  report("random, X, Y < 25 and log-spaced", &near);
  report("random, barge-like K R, K depth", &barge);
}

static void test_structured(void **state) {
  (void)state;
  worst surf = {0}, axis = {0}, edge = {0}, grid = {0};
  /* both points on the free surface: Y = 0, X > 0 */
  for (int k = 0; k <= 20000; k++) check_point(&surf, 1e-5 + k * 0.01, 0.0);
  /* the vertical axis X = 0 (Y from 1e-2: the accurate routine evaluates X = 0 at
   * X = 1e-6, harmless only when Y >> 1e-6) */
  for (int k = 0; k <= 20000; k++) check_point(&axis, 0.0, 1e-2 + k * 0.005);
  /* just inside and outside the table edges rho = 3 and rho = 20 (the switch to
   * the far field), in every direction */
  const double rhos[] = {3.0, 20.0};
  const double eps[] = {-1e-9, 0.0, 1e-9, -1e-4, 1e-4};
  for (int r = 0; r < 2; r++)
    for (int e = 0; e < 5; e++)
      for (int k = 0; k <= 400; k++) {
        double th = k * (M_PI / 2) / 400, rho = rhos[r] + eps[e];
        double X = rho * sin(th), Y = rho * cos(th);
        check_point(&edge, k == 400 ? rho : X, k == 400 ? 0.0 : Y);
      }
  /* the outer boundaries of the tables' boxes: X or Y = 20 and midpoints between
   * grid nodes of a fine lattice (wherever the table nodes fall, half of these
   * are as far from them as the lattice allows) */
  for (int k = 0; k <= 2000; k++) {
    check_point(&edge, 20.0, k * 0.01);
    check_point(&edge, k * 0.01, 20.0);
  }
  /* the end of the Bessel table, X = 200, and beyond */
  for (int k = 0; k <= 2000; k++) check_point(&edge, 195 + k * 0.005, (k % 5) * 0.01);
  for (int a = 0; a <= 400; a++)
    for (int b = 0; b <= 100; b++) check_point(&grid, (a + 0.5) * 0.05, (b + 0.5) * 0.03);
  report("free surface Y = 0", &surf);
  report("vertical axis X = 0", &axis);
  report("rho = 3, 20 (+-1e-9, 1e-4), X|Y = 20, X = 200", &edge);
  report("lattice of midpoints", &grid);
}

/* ---- limits against closed forms ---- */

/* E1-type integral: Ei(y) = gamma + ln y + sum y^k / (k k!) (A&S 5.1.10). */
static double ei(double y) {
  double term = 1, sum = 0;
  for (int k = 1; k < 200; k++) {
    term *= y / k;
    sum += term / k;
    if (term < 1e-18 * sum) break;
  }
  return 0.57721566490153286061 + log(y) + sum;
}

static void test_limits(void **state) {
  (void)state;
  /* On the axis F(0, Y) = PV int e^(-tY)/(t - 1) dt = -e^-Y Ei(Y); down to Y = 1e-12,
   * where F = 27.6. */
  double worst_axis = 0;
  for (double Y = 1e-12; Y < 30; Y *= 1.7) {
    double F, FX;
    hd_bem_wave_integral_fast(0.0, Y, &F, &FX);
    double ex = -exp(-Y) * ei(Y);
    worst_axis = fmax(worst_axis, rel(F, ex));
    assert_true(FX == 0.0);
  }
  printf("  axis against -e^-Y Ei(Y), Y 1e-12 ... 30: %.2e\n", worst_axis);
  assert_true(worst_axis < tol);
  /* Near the origin F = -ln((rho + Y)/2) - gamma + O(rho) and
   * dF/dX = -X/(rho (rho + Y)) + O(1). */
  for (int k = 0; k <= 8; k++) {
    double th = k * (M_PI / 2) / 8, rho = 1e-9;
    double X = rho * sin(th), Y = rho * cos(th), F, FX;
    hd_bem_wave_integral_fast(X, Y, &F, &FX);
    double F0 = -log((rho + Y) / 2) - 0.57721566490153286061;
    double FX0 = -X / (rho * (rho + Y));
    assert_true(fabs(F - F0) < 40 * rho);
    assert_true(fabs(FX - FX0) < 2.0);
  }
  /* At the origin F is +infinity, dF/dX 0. */
  double F, FX;
  hd_bem_wave_integral_fast(0, 0, &F, &FX);
  assert_true(isinf(F) && F > 0 && FX == 0);
  /* Far beyond the tables: on the surface F -> -pi Y0(X) - 1/X + 1/X^3 (H0 - Y0 ~
   * (2/pi)(1/X - 1/X^3), A&S 12.1.31); deep down F -> -1/rho - P1/rho^2 - 2 P2/rho^3. */
  const double Xs[] = {150.0, 500.0, 3000.0, 1e5};
  for (int k = 0; k < 4; k++) {
    double X = Xs[k];
    hd_bem_wave_integral_fast(X, 0, &F, &FX);
    double ex = -M_PI * y0(X) - 1 / X + 1 / (X * X * X);
    double exX = M_PI * y1(X) + 1 / (X * X) - 3 / (X * X * X * X);
    printf("  X %g, Y 0: F %.12f (%.12f), dF/dX %.12f (%.12f)\n", X, F, ex, FX, exX);
    assert_true(fabs(F - ex) < 1e-8 && fabs(FX - exX) < 1e-8);
  }
  const double pts[][2] = {{3.0, 300.0}, {100.0, 400.0}, {0.0, 1e4}, {2e3, 2e3}};
  for (int k = 0; k < 4; k++) {
    double X = pts[k][0], Y = pts[k][1], rho = hypot(X, Y), c = Y / rho;
    hd_bem_wave_integral_fast(X, Y, &F, &FX);
    double ex = -1 / rho - c / (rho * rho) - (3 * c * c - 1) / (rho * rho * rho);
    assert_true(fabs(F - ex) < 7 / pow(rho, 4));
  }
  /* F is even in X, dF/dX odd; NaN in, NaN out (no table read outside it) */
  double F2, FX2;
  hd_bem_wave_integral_fast(-6.5, 0.4, &F, &FX);
  hd_bem_wave_integral_fast(6.5, 0.4, &F2, &FX2);
  assert_true(F == F2 && FX == -FX2);
  hd_bem_wave_integral_fast(NAN, 0.4, &F, &FX);
  assert_true(isnan(F) && isnan(FX));
  hd_bem_wave_integral_fast(2.0, NAN, &F, &FX);
  assert_true(isnan(F) && isnan(FX));
  /* K = 0: no wave part */
  const double xa[3] = {1, 2, -3}, xb[3] = {4, 0, -1};
  double complex gw, g[3];
  hd_bem_green_wave_fast(0.0, xa, xb, &gw, g);
  assert_true(gw == 0 && g[0] == 0 && g[1] == 0 && g[2] == 0);
  /* a point slightly above the surface (rounding) counts as on it */
  double F1, FX1;
  hd_bem_wave_integral_fast(4.0, -1e-15, &F, &FX);
  hd_bem_wave_integral_fast(4.0, 0.0, &F1, &FX1);
  assert_true(F == F1 && FX == FX1);
}

/* ---- the Green function ---- */

static void test_green(void **state) {
  (void)state;
  /* Random pairs in a 60 x 60 x 20 m box below the surface (and some on it),
   * K from 0.004 to 1.6 1/m, plus the same-column, nearly coincident and
   * K R ~ 200 cases:
   * the error of Gw / 2K and of grad Gw / 2K^2 relative to max(1, |value|). */
  double egw = 0, egr = 0;
  long n = 0;
  for (int k = 0; k < 40000; k++) {
    double K = 0.004 * pow(400, uniform());
    double x[3] = {60 * uniform() - 30, 60 * uniform() - 30, -20 * uniform()};
    double xi[3] = {60 * uniform() - 30, 60 * uniform() - 30, -20 * uniform()};
    int kind = k % 8;
    if (kind == 1) { /* same column, Y >= 0.004 (see the axis case above) */
      xi[0] = x[0], xi[1] = x[1];
      x[2] = -0.5 - 19.5 * uniform();
    }
    if (kind == 2) x[2] = 0;                         /* field point on the surface */
    if (kind == 3) x[2] = xi[2] = -0.01 * uniform(); /* both just below */
    if (kind == 4) xi[0] = x[0] + 1e-3, xi[1] = x[1], xi[2] = x[2]; /* 1 mm apart */
    if (kind == 5) { /* K R across the end of the Bessel table, X = 200 */
      K = 1.6;
      x[0] = -30, x[1] = 30 * uniform(), xi[0] = 30, xi[1] = x[1] + 95 * uniform() - 47.5;
    }
    double complex gw, gwf, g[3], gf[3];
    hd_bem_green_wave(K, x, xi, &gw, g);
    hd_bem_green_wave_fast(K, x, xi, &gwf, gf);
    double sg = 2 * K, sgr = 2 * K * K;
    double e = cabs(gwf - gw) / (sg * fmax(1.0, cabs(gw) / sg));
    if (e > egw) egw = e;
    double gmax = 0, dmax = 0;
    for (int c = 0; c < 3; c++) {
      gmax = fmax(gmax, cabs(g[c]));
      dmax = fmax(dmax, cabs(gf[c] - g[c]));
    }
    e = dmax / (sgr * fmax(1.0, gmax / sgr));
    if (e > egr) egr = e;
    /* without the gradient, the same Gw */
    double complex gw2;
    hd_bem_green_wave_fast(K, x, xi, &gw2, NULL);
    assert_true(gw2 == gwf);
    n++;
  }
  printf("  Gw, grad Gw: %ld pairs: %.2e, %.2e (relative to 2K max(1, |Gw|/2K) and 2K^2 ...)\n",
         n, egw, egr);
  assert_true(egw < tol);
  assert_true(egr < tol);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_threads_first_use),
      cmocka_unit_test(test_random),
      cmocka_unit_test(test_structured),
      cmocka_unit_test(test_limits),
      cmocka_unit_test(test_green),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
