/* The finite-depth free-surface Green function (hydro/bem/green_finite.c).
 *
 * Independent answers:
 *  - K0, K1 against tabulated values (A&S table 9.8, to 1e-12);
 *  - the boundary conditions by central differences of Gw_h + 1/r + 1/r1:
 *    dG/dz = K G on z = 0 and dG/dz = 0 on z = -h;
 *  - the gradient against central differences of the value;
 *  - the integral form against the eigenfunction series (two different
 *    representations of the same function) at R/h from 0.3 to 3;
 *  - the deep-water limit K h = 50, 200 against hd_bem_green_wave;
 *  - reciprocity G(x, xi) = G(xi, x);
 *  - the far field: the integral form at k0 R ~ 60 against the outgoing
 *    cylindrical wave 2 pi i k0 cosh k0(z+h) cosh k0(zeta+h) /
 *    (k0 h + sinh k0h cosh k0h) H0^(1)(k0 R) - 1/r - 1/r1 (written in
 *    cosh form, not the code's exponential form). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "hydro/bem/bem_internal.h"

static double rel(double complex a, double complex b) {
  double s = cabs(b) > 1.0 ? cabs(b) : 1.0;
  return cabs(a - b) / s;
}

static void test_bessel_k(void **st) {
  (void)st;
  /* A&S 9.8 / DLMF: K0, K1 at 0.1, 1, 2, 5, 10 */
  const double x[5] = {0.1, 1.0, 2.0, 5.0, 10.0};
  const double k0[5] = {2.4270690247020166, 0.42102443824070834, 0.11389387274953344,
                        3.6910983340425942e-3, 1.7780062316167651e-5};
  const double k1[5] = {9.8538447808705750, 0.60190723019723457, 0.13986588181652243,
                        4.0446134454521655e-3, 1.8648773453825584e-5};
  for (int i = 0; i < 5; i++) {
    double a, b;
    hd_bem_bessel_k01(x[i], &a, &b);
    printf("  K0(%g) %.16g (%.1e)  K1 %.16g (%.1e)\n", x[i], a, a / k0[i] - 1, b, b / k1[i] - 1);
    assert_true(fabs(a / k0[i] - 1) < 1e-12);
    assert_true(fabs(b / k1[i] - 1) < 1e-12);
  }
  /* the roots */
  double K = 0.3, h = 7.0, k = hd_bem_wavenumber(K, h);
  assert_true(fabs(k * tanh(k * h) - K) < 1e-14);
  for (int n = 1; n < 30; n += 7) {
    double kn = hd_bem_evanescent(K, h, n);
    assert_true(kn > (n - 0.5) * M_PI / h && kn < n * M_PI / h);
    assert_true(fabs(kn * tan(kn * h) + K) < 1e-10 * (1 + K));
  }
}

static double complex full(double K, double h, const double x[3], const double xi[3]) {
  double complex g;
  hd_bem_green_wave_depth(K, h, x, xi, &g, NULL);
  double dx = x[0] - xi[0], dy = x[1] - xi[1];
  double r = sqrt(dx * dx + dy * dy + (x[2] - xi[2]) * (x[2] - xi[2]));
  double r1 = sqrt(dx * dx + dy * dy + (x[2] + xi[2]) * (x[2] + xi[2]));
  return g + 1.0 / r + 1.0 / r1;
}

/* 4th-order central difference of Gw in x[d] (d < 3) or in xi[2] (d = 3),
 * step 1e-3 m: the quadrature's node set changes with the depths, a ~1e-10
 * step in the value that a tiny difference step would magnify. */
static double complex cdiff(double K, double h, const double x[3], const double xi[3], int d) {
  const double e = 1e-3, c[4] = {1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12}, o[4] = {-2, -1, 1, 2};
  double complex s = 0;
  for (int k = 0; k < 4; k++) {
    double a[3] = {x[0], x[1], x[2]}, b[3] = {xi[0], xi[1], xi[2]};
    if (d < 3) a[d] += o[k] * e;
    else b[2] += o[k] * e;
    double complex g;
    hd_bem_green_wave_depth(K, h, a, b, &g, NULL);
    s += c[k] * g;
  }
  return s / e;
}

