/* The finite-depth Green function tabulated once per frequency (bem_internal.h).
 *
 * green_finite.c writes Gw_h = Re Gw_deep + 1/r2 + PV int_0^inf W dk + i pi
 * Res_k0 with W = (k + K) E J0(kR) / D - (k + K) e^{k v1} J0(kR) / (k - K).
 * With s = z + zeta, d = z - zeta, E = e^{ks} + e^{k(d - 2h)} + e^{-k(d + 2h)}
 * + e^{-k(s + 4h)}, and 1/D - 1/(k - K) = (k + K) e^{-2kh} / ((k - K) D) (no
 * cancellation of two large terms near k = K), the integral is
 *   F1(R, s) + F2(R, |d|),
 *   F1 = PV int (k + K) J0(kR) [(k + K) e^{k(s - 2h)} / ((k - K) D) + e^{-k(s + 4h)} / D] dk,
 *   F2 = PV int (k + K) J0(kR) [e^{k(d - 2h)} + e^{-k(d + 2h)}] / D dk,
 * two functions of two variables, smooth (their integrands decay at least
 * like e^{-k h}, and what varies on the scale 1/K is of size e^{-2Kh}, see
 * docs/theory/bem.md): tabulated on a grid of step h/80 over the mesh's R
 * and depths, with nodal values and first and mixed derivatives from the
 * same quadrature, and interpolated by bicubic Hermite patches.
 *
 * The quadrature is green_finite.c's (hd_bem_depth_kpanels): composite
 * 8-point Gauss-Legendre on panels no wider than min(2/h, 2.5/Rmax),
 * breakpoints at K and k0, cut at L = max(K, k0) + 36/a (36/a when
 * max(K, k0) a > 72), a = 2h - |zmin| the slowest decay over the table; the poles k0, K (F1) and -k0 (k0 h < 10)
 * subtracted: F = sum_q w_q g(k_q) + sum_p res_p (ln(|L - p|/|p|) - sum_q
 * w_q/(k_q - p)), the residues res_p functions of (R, s) in closed form. Since
 * D(k0) = 0 gives (k0 + K) e^{-2 k0 h} / (k0 - K) = 1, the k0 residue of F1 +
 * F2 is (k0 + K) E(k0) J0(k0 R) / D'(k0), the coefficient of the imaginary
 * part; F1's residue at K is -2K e^{Ks} J0(KR). */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* j0, j1 */
#endif
#include "hydro/bem/bem_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void bem_depth_table_free(bem_depth_table *t) {
  if (!t) return;
  free(t->f1);
  free(t->f2);
  t->f1 = t->f2 = NULL;
}

/* The k nodes and weights over [0, L] (hd_bem_depth_kpanels' panels);
 * returns their count (<= cap) or -1. */
static int k_nodes(double K, double h, double k0, double a, double Rmax, double *kq, double *wq,
                   int cap, double *Lout) {
  double bp[4], wmax;
  int nb = hd_bem_depth_kpanels(K, h, k0, a, Rmax, bp, Lout, &wmax), n = 0;
  for (int b = 0; b + 1 < nb; b++) {
    double lo = bp[b], len = bp[b + 1] - lo;
    int np = (int)ceil(len / wmax);
    if (np < 1) np = 1;
    double w = len / np;
    for (int p = 0; p < np; p++)
      for (int g = 0; g < 8; g++) {
        if (n == cap) return -1;
        hd_bem_gl8(g, lo + (p + 0.5) * w, w, &kq[n], &wq[n]);
        n++;
      }
  }
  return n;
}

/* One k node's share of a row of nodes: the two exponentials of each node
 * (up growing like e^{k s}, down falling like e^{-k s}) times w J0(kR) and
 * w d/dR J0(kR) into (F, F_R, F_s, F_Rs). */
static inline void accumulate(double *row, int n, const double *up, const double *down, double k,
                              double wJ0, double wJ1) {
  for (int j = 0; j < n; j++) {
    double f = up[j] + down[j], fs = k * (up[j] - down[j]);
    double *o = row + 4 * j;
    o[0] += wJ0 * f;
    o[1] += wJ1 * f;
    o[2] += wJ0 * fs;
    o[3] += wJ1 * fs;
  }
}

