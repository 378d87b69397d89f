/* Eigenfunction matching for a floating truncated vertical cylinder in
 * finite depth (cylinder_meem.h). Time factor e^{-i w t}, z up, u = z + h.
 *
 * Outside (r > a, 0 < u < h): phi = cos(m theta) sum_j D_j R_j(r) Z_j(u) with
 *   Z_0 = cosh(k0 u) / cosh(k0 h), k0 tanh(k0 h) = K, R_0 = H_m(k0 r) / H_m(k0 a),
 *   Z_j = cos(k_j u),  k_j tan(k_j h) = -K,       R_j = K_m(k_j r) / K_m(k_j a),
 * H_m the outgoing Hankel function H^(1)_m. In the gap (r < a, 0 < u < g,
 * g = h - d): phi = phi_p + cos(m theta) sum_n C_n psi_n(r) cos(l_n u),
 * l_n = n pi / g, psi_n = I_m(l_n r) / I_m(l_n a) (psi_0 = 1 in heave, r/a in
 * surge), and for heave the particular solution phi_p = (u^2 - r^2/2) / (2g)
 * that carries the bottom's unit normal velocity (d phi/dz = 1 at u = g).
 * Matching at r = a: the potential projected on cos(l_n u) over the gap, the
 * radial velocity (the gap's below, the wall's above: 0 in heave, cos theta
 * in surge) on Z_j over the depth. Forces by the pressure on the bottom
 * (heave) and the wall (surge), A = -rho Re int phi n dS, B = -rho w Im, n
 * into the fluid, as hydro/bem. */
#include "cylinder_meem.h"

#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* j0, j1, y0, y1 */
#endif
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

static double root_k0(double K, double h) {
  double k = K > 1 / h ? K : sqrt(K / h);
  for (int i = 0; i < 200; i++) {
    double t = tanh(k * h), f = k * t - K, fp = t + k * h * (1 - t * t);
    double dk = f / fp;
    k -= dk;
    if (fabs(dk) < 1e-16 * k) break;
  }
  return k;
}