static void test_boundary_conditions(void **st) {
  (void)st;
  const double h = 10.0, Ks[4] = {0.02, 0.1, 0.5, 2.0};
  const double src[3][3] = {{0.3, -0.2, -1.0}, {0, 0, -5.0}, {1.0, 2.0, -9.0}};
  const double Rs[4] = {0.5, 2.0, 4.9, 12.0};
  double wfs = 0, wsb = 0, wgr = 0;
  for (int a = 0; a < 4; a++)
    for (int b = 0; b < 3; b++)
      for (int c = 0; c < 4; c++) {
        double K = Ks[a];
        const double *xi = src[b];
        double e = 1e-4;
        /* free surface: one-sided 4th-order difference at z = 0 */
        double x0[3] = {xi[0] + Rs[c] * 0.6, xi[1] + Rs[c] * 0.8, 0.0};
        double complex f[5];
        for (int k = 0; k < 5; k++) {
          double xx[3] = {x0[0], x0[1], -k * e};
          f[k] = full(K, h, xx, xi);
        }
        double complex dz =
            (25.0 * f[0] - 48.0 * f[1] + 36.0 * f[2] - 16.0 * f[3] + 3.0 * f[4]) / (12.0 * e);
        double efs = cabs(dz - K * f[0]) / (K * cabs(f[0]) + cabs(dz));
        /* seabed */
        double complex g[5];
        for (int k = 0; k < 5; k++) {
          double xx[3] = {x0[0], x0[1], -h + k * e};
          g[k] = full(K, h, xx, xi);
        }
        double complex dzb =
            (-25.0 * g[0] + 48.0 * g[1] - 36.0 * g[2] + 16.0 * g[3] - 3.0 * g[4]) / (12.0 * e);
        double esb = cabs(dzb) / (cabs(g[0]) / h);
        if (efs > wfs) wfs = efs;
        if (esb > wsb) wsb = esb;
        /* gradient of Gw against central differences at a mid-depth point */
        double xm[3] = {x0[0], x0[1], -3.0};
        double complex gw, gr[3];
        hd_bem_green_wave_depth(K, h, xm, xi, &gw, gr);
        for (int d = 0; d < 3; d++) {
          double complex fd = cdiff(K, h, xm, xi, d);
          double eg = cabs(fd - gr[d]) / (cabs(gr[0]) + cabs(gr[1]) + cabs(gr[2]) + K * K);
          if (eg > wgr) wgr = eg;
        }
        /* dGw/dzeta (the source point's depth) */
        double complex gw2, gr2[3], gt;
        hd_bem_green_wave_depth_ex(K, h, xm, xi, &gw2, gr2, &gt, 1);
        double eg = cabs(cdiff(K, h, xm, xi, 3) - gt) / (cabs(gr[0]) + cabs(gr[1]) + cabs(gr[2]) + K * K);
        if (eg > wgr) wgr = eg;
        if (cabs(gw2 - gw) > 1e-6 * cabs(gw)) wgr = 1; /* the fast deep part, to 1e-6 */
      }
  printf("  free surface %.2e, seabed %.2e, gradient in x and zeta %.2e (relative)\n", wfs, wsb, wgr);
  assert_true(wfs < 1e-6);
  assert_true(wsb < 1e-6);
  assert_true(wgr < 1e-6);
}

static void test_integral_vs_series(void **st) {
  (void)st;
  const double h = 20.0, Ks[4] = {0.01, 0.05, 0.3, 1.5};
  const double Rh[5] = {0.3, 0.5, 0.8, 1.5, 3.0};
  const double zz[4][2] = {{-0.5, -2.0}, {0.0, -10.0}, {-19.0, -1.0}, {-15.0, -17.0}};
  double worst = 0, wg = 0;
  for (int a = 0; a < 4; a++)
    for (int b = 0; b < 5; b++)
      for (int c = 0; c < 4; c++) {
        double x[3] = {Rh[b] * h * 0.8, Rh[b] * h * 0.6, zz[c][0]}, xi[3] = {0, 0, zz[c][1]};
        double complex g1, g2, d1[3], d2[3];
        hd_bem_green_depth_integral(Ks[a], h, x, xi, &g1, d1);
        hd_bem_green_depth_series(Ks[a], h, x, xi, &g2, d2);
        double e = rel(g1, g2) / (Ks[a] > 0.05 ? 1.0 : 1.0);
        double sc = cabs(d2[0]) + cabs(d2[1]) + cabs(d2[2]);
        if (sc < 1e-3) sc = 1e-3;
        double eg = (cabs(d1[0] - d2[0]) + cabs(d1[1] - d2[1]) + cabs(d1[2] - d2[2])) / sc;
        if (e > worst) worst = e;
        if (eg > wg) wg = eg;
      }
  printf("  integral form vs series: value %.2e, gradient %.2e (relative to max(1, |.|))\n",
         worst, wg);
  assert_true(worst < 1e-7);
  assert_true(wg < 1e-6);
}