/* A pole p's closed-form part at a node: T (its log minus the quadrature of
 * 1/(k - p)) times its residue r J0(pR), with the derivatives in R, in s or
 * d (rs), and mixed, added to o = (F, F_R, F_s, F_Rs). */
static inline void add_pole(double *o, double T, double r, double rs, double J0, double J1, double p) {
  o[0] += T * r * J0;
  o[1] -= T * r * p * J1;
  o[2] += T * rs * J0;
  o[3] -= T * rs * p * J1;
}

int bem_depth_table_build(bem_depth_table *t, double K, double h, double Rmax, double zmin) {
  memset(t, 0, sizeof *t);
  double k0 = hd_bem_wavenumber(K, h);
  t->K = K;
  t->h = h;
  t->k0 = k0;
  double e2 = exp(-2 * k0 * h);
  double Dp = 1.0 - e2 + 2 * h * (k0 + K) * e2;
  t->c = M_PI * (k0 + K) / Dp;
  t->e4 = exp(-4 * k0 * h);
  if (zmin > 0) zmin = 0;
  if (zmin < -h) zmin = -h;
  double step = h / 80;
  t->nR = Rmax > 0 ? (int)ceil(Rmax / step) : 1;
  if (t->nR < 1) t->nR = 1;
  t->dR = (Rmax > 0 ? Rmax : step) / t->nR;
  t->s0 = 2 * zmin;
  t->ns = (int)ceil(-t->s0 / step);
  if (t->ns < 1) t->ns = 1;
  t->ds = (t->s0 < 0 ? -t->s0 : step) / t->ns;
  t->nd = (int)ceil(-zmin / step);
  if (t->nd < 1) t->nd = 1;
  t->dd = (zmin < 0 ? -zmin : step) / t->nd;
  int n1 = t->ns + 1, n2 = t->nd + 1, nr = t->nR + 1;
  t->f1 = calloc((size_t)nr * n1 * 4, sizeof *t->f1);
  t->f2 = calloc((size_t)nr * n2 * 4, sizeof *t->f2);
  double a = 2 * h + zmin; /* the slowest decay: e^{k(d - 2h)} at |d| = -zmin */
  enum { CAP = 16384 };
  double *kq = malloc(sizeof *kq * CAP), *wq = malloc(sizeof *wq * CAP);
  double L = 0;
  int nq = kq && wq ? k_nodes(K, h, k0, a, t->nR * t->dR, kq, wq, CAP, &L) : -1;
  /* Per k node and depth node: the exponentials (R-independent). */
  double *A1 = NULL, *A4 = NULL, *B = NULL, *C1 = NULL;
  if (nq > 0) {
    A1 = malloc(sizeof *A1 * (size_t)nq * n1); /* (k + K)^2 e^{k(s - 2h)} / ((k - K) D) */
    A4 = malloc(sizeof *A4 * (size_t)nq * n1); /* (k + K) e^{-k(s + 4h)} / D */
    B = malloc(sizeof *B * (size_t)nq * n2);   /* (k + K) [e^{k(d - 2h)}, -e^{-k(d + 2h)}] / D */
    C1 = malloc(sizeof *C1 * (size_t)nq * n2);
  }
  int rc = 0;
  if (!t->f1 || !t->f2 || nq <= 0 || !A1 || !A4 || !B || !C1) {
    rc = -1;
    goto done;
  }
  for (int q = 0; q < nq; q++) {
    double k = kq[q], D = (k - K) - (k + K) * exp(-2 * k * h);
    for (int j = 0; j < n1; j++) {
      double s = t->s0 + j * t->ds;
      A1[(size_t)q * n1 + j] = (k + K) * (k + K) * exp(k * (s - 2 * h)) / ((k - K) * D);
      A4[(size_t)q * n1 + j] = (k + K) * exp(-k * (s + 4 * h)) / D;
    }
    for (int j = 0; j < n2; j++) {
      double d = j * t->dd;
      B[(size_t)q * n2 + j] = (k + K) * exp(k * (d - 2 * h)) / D;
      C1[(size_t)q * n2 + j] = (k + K) * exp(-k * (d + 2 * h)) / D;
    }
  }
  /* The poles' quadrature corrections T_p = ln(|L - p| / |p|) - sum w/(k - p). */
  int neg = k0 * h < 10.0;
  double Tk0 = log(fabs(L - k0) / k0), TK = log(fabs(L - K) / K), Tn = neg ? log((L + k0) / k0) : 0;
  for (int q = 0; q < nq; q++) {
    Tk0 -= wq[q] / (kq[q] - k0);
    TK -= wq[q] / (kq[q] - K);
    if (neg) Tn -= wq[q] / (kq[q] + k0);
  }
  double en = neg ? exp(2 * k0 * h) : 0, Dn = neg ? 1.0 - en + 2 * h * (K - k0) * en : 1;
  double cp = (k0 + K) / Dp, cn = neg ? (K - k0) / Dn : 0;
  for (int i = 0; i <= t->nR; i++) {
    double R = i * t->dR;
    double J0p = j0(k0 * R), J1p = j1(k0 * R), J0K = j0(K * R), J1K = j1(K * R);
    double *row1 = t->f1 + (size_t)i * n1 * 4, *row2 = t->f2 + (size_t)i * n2 * 4;
    for (int q = 0; q < nq; q++) {
      double k = kq[q], J0 = j0(k * R), mJ1 = -k * j1(k * R), w = wq[q];
      accumulate(row1, n1, A1 + (size_t)q * n1, A4 + (size_t)q * n1, k, w * J0, w * mJ1);
      accumulate(row2, n2, B + (size_t)q * n2, C1 + (size_t)q * n2, k, w * J0, w * mJ1);
    }
    /* Residues times their corrections, with their R and s (d) derivatives;
     * J0 is even, so the pole -k0 has J0(k0 R) and d/dR = -k0 J1(k0 R) too. */
    for (int j = 0; j < n1; j++) {
      double s = t->s0 + j * t->ds, *o = row1 + 4 * j;
      double ep = exp(k0 * s), em = exp(-k0 * (s + 4 * h)), eK = exp(K * s);
      add_pole(o, Tk0, cp * (ep + em), cp * k0 * (ep - em), J0p, J1p, k0); /* e^{k0 s} + e^{-k0 (s + 4h)} */
      add_pole(o, TK, -2 * K * eK, -2 * K * K * eK, J0K, J1K, K);
      if (neg) { /* e^{-k0 s} + e^{k0 (s + 4h)} */
        double a = exp(-k0 * s), b = exp(k0 * (s + 4 * h));
        add_pole(o, Tn, cn * (a + b), cn * k0 * (b - a), J0p, J1p, k0);
      }
    }
    for (int j = 0; j < n2; j++) {
      double d = j * t->dd, *o = row2 + 4 * j;
      double ep = exp(k0 * (d - 2 * h)), em = exp(-k0 * (d + 2 * h));
      add_pole(o, Tk0, cp * (ep + em), cp * k0 * (ep - em), J0p, J1p, k0);
      if (neg) { /* e^{-k0 (d - 2h)} + e^{k0 (d + 2h)} */
        double a = exp(-k0 * (d - 2 * h)), b = exp(k0 * (d + 2 * h));
        add_pole(o, Tn, cn * (a + b), cn * k0 * (b - a), J0p, J1p, k0);
      }
    }
  }
done:
  free(kq);
  free(wq);
  free(A1);
  free(A4);
  free(B);
  free(C1);
  if (rc) bem_depth_table_free(t);
  return rc;
}

