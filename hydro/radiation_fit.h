/* State-space realisation of a radiation impulse response K(t), one DOF pair
 * at a time:  x' = A x + b v_j,  F_i = -c^T x,  so that c^T e^{A t} b ~ K_ij(t).
 *
 * Method (Kung's / the eigensystem realisation algorithm): sample K at dt,
 * stack the samples in a Hankel matrix, SVD, and read the discrete poles of
 * the order-n truncation; map them to continuous poles s = ln(z)/dt; reflect
 * any pole with Re s >= 0 into the left half plane (stability enforced);
 * then fit the residues by least squares to the samples. The order is the
 * smallest n whose relative error in K(t) is below `tol` (else the best up to
 * max_order). The realisation is in real modal form: 1x1 blocks for real
 * poles, 2x2 blocks [s_r -s_i; s_i s_r] for complex pairs. */
#ifndef HYDRODE_HYDRO_RADIATION_FIT_H
#define HYDRODE_HYDRO_RADIATION_FIT_H

#include <stddef.h>

typedef struct hd_ss_opts {
  double dt;       /* s, sampling of K for the fit */
  double tmax;     /* s, length of K used */
  int max_order;   /* largest order tried */
  double tol;      /* target relative L2 error of K(t) */
} hd_ss_opts;

hd_ss_opts hd_ss_opts_default(void); /* dt 0.1 s, tmax 60 s, max_order 16, tol 0.01 */

typedef struct hd_ss_pair {
  int i, j;          /* force DOF, velocity DOF (0..5 within their bodies) */
  int jb;            /* database body whose velocity drives the pair (the force's own, or another) */
  int order;         /* states (0: K negligible, nothing fitted) */
  double *A;         /* order x order, row-major */
  double *b;         /* order */
  double *c;         /* order */
  double err_K;      /* relative L2 error of K(t) over [0, tmax] */
  double err_B;      /* relative L2 error of B(w) over the database frequencies */
  double max_re;     /* largest real part of the poles (1/s), < 0 */
  int nreflected;    /* unstable poles reflected into the left half plane */
} hd_ss_pair;

/* Fit samples K[k * kstride], k = 0 .. nt-1 at spacing opts->dt; B[m * bstride]
 * at w[m], m = 0 .. nw-1, is the damping the error of B is measured against.
 * Returns 0, or HD_ENUMERIC / HD_ENOMEM with a message. */
int hd_ss_fit(const double *K, int kstride, int nt, const double *w, const double *B, int bstride,
              int nw, const hd_ss_opts *opts, hd_ss_pair *out, char *err, size_t errlen);

void hd_ss_pair_free(hd_ss_pair *p);

/* Damping and added-mass change of a fitted pair at frequency w:
 * B(w) = Re H(iw) and A(w) - A_inf = Im H(iw) / w with H(s) = c^T (s I - A)^-1 b
 * (H(iw) = int K e^{-iwt} dt = B + iw (A - A_inf)). */
void hd_ss_pair_frequency(const hd_ss_pair *p, double w, double *B, double *dA);

#endif
