/* Radiation state-space fit (radiation_fit.h). */
#include "hydro/radiation_fit.h"

#include <complex.h>
#include <hydrode/hd_error.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

hd_ss_opts hd_ss_opts_default(void) {
  hd_ss_opts o = {0.1, 60.0, 16, 0.01};
  return o;
}

void hd_ss_pair_free(hd_ss_pair *p) {
  if (!p) return;
  free(p->A);
  free(p->b);
  free(p->c);
  p->A = p->b = p->c = NULL;
  p->order = 0;
}

/* Poles in the continuous domain from the order-n ERA truncation. Keeps one
 * pole of each conjugate pair (Im > 0) and the real poles; drops poles at
 * the Nyquist frequency (negative real z), which are artefacts of sampling. */
static int era_poles(const double *U, const double *S, const double *VT, const double *H1, int r,
                     int c, int n, double dt, double complex *poles, double *work) {
  /* Ad = S^-1/2 U_n^T H1 V_n S^-1/2 (U r x r col-major, VT c x c col-major). */
  double *T = work, *Ad = work + (size_t)n * c;
  for (int a = 0; a < n; a++)
    for (int q = 0; q < c; q++) {
      double s = 0;
      for (int k = 0; k < r; k++) s += U[k + (size_t)r * a] * H1[k + (size_t)r * q];
      T[a + (size_t)n * q] = s;
    }
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) {
      double s = 0;
      for (int q = 0; q < c; q++) s += T[a + (size_t)n * q] * VT[b + (size_t)c * q];
      Ad[a + (size_t)n * b] = s / sqrt(S[a] * S[b]);
    }
  double wr[64], wi[64];
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, Ad, n, wr, wi, NULL, 1, NULL, 1) != 0) return -1;
  int np = 0;
  for (int k = 0; k < n; k++) {
    double complex z = wr[k] + I * wi[k];
    if (wi[k] < 0) continue;
    if (wi[k] == 0 && wr[k] <= 0) continue;
    poles[np++] = clog(z) / dt;
  }
  return np;
}

/* Least-squares residues for the given poles; returns the K error. Column
 * layout: real pole -> e^{st}; pair -> 2 e^{st} cos, -2 e^{st} sin. */