/* Bicubic Hermite patch of the table f ([nx + 1][ny + 1][4], steps hx, hy)
 * at (x, y) inside it: the value and its two derivatives. */
static inline void patch(const double *f, int nx, int ny, double hx, double hy, double x, double y,
                         double *v, double *vx, double *vy) {
  double u = x / hx, w = y / hy;
  int i = (int)u, j = (int)w;
  if (i >= nx) i = nx - 1;
  if (j >= ny) j = ny - 1;
  double t = u - i, r = w - j;
  double h0[2] = {(1 + 2 * t) * (1 - t) * (1 - t), t * t * (3 - 2 * t)};
  double h1[2] = {t * (1 - t) * (1 - t) * hx, t * t * (t - 1) * hx};
  double d0[2] = {-6 * t * (1 - t) / hx, 6 * t * (1 - t) / hx};
  double d1[2] = {(1 - t) * (1 - 3 * t), t * (3 * t - 2)};
  double g0[2] = {(1 + 2 * r) * (1 - r) * (1 - r), r * r * (3 - 2 * r)};
  double g1[2] = {r * (1 - r) * (1 - r) * hy, r * r * (r - 1) * hy};
  double e0[2] = {-6 * r * (1 - r) / hy, 6 * r * (1 - r) / hy};
  double e1[2] = {(1 - r) * (1 - 3 * r), r * (3 * r - 2)};
  double a = 0, ax = 0, ay = 0;
  for (int p = 0; p < 2; p++)
    for (int q = 0; q < 2; q++) {
      const double *c = f + ((size_t)(i + p) * (ny + 1) + (j + q)) * 4;
      a += c[0] * h0[p] * g0[q] + c[1] * h1[p] * g0[q] + c[2] * h0[p] * g1[q] + c[3] * h1[p] * g1[q];
      ax += c[0] * d0[p] * g0[q] + c[1] * d1[p] * g0[q] + c[2] * d0[p] * g1[q] + c[3] * d1[p] * g1[q];
      ay += c[0] * h0[p] * e0[q] + c[1] * h1[p] * e0[q] + c[2] * h0[p] * e1[q] + c[3] * h1[p] * e1[q];
    }
  *v = a;
  *vx = ax;
  *vy = ay;
}