/* k sin(kh) + K cos(kh) = 0 in ((j - 1/2) pi/h, j pi/h), by bisection. */
static double root_kj(double K, double h, int j) {
  double lo = (j - 0.5) * M_PI / h, hi = j * M_PI / h;
  double flo = lo * sin(lo * h) + K * cos(lo * h);
  for (int i = 0; i < 200; i++) {
    double mid = 0.5 * (lo + hi), f = mid * sin(mid * h) + K * cos(mid * h);
    if ((f > 0) == (flo > 0)) {
      lo = mid;
      flo = f;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

/* I_{m+1}(x) / I_m(x), x > 0, by the backward recurrence of the ratios
 * r_nu = 1 / (2 (nu + 1) / x + r_{nu + 1}). */
static double i_ratio(int m, double x) {
  double r = 0;
  for (int nu = (int)(x + 80); nu >= m; nu--) r = 1.0 / (2.0 * (nu + 1) / x + r);
  return r;
}

/* e^x K0(x), e^x K1(x), x > 0: int_0^inf e^{-x (cosh t - 1)} cosh(nu t) dt
 * by the trapezoidal rule (exponentially convergent for this integrand). */
static void k_scaled(double x, double *k0, double *k1) {
  double tau = fmin(0.05, 0.25 / sqrt(x)), tmax = acosh(1 + 45 / x);
  double a0 = 0.5, a1 = 0.5;
  for (int j = 1; j * tau <= tmax; j++) {
    double t = j * tau, e = exp(-x * (cosh(t) - 1));
    a0 += e;
    a1 += e * cosh(t);
  }
  *k0 = a0 * tau;
  *k1 = a1 * tau;
}

/* One angular mode: m = 0 heave, m = 1 surge. Returns the body integral
 * int phi n_i dS (heave: over the bottom with n_3 = -1; surge: over the wall
 * with n_1 = cos theta). */
static int solve_mode(int mode, double a, double d, double h, double K, int N,
                      double complex *force) {
  double g = h - d, k0 = root_k0(K, h);
  int n1 = N + 1, nn = 2 * n1;
  double complex *M = calloc((size_t)nn * nn, sizeof *M), *b = calloc(nn, sizeof *b);
  double *kj = malloc(sizeof *kj * n1), *Nj = malloc(sizeof *Nj * n1), *Wg = malloc(sizeof *Wg * n1),
         *Ww = malloc(sizeof *Ww * n1), *L = malloc(sizeof *L * (size_t)n1 * n1);
  double complex *Rp = malloc(sizeof *Rp * n1);
  double *psip = malloc(sizeof *psip * n1);
  lapack_int *piv = malloc(sizeof *piv * nn);
  int rc = -1;
  if (!M || !b || !kj || !Nj || !Wg || !Ww || !L || !Rp || !psip || !piv) goto done;
  /* sinh(k0 u) / cosh(k0 h) and cosh(k0 u) / cosh(k0 h) without overflow */
  double eh = exp(-2 * k0 * h), den = 1 + eh;
#define SHC(u) ((exp(k0 * ((u) - h)) - exp(-k0 * ((u) + h))) / den)
  for (int j = 0; j <= N; j++) {
    double k = j == 0 ? k0 : root_kj(K, h, j);
    kj[j] = k;
    if (j == 0) {
      double sech = 2 * exp(-k0 * h) / den;
      Nj[0] = 0.5 * h * sech * sech + 0.5 * tanh(k0 * h) / k0;
      Wg[0] = SHC(g) / k0;                       /* int_0^g Z_0 du */
      Ww[0] = (tanh(k0 * h) - SHC(g)) / k0;      /* int_g^h Z_0 du */
      double x = k0 * a;
      double complex H0 = j0(x) + I * y0(x), H1 = j1(x) + I * y1(x);
      Rp[0] = mode == 0 ? -k0 * H1 / H0 : k0 * (H0 / H1 - 1 / x);
    } else {
      Nj[j] = 0.5 * h + sin(2 * k * h) / (4 * k);
      Wg[j] = sin(k * g) / k;
      Ww[j] = (sin(k * h) - sin(k * g)) / k;
      double K0s, K1s, x = k * a;
      k_scaled(x, &K0s, &K1s);
      Rp[j] = mode == 0 ? -k * K1s / K0s : -k * (K0s / K1s + 1 / x);
    }
    for (int n = 0; n <= N; n++) {
      double l = n * M_PI / g, sg = n % 2 ? -1.0 : 1.0, v;
      if (j == 0) v = sg * k * SHC(g) / (k * k + l * l);
      else if (fabs(k * k - l * l) > 1e-12 * (k * k + l * l)) v = sg * k * sin(k * g) / (k * k - l * l);
      else v = 0.5 * g;
      L[(size_t)j * n1 + n] = v;
    }
  }
#undef SHC
  for (int n = 0; n <= N; n++) {
    double l = n * M_PI / g;
    if (mode == 0) psip[n] = n == 0 ? 0 : l * i_ratio(0, l * a);
    else psip[n] = n == 0 ? 1 / a : l * (1 / i_ratio(0, l * a) - 1 / (l * a));
  }
  /* Rows 0..N: potential on cos(l_n u); unknowns C_0..C_N then D_0..D_N. */
  for (int n = 0; n <= N; n++) {
    double complex *row = M + (size_t)n * nn;
    row[n] = -g * (n == 0 ? 1.0 : 0.5);
    for (int j = 0; j <= N; j++) row[n1 + j] = L[(size_t)j * n1 + n];
    if (mode == 0) {
      double l = n * M_PI / g;
      b[n] = n == 0 ? g * g / 6 - a * a / 4 : (n % 2 ? -1.0 : 1.0) / (l * l);
    }
  }
  /* Rows N+1..: radial velocity on Z_j. */
  for (int j = 0; j <= N; j++) {
    double complex *row = M + (size_t)(n1 + j) * nn;
    row[n1 + j] = Rp[j] * Nj[j];
    for (int n = 0; n <= N; n++) row[n] = -psip[n] * L[(size_t)j * n1 + n];
    b[n1 + j] = mode == 0 ? -a / (2 * g) * Wg[j] : Ww[j];
  }
  if (LAPACKE_zgesv(LAPACK_ROW_MAJOR, nn, 1, M, nn, piv, b, 1) != 0) goto done;
  if (mode == 0) {
    double complex s = (g * g * a * a / 2 - a * a * a * a / 8) / (2 * g) + b[0] * a * a / 2;
    for (int n = 1; n <= N; n++) {
      double l = n * M_PI / g;
      s += b[n] * (n % 2 ? -1.0 : 1.0) * a * i_ratio(0, l * a) / l;
    }
    *force = -2 * M_PI * s; /* n_3 = -1 on the bottom */
  } else {
    double complex s = 0;
    for (int j = 0; j <= N; j++) s += b[n1 + j] * Ww[j];
    *force = M_PI * a * s;
  }
  rc = 0;
done:
  free(M);
  free(b);
  free(kj);
  free(Nj);
  free(Wg);
  free(Ww);
  free(L);
  free(Rp);
  free(psip);
  free(piv);
  return rc;
}

int meem_cylinder(double a, double d, double h, double K, double g, double rho, int N,
                  double *A11, double *B11, double *A33, double *B33) {
  if (!(a > 0) || !(d > 0) || !(h > d) || !(K > 0) || !(g > 0) || N < 1) return -1;
  double w = sqrt(g * K);
  double complex f1, f3;
  if (solve_mode(1, a, d, h, K, N, &f1) || solve_mode(0, a, d, h, K, N, &f3)) return -1;
  *A11 = -rho * creal(f1);
  *B11 = -rho * w * cimag(f1);
  *A33 = -rho * creal(f3);
  *B33 = -rho * w * cimag(f3);
  return 0;
}