static void test_deep_limit(void **st) {
  (void)st;
  const double K = 0.2, Khs[4] = {50.0, 100.0, 200.0, 500.0};
  const double pts[4][6] = {{1, 0, -0.5, 0, 0, -1}, {5, 3, -2, 0, 0, -3},
                            {0.2, 0.1, -0.01, 0, 0, -0.02}, {30, 10, -1, 0, 0, -4}};
  double prev = INFINITY;
  for (int a = 0; a < 4; a++) {
    double h = Khs[a] / K, worst = 0;
    for (int p = 0; p < 4; p++) {
      double complex g1, g2, d1[3], d2[3];
      hd_bem_green_wave_depth(K, h, pts[p], pts[p] + 3, &g1, d1);
      hd_bem_green_wave(K, pts[p], pts[p] + 3, &g2, d2);
      double e = cabs(g1 - g2) / cabs(g2);
      for (int d = 0; d < 3; d++) {
        double ed = cabs(d1[d] - d2[d]) / (cabs(d2[0]) + cabs(d2[1]) + cabs(d2[2]));
        if (ed > e) e = ed;
      }
      if (e > worst) worst = e;
    }
    printf("  K h = %g: finite vs deep %.2e\n", Khs[a], worst);
    /* the seabed's non-wave influence: algebraic in 1/h (a dipole 2h away) */
    assert_true(worst < 1e-5 * pow(50.0 / Khs[a], 2));
    assert_true(worst < prev);
    prev = worst;
  }
}

static void test_reciprocity(void **st) {
  (void)st;
  const double h = 15.0, K = 0.15;
  const double pts[3][6] = {{1, 2, -0.5, -1, 0.5, -7}, {0.1, 0, -14, 0, 0, -0.1},
                            {12, -5, -3, 0, 0, -11}};
  double worst = 0;
  for (int p = 0; p < 3; p++) {
    double complex a, b;
    hd_bem_green_wave_depth(K, h, pts[p], pts[p] + 3, &a, NULL);
    hd_bem_green_wave_depth(K, h, pts[p] + 3, pts[p], &b, NULL);
    double e = rel(a, b);
    if (e > worst) worst = e;
  }
  printf("  reciprocity %.2e\n", worst);
  assert_true(worst < 1e-10);
}

static void test_far_field(void **st) {
  (void)st;
  const double h = 12.0, K = 0.4, z = -2.0, zeta = -5.0;
  double k0 = hd_bem_wavenumber(K, h);
  double worst = 0;
  for (int i = 0; i < 3; i++) {
    double R = 150.0 + 7.3 * i;
    double x[3] = {R, 0, z}, xi[3] = {0, 0, zeta};
    double complex g;
    hd_bem_green_depth_integral(K, h, x, xi, &g, NULL);
    double a = k0 * h;
    double complex H0 = j0(k0 * R) + I * y0(k0 * R);
    double r = hypot(R, z - zeta), r1 = hypot(R, z + zeta);
    double complex ref = 2.0 * M_PI * I * k0 * cosh(k0 * (z + h)) * cosh(k0 * (zeta + h)) /
                             (a + sinh(a) * cosh(a)) * H0 -
                         1.0 / r - 1.0 / r1;
    double e = cabs(g - ref) / cabs(ref);
    if (e > worst) worst = e;
  }
  printf("  far field k0 R ~ %.0f: %.2e relative\n", k0 * 150, worst);
  assert_true(worst < 1e-6);
}

int main(void) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_bessel_k),        cmocka_unit_test(test_boundary_conditions),
      cmocka_unit_test(test_integral_vs_series), cmocka_unit_test(test_deep_limit),
      cmocka_unit_test(test_reciprocity),     cmocka_unit_test(test_far_field),
  };
  return cmocka_run_group_tests(t, NULL, NULL);
}