void bem_green_wave_depth_tab(const bem_depth_table *t, const double x[3], const double xi[3],
                              double complex *gw, double complex grad[3], double complex *gzeta) {
  double dx = x[0] - xi[0], dy = x[1] - xi[1], R = sqrt(dx * dx + dy * dy);
  double z = x[2] < 0 ? x[2] : 0, zeta = xi[2] < 0 ? xi[2] : 0, h = t->h, k0 = t->k0;
  double s = z + zeta, d = z - zeta, ad = fabs(d);
  if (R > t->nR * t->dR * (1 + 1e-12) || s < t->s0 * (1 + 1e-12) || ad > t->nd * t->dd * (1 + 1e-12)) {
    hd_bem_green_wave_depth_ex(t->K, h, x, xi, gw, grad, gzeta, 1);
    return;
  }
  double complex gd, gg[3];
  hd_bem_green_wave_fast(t->K, x, xi, &gd, grad ? gg : NULL);
  double F1, F1R, F1s, F2, F2R, F2d;
  patch(t->f1, t->nR, t->ns, t->dR, t->ds, R, s - t->s0, &F1, &F1R, &F1s);
  patch(t->f2, t->nR, t->nd, t->dR, t->dd, R, ad, &F2, &F2R, &F2d);
  double J0, J1;
  hd_bem_bessel_j01_fast(k0 * R, &J0, &J1);
  /* E(k0) = e^{k0 s} + e^{-k0 (s + 4h)} + e^{k0 (d - 2h)} + e^{-k0 (d + 2h)} */
  double es = exp(k0 * s), ed = exp(k0 * (d - 2 * h));
  /* e^{-k0 (s + 4h)} = e^{-4 k0 h} / e^{k0 s}, unless that underflowed */
  double ems = es > 1e-250 ? t->e4 / es : exp(-k0 * (s + 4 * h));
  double emd = ed > 1e-250 ? t->e4 / ed : exp(-k0 * (d + 2 * h));
  double E = es + ems + ed + emd, c = t->c;
  double zi = s + 2 * h, r2 = sqrt(R * R + zi * zi);
  *gw = creal(gd) + 1.0 / r2 + F1 + F2 + I * c * E * J0;
  if (!grad) return;
  double ir3 = 1.0 / (r2 * r2 * r2), sd = d < 0 ? -1.0 : 1.0;
  double complex dR = F1R + F2R - I * c * E * k0 * J1;
  grad[0] = creal(gg[0]) - dx * ir3 + (R > 0 ? dR * dx / R : 0);
  grad[1] = creal(gg[1]) - dy * ir3 + (R > 0 ? dR * dy / R : 0);
  grad[2] = creal(gg[2]) - zi * ir3 + F1s + sd * F2d + I * c * k0 * (es - ems + ed - emd) * J0;
  if (gzeta) *gzeta = creal(gg[2]) - zi * ir3 + F1s - sd * F2d + I * c * k0 * (es - ems - ed + emd) * J0;
}