static double fit_residues(const double *K, int kstride, int nt, double dt, const double complex *poles,
                           int np, double *coef, double *M, double *rhs) {
  int ncol = 0;
  for (int p = 0; p < np; p++) ncol += cimag(poles[p]) == 0 ? 1 : 2;
  for (int k = 0; k < nt; k++) {
    double t = k * dt;
    int col = 0;
    for (int p = 0; p < np; p++) {
      double e = exp(creal(poles[p]) * t), wt = cimag(poles[p]) * t;
      if (cimag(poles[p]) == 0) {
        M[k + (size_t)nt * col++] = e;
      } else {
        M[k + (size_t)nt * col++] = 2 * e * cos(wt);
        M[k + (size_t)nt * col++] = -2 * e * sin(wt);
      }
    }
    rhs[k] = K[(size_t)k * kstride];
  }
  double *Mcopy = M + (size_t)nt * ncol;
  memcpy(Mcopy, M, sizeof(double) * (size_t)nt * ncol);
  double *r2 = rhs + nt;
  memcpy(r2, rhs, sizeof(double) * nt);
  if (LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', nt, ncol, 1, Mcopy, nt, r2, nt) != 0) return INFINITY;
  memcpy(coef, r2, sizeof(double) * ncol);
  double num = 0, den = 0;
  for (int k = 0; k < nt; k++) {
    double f = 0;
    for (int q = 0; q < ncol; q++) f += M[k + (size_t)nt * q] * coef[q];
    num += (f - rhs[k]) * (f - rhs[k]);
    den += rhs[k] * rhs[k];
  }
  return den > 0 ? sqrt(num / den) : 0;
}

static void build_pair(const double complex *poles, int np, const double *coef, hd_ss_pair *p) {
  int n = 0;
  for (int q = 0; q < np; q++) n += cimag(poles[q]) == 0 ? 1 : 2;
  p->order = n;
  p->A = calloc((size_t)n * n, sizeof(double));
  p->b = calloc((size_t)n, sizeof(double));
  p->c = calloc((size_t)n, sizeof(double));
  int k = 0;
  p->max_re = -INFINITY;
  for (int q = 0; q < np; q++) {
    double sr = creal(poles[q]), si = cimag(poles[q]);
    if (sr > p->max_re) p->max_re = sr;
    if (si == 0) {
      p->A[(size_t)k * n + k] = sr;
      p->b[k] = 1;
      p->c[k] = coef[k];
      k++;
    } else {
      /* z = x1 + i x2, z' = s z + v, output 2 Re(r z) = 2 a x1 - 2 b x2. */
      p->A[(size_t)k * n + k] = sr;
      p->A[(size_t)k * n + k + 1] = -si;
      p->A[(size_t)(k + 1) * n + k] = si;
      p->A[(size_t)(k + 1) * n + k + 1] = sr;
      p->b[k] = 1;
      p->c[k] = 2 * coef[k];
      p->c[k + 1] = -2 * coef[k + 1];
      k += 2;
    }
  }
}

void hd_ss_pair_frequency(const hd_ss_pair *p, double w, double *B, double *dA) {
  /* H(iw) = c^T (iw I - A)^-1 b, block by block (modal form). */
  double complex H = 0;
  int n = p->order;
  for (int k = 0; k < n;) {
    double sr = p->A[(size_t)k * n + k];
    if (k + 1 < n && p->A[(size_t)(k + 1) * n + k] != 0) {
      double si = p->A[(size_t)(k + 1) * n + k];
      double complex s = sr + I * si, r = 0.5 * (p->c[k] - I * p->c[k + 1]);
      /* 2 Re(r z) with z = e^{st} has transfer r/(iw - s) + conj(r)/(iw - conj(s)). */
      H += r / (I * w - s) + conj(r) / (I * w - conj(s));
      k += 2;
    } else {
      H += p->c[k] * p->b[k] / (I * w - sr);
      k += 1;
    }
  }
  if (B) *B = creal(H);
  if (dA) *dA = cimag(H) / w; /* H(iw) = B + i w (A - A_inf) */
}

int hd_ss_fit(const double *K, int kstride, int nt, const double *w, const double *B, int bstride,
              int nw, const hd_ss_opts *o, hd_ss_pair *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  double kmax = 0;
  for (int k = 0; k < nt; k++) kmax = fmax(kmax, fabs(K[(size_t)k * kstride]));
  if (kmax == 0) return HD_OK;
  int r = nt / 2, c = nt - r - 1, maxn = o->max_order < 60 ? o->max_order : 60;
  if (maxn > c) maxn = c;
  double *H0 = malloc(sizeof(double) * (size_t)r * c), *H1 = malloc(sizeof(double) * (size_t)r * c);
  double *U = malloc(sizeof(double) * (size_t)r * r), *VT = malloc(sizeof(double) * (size_t)c * c);
  double *S = malloc(sizeof(double) * (size_t)(r < c ? r : c)), *sup = malloc(sizeof(double) * (size_t)r);
  double *work = malloc(sizeof(double) * ((size_t)maxn * c + (size_t)maxn * maxn));
  double *M = malloc(sizeof(double) * (size_t)nt * 2 * (maxn + 2)), *rhs = malloc(sizeof(double) * 2 * nt);
  double complex poles[64], best_poles[64];
  double coef[128], best_coef[128];
  int rc = HD_OK;
  if (!H0 || !H1 || !U || !VT || !S || !sup || !work || !M || !rhs) {
    rc = HD_ENOMEM;
    goto done;
  }
  for (int a = 0; a < r; a++)
    for (int q = 0; q < c; q++) {
      H0[a + (size_t)r * q] = K[(size_t)(a + q) * kstride];
      H1[a + (size_t)r * q] = K[(size_t)(a + q + 1) * kstride];
    }
  double *H0c = malloc(sizeof(double) * (size_t)r * c);
  if (!H0c) {
    rc = HD_ENOMEM;
    goto done;
  }
  memcpy(H0c, H0, sizeof(double) * (size_t)r * c);
  int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'A', 'A', r, c, H0c, r, S, U, r, VT, c, sup);
  free(H0c);
  if (info != 0) {
    snprintf(err, errlen, "SVD of the Hankel matrix failed");
    rc = HD_ENUMERIC;
    goto done;
  }
  double best = INFINITY;
  int best_np = 0, best_refl = 0;
  for (int n = 1; n <= maxn; n++) {
    if (S[n - 1] <= 1e-14 * S[0]) break;
    int np = era_poles(U, S, VT, H1, r, c, n, o->dt, poles, work);
    if (np <= 0) continue;
    int refl = 0;
    for (int q = 0; q < np; q++)
      if (creal(poles[q]) >= 0) {
        /* Reflect into the left half plane, keeping the frequency. */
        poles[q] = -fmax(creal(poles[q]), 1e-3 / o->tmax) + I * cimag(poles[q]);
        refl++;
      }
    double e = fit_residues(K, kstride, nt, o->dt, poles, np, coef, M, rhs);
    if (e < best - 1e-12) {
      best = e;
      best_np = np;
      best_refl = refl;
      memcpy(best_poles, poles, sizeof(double complex) * np);
      int ncol = 0;
      for (int q = 0; q < np; q++) ncol += cimag(poles[q]) == 0 ? 1 : 2;
      memcpy(best_coef, coef, sizeof(double) * ncol);
    }
    if (best < o->tol) break;
  }
  if (best_np == 0) {
    snprintf(err, errlen, "no stable realisation found");
    rc = HD_ENUMERIC;
    goto done;
  }
  build_pair(best_poles, best_np, best_coef, out);
  if (!out->A || !out->b || !out->c) {
    rc = HD_ENOMEM;
    goto done;
  }
  out->err_K = best;
  out->nreflected = best_refl;
  double num = 0, den = 0;
  for (int m = 0; m < nw; m++) {
    double Bf;
    hd_ss_pair_frequency(out, w[m], &Bf, NULL);
    double Bm = B[(size_t)m * bstride];
    num += (Bf - Bm) * (Bf - Bm);
    den += Bm * Bm;
  }
  out->err_B = den > 0 ? sqrt(num / den) : 0;
done:
  free(H0);
  free(H1);
  free(U);
  free(VT);
  free(S);
  free(sup);
  free(work);
  free(M);
  free(rhs);
  if (rc) hd_ss_pair_free(out);
  return rc;
}
