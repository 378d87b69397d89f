/* Direct-convolution radiation memory force module (radiation.h), the
 * reference path. */
#include <complex.h>
#include <hydrode/hd_error.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydro/radiation.h"

/* ---- convolution ---- */

typedef struct conv {
  const hd_model *m;
  int nh;            /* hydro entries with convolution */
  int *h;            /* their indices */
  int cap;           /* history length per entry (nk) */
  double *hist;      /* [nh][cap][6]: nu at t - dt, t - 2 dt, ... (ring) */
  int head;          /* ring index of the newest entry */
  int count;         /* entries stored */
  double tc;         /* s, time of the newest entry */
} conv;

static void conv_destroy(void *self) {
  conv *c = self;
  if (!c) return;
  free(c->h);
  free(c->hist);
  free(c);
}

static int conv_create(const hd_model *m, void *user, void **self, char *err, size_t n) {
  conv *c = calloc(1, sizeof *c);
  if (!c) return HD_ENOMEM;
  c->m = m;
  c->h = malloc(sizeof(int) * (size_t)(m->nhydro ? m->nhydro : 1));
  if (!c->h) {
    conv_destroy(c);
    return HD_ENOMEM;
  }
  for (int h = 0; h < m->nhydro; h++)
    if (m->hydro[h].rad && m->hydro[h].radiation == HD_RADIATION_CONVOLUTION) {
      c->h[c->nh++] = h;
      int cap = m->hydro[h].rad->nk;
      if (cap > c->cap) c->cap = cap;
    }
  if (c->nh > 64) {
    snprintf(err, n, "convolution radiation supports at most 64 bodies (got %d)", c->nh);
    conv_destroy(c);
    return HD_EINVAL;
  }
  if (c->cap < 1) c->cap = 1;
  c->hist = calloc((size_t)(c->nh ? c->nh : 1) * c->cap * 6, sizeof(double));
  if (!c->hist) {
    conv_destroy(c);
    return HD_ENOMEM;
  }
  *self = c;
  return 0;
}

static void conv_reset(void *self) {
  conv *c = self;
  c->head = 0;
  c->count = 0;
  memset(c->hist, 0, sizeof(double) * (size_t)(c->nh ? c->nh : 1) * c->cap * 6);
}

/* out[i] = sum_j K(tau)_{i, col+j} v_j, K linear between its samples. */
static void kernel_times(const hd_radiation *r, double tau, int col, const double *v, double out[6]) {
  double x = tau / r->dt;
  int k = (int)floor(x);
  double f = x - k;
  if (f < 1e-9) f = 0; /* on a sample: the multibody path, every step */
  if (k >= r->nk - 1) {
    k = r->nk - 1;
    f = 0;
  }
  const double *K0 = r->K + (size_t)k * 6 * r->ndof, *K1 = f > 0 ? K0 + 6 * r->ndof : K0;
  for (int i = 0; i < 6; i++) {
    double s = 0;
    for (int j = 0; j < 6; j++) {
      size_t q = (size_t)i * r->ndof + col + j;
      s += ((1 - f) * K0[q] + f * K1[q]) * v[j];
    }
    out[i] = s;
  }
}

static int conv_compute(const void *self, const hd_model *m, double t, const hd_body_state *bodies,
                        const double *x, double *wrench) {
  const conv *c = self;
  double nu[64][6], d[64][3];
  if (c->nh > 64) return -1;
  for (int e = 0; e < c->nh; e++)
    hd_radiation_ref_velocity(&m->hydro[c->h[e]], &bodies[m->hydro_body[c->h[e]]], nu[e], d[e]);
  /* The current velocities sit at tau = 0; the stored ones at
   * tau = (t - tc) + k dt, k = 0, 1, ... (t - tc is dt on the multibody path,
   * anything in [0, dt] inside a CVODE step). Trapezoid over these nodes up
   * to tau = tmax; before t = 0 the body was at rest. Every entry of the same
   * database drives this one through its columns of K. */
  double tau0 = c->count > 0 ? fmax(t - c->tc, 0.0) : 0.0;
  for (int e = 0; e < c->nh; e++) {
    const hd_linear_hydro *hy = &m->hydro[c->h[e]];
    const hd_radiation *r = hy->rad;
    double tmax = (r->nk - 1) * r->dt, f[6] = {0, 0, 0, 0, 0, 0};
    for (int e2 = 0; e2 < c->nh; e2++) {
      const hd_linear_hydro *h2 = &m->hydro[c->h[e2]];
      if (h2->db != hy->db) continue;
      int col = 6 * h2->db_body;
      double prev[6], cur[6], ptau = 0;
      kernel_times(r, 0, col, nu[e2], prev);
      for (int k = 0; k < c->count; k++) {
        double tau = tau0 + k * r->dt;
        if (tau > tmax + 1e-9 * r->dt) break;
        const double *v = c->hist + ((size_t)e2 * c->cap + (size_t)((c->head - k + c->cap) % c->cap)) * 6;
        kernel_times(r, tau, col, v, cur);
        for (int i = 0; i < 6; i++) f[i] -= 0.5 * (tau - ptau) * (prev[i] + cur[i]);
        memcpy(prev, cur, sizeof prev);
        ptau = tau;
      }
    }
    hd_radiation_add_at_cm(wrench, m->hydro_body[c->h[e]], f, d[e]);
  }
  return 0;
}

static void conv_advance(void *self, const hd_model *m, double t, const hd_body_state *bodies,
                         const double *x) {
  conv *c = self;
  int head = c->count == 0 ? 0 : (c->head + 1) % c->cap;
  for (int e = 0; e < c->nh; e++) {
    double nu[6], d[3];
    hd_radiation_ref_velocity(&m->hydro[c->h[e]], &bodies[m->hydro_body[c->h[e]]], nu, d);
    memcpy(c->hist + ((size_t)e * c->cap + head) * 6, nu, 6 * sizeof(double));
  }
  c->head = head;
  c->tc = t;
  if (c->count < c->cap) c->count++;
}

const hd_force_ops hd_radiation_conv_ops = {
    .name = "Rad",
    .description = "radiation memory (convolution)",
    .create = conv_create,
    .compute = conv_compute,
    .advance = conv_advance,
    .reset = conv_reset,
    .destroy = conv_destroy,
};
