/* The lid's log-singular integral (bem_solver.h).
 *
 * With the collocation point p and the source panel both on the lid
 * (z = 0), the wave part of G is 2K F(KR, 0) + 2 pi i K J0(KR), and
 * F(X, 0) = -(pi/2) [H0(X) + Y0(X)] = -(ln(X/2) + gamma) J0(X) + O(X): the
 * singularity -2K ln R is integrable but spoils Gauss points near it. The
 * solver subtracts it at the Gauss points and adds its exact integral:
 * in the panel's plane, with u = q - p and R = |u|,
 *   div_q (u (ln R / 2 - 1/4)) = ln R,
 * so by Gauss's theorem int_P ln R dS = sum_k d_k int_{edge k} (ln R / 2 - 1/4) ds,
 * d_k the distance from p to edge k's line (positive when p is inside),
 * and along an edge at distance d, with t the coordinate from the foot of
 * the perpendicular, int ln sqrt(d^2 + t^2) dt = t ln sqrt(d^2 + t^2) - t + d atan(t/d).
 * The next term, -2K^2 R (from the Struve function H0), has a kink at R = 0
 * and is treated alike: div_q (u R / 3) = R, and
 * int sqrt(d^2 + t^2) dt = (t sqrt(d^2 + t^2) + d^2 asinh(t/|d|)) / 2.
 * The results do not depend on the panel's orientation. */
#include "hydro/bem/bem_solver.h"

#include <math.h>

static double prim(double d, double t) { return 0.5 * t * log(d * d + t * t) - t + d * atan(t / d); }

static double prim_r(double d, double t) {
  return 0.5 * (t * sqrt(d * d + t * t) + d * d * asinh(t / d));
}

void hd_bem_lid_panel(const double *v, int nv, const double p[3], double *ilog, double *ir) {
  double e1[3], e2[3], n[3]; /* the normal from the diagonals (a triangle: two edges) */
  for (int k = 0; k < 3; k++) {
    e1[k] = nv == 4 ? v[6 + k] - v[k] : v[3 + k] - v[k];
    e2[k] = nv == 4 ? v[9 + k] - v[3 + k] : v[6 + k] - v[k];
  }
  n[0] = e1[1] * e2[2] - e1[2] * e2[1];
  n[1] = e1[2] * e2[0] - e1[0] * e2[2];
  n[2] = e1[0] * e2[1] - e1[1] * e2[0];
  double ln = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int k = 0; k < 3; k++) n[k] /= ln;
  double sum = 0, sr = 0;
  for (int k = 0; k < nv; k++) {
    const double *q0 = v + 3 * k, *q1 = v + 3 * ((k + 1) % nv);
    double t[3], r0[3];
    for (int c2 = 0; c2 < 3; c2++) {
      t[c2] = q1[c2] - q0[c2];
      r0[c2] = q0[c2] - p[c2];
    }
    double s = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (s <= 0) continue;
    for (int c2 = 0; c2 < 3; c2++) t[c2] /= s;
    double m[3] = {t[1] * n[2] - t[2] * n[1], t[2] * n[0] - t[0] * n[2], t[0] * n[1] - t[1] * n[0]};
    double d = r0[0] * m[0] + r0[1] * m[1] + r0[2] * m[2];
    if (fabs(d) <= 1e-14 * s) continue; /* p on the edge's line: no contribution */
    double ta = r0[0] * t[0] + r0[1] * t[1] + r0[2] * t[2];
    double ad = fabs(d);
    sum += d * (0.5 * (prim(ad, ta + s) - prim(ad, ta)) - 0.25 * s);
    sr += d * (prim_r(ad, ta + s) - prim_r(ad, ta)) / 3.0;
  }
  *ilog = sum;
  *ir = sr;
}
