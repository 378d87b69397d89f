/* Radiation impulse response (radiation_irf.h). */
#include "hydro/radiation_irf.h"

#include <math.h>
#include <stdlib.h>

#include "bodies/spatial.h"

double hd_irf_value(const double *w, const double *B, int nw, int stride, double t) {
  /* Segment [wa, wb] with B linear, slope s: an antiderivative of B(w) cos(wt)
   * is B(w) sin(wt)/t + s cos(wt)/t^2. For small w t use the trapezoid of
   * B cos, which is exact to O((w t)^2 dw) there and free of cancellation. */
  double sum = 0, wa = 0, Ba = 0;
  for (int k = 0; k < nw; k++) {
    double wb = w[k], Bb = B[(size_t)k * stride];
    double dw = wb - wa;
    if (wb * t < 1e-3) {
      sum += 0.5 * dw * (Ba * cos(wa * t) + Bb * cos(wb * t));
    } else {
      double s = (Bb - Ba) / dw;
      sum += (Bb * sin(wb * t) - Ba * sin(wa * t)) / t + s * (cos(wb * t) - cos(wa * t)) / (t * t);
    }
    wa = wb;
    Ba = Bb;
  }
  return 2.0 / HD_PI * sum;
}

double hd_irf_tail_fraction(const double *w, const double *B, int nw, int stride, double *pout) {
  if (pout) *pout = NAN;
  if (nw < 3) return NAN;
  int n0 = nw - (nw / 5 > 3 ? nw / 5 : 3);
  if (n0 < 0) n0 = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0, sign = B[(size_t)(nw - 1) * stride] > 0 ? 1 : -1;
  for (int k = n0; k < nw; k++) {
    double b = B[(size_t)k * stride] * sign;
    if (!(b > 0)) return NAN; /* a sign change near the end: no power-law tail */
    double x = log(w[k]), y = log(b);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    m++;
  }
  double p = -(m * sxy - sx * sy) / (m * sxx - sx * sx);
  if (pout) *pout = p;
  if (!(p > 1)) return NAN;
  double area = 0, wa = 0, ba = 0;
  for (int k = 0; k < nw; k++) {
    double b = fabs(B[(size_t)k * stride]);
    area += 0.5 * (w[k] - wa) * (b + ba);
    wa = w[k];
    ba = b;
  }
  double tail = ba * wa / (p - 1);
  return tail / (area + tail);
}

double *hd_irf_compute(const hd_hydro_db *db, double dt, int nt) {
  int n = db->ndof;
  double *K = malloc(sizeof(double) * (size_t)nt * n * n);
  if (!K) return NULL;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      for (int k = 0; k < nt; k++)
        K[((size_t)k * n + i) * n + j] = hd_irf_value(db->w, db->B + (size_t)i * n + j, db->nw, n * n, k * dt);
  return K;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void hd_irf_ainf_ogilvie(const hd_hydro_db *db, double tmax, double *out) {
  int n = db->ndof, nt = (int)ceil(tmax / 0.02) + 1;
  double dt = tmax / (nt - 1);
  double *K = malloc(sizeof(double) * (size_t)nt), *est = malloc(sizeof(double) * (size_t)(db->nw ? db->nw : 1));
  if (!K || !est) {
    free(K);
    free(est);
    for (int k = 0; k < n * n; k++) out[k] = NAN;
    return;
  }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      const double *Bij = db->B + (size_t)i * n + j;
      for (int k = 0; k < nt; k++) K[k] = hd_irf_value(db->w, Bij, db->nw, n * n, k * dt);
      int ne = 0;
      for (int m = 0; m < db->nw; m++) {
        double w = db->w[m], integral = 0;
        if (w * tmax < 2 * HD_PI) continue; /* K(t) sin(wt) must hold a full period */
        for (int k = 0; k < nt; k++) integral += ((k == 0 || k == nt - 1) ? 0.5 : 1.0) * K[k] * sin(w * k * dt);
        est[ne++] = db->A[((size_t)m * n + i) * n + j] + integral * dt / w;
      }
      /* The median is robust to frequencies spoiled by irregular-frequency
       * spikes, which a BEM database without lid removal has. */
      qsort(est, (size_t)ne, sizeof *est, cmp_double);
      out[(size_t)i * n + j] = ne == 0 ? 0 : (ne % 2 ? est[ne / 2] : 0.5 * (est[ne / 2 - 1] + est[ne / 2]));
    }
  free(K);
  free(est);
}
