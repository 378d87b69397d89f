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

/* The module's history: the velocity record as a ring,
 * [head (ring index of the newest entry), count (entries stored), tc (s,
 * time of the newest entry), then [nh][cap][6] nu at tc, tc - dt, ...]. */
#define H_HEAD 0
#define H_COUNT 1
#define H_TC 2
#define H_RING 3

typedef struct conv {
  const hd_model *m;
  int nh;            /* hydro entries with convolution */
  int *h;            /* their indices */
  int cap;           /* history length per entry (nk) */
} conv;

static void conv_destroy(void *self) {
  conv *c = self;
  if (!c) return;
  free(c->h);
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
  *self = c;
  return 0;
}

static void conv_layout(const void *self, const hd_model *m, hd_force_layout *out) {
  const conv *c = self;
  out->nhistory = H_RING + c->nh * c->cap * 6;
  out->flags = HD_FORCE_NOT_LINEAR;
  snprintf(out->why_not_linear, sizeof out->why_not_linear,
           "convolution radiation has no finite state; use radiation: state-space to linearise");
}

static void conv_entry(const void *self, const hd_model *m, hd_entry_kind kind, int i, hd_entry_info *out) {
  static const char *const dof[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  static const char *const head[H_RING] = {"ring_head", "ring_count", "newest_time"};
  const conv *c = self;
  if (kind != HD_ENTRY_HISTORY) return;
  if (i < H_RING) {
    snprintf(out->name, sizeof out->name, "%s", head[i]);
    snprintf(out->unit, sizeof out->unit, "%s", i == H_TC ? "s" : "-");
    return;
  }
  int r = i - H_RING, e = r / (6 * c->cap), slot = r / 6 % c->cap, d = r % 6;
  snprintf(out->name, sizeof out->name, "%.36s.nu%d_%s", m->body[m->hydro_body[c->h[e]]].name, slot, dof[d]);
  snprintf(out->unit, sizeof out->unit, "%s", d < 3 ? "m/s" : "rad/s");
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

static int conv_compute(const void *self, const hd_model *m, const hd_force_at *at, double *wrench) {
  const conv *c = self;
  const double t = at->t, *hist = at->hist + H_RING;
  const hd_body_state *bodies = at->bodies;
  const int count = (int)at->hist[H_COUNT], head = (int)at->hist[H_HEAD];
  double nu[64][6], d[64][3];
  if (c->nh > 64) return -1;
  for (int e = 0; e < c->nh; e++)
    hd_radiation_ref_velocity(&m->hydro[c->h[e]], &bodies[m->hydro_body[c->h[e]]], nu[e], d[e]);
  /* The current velocities sit at tau = 0; the stored ones at
   * tau = (t - tc) + k dt, k = 0, 1, ... (t - tc is dt on the multibody path,
   * anything in [0, dt] inside a CVODE step). Trapezoid over these nodes up
   * to tau = tmax; before t = 0 the body was at rest. Every entry of the same
   * database drives this one through its columns of K. */
  double tau0 = count > 0 ? fmax(t - at->hist[H_TC], 0.0) : 0.0;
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
      for (int k = 0; k < count; k++) {
        double tau = tau0 + k * r->dt;
        if (tau > tmax + 1e-9 * r->dt) break;
        const double *v = hist + ((size_t)e2 * c->cap + (size_t)((head - k + c->cap) % c->cap)) * 6;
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

static int conv_advance(void *self, const hd_model *m, const hd_force_at *at, double *hist) {
  conv *c = self;
  int count = (int)hist[H_COUNT], head = count == 0 ? 0 : ((int)hist[H_HEAD] + 1) % c->cap;
  for (int e = 0; e < c->nh; e++) {
    double nu[6], d[3];
    hd_radiation_ref_velocity(&m->hydro[c->h[e]], &at->bodies[m->hydro_body[c->h[e]]], nu, d);
    memcpy(hist + H_RING + ((size_t)e * c->cap + head) * 6, nu, 6 * sizeof(double));
  }
  hist[H_HEAD] = head;
  hist[H_TC] = at->t;
  if (count < c->cap) hist[H_COUNT] = count + 1;
  return 0;
}

const hd_force_ops hd_radiation_conv_ops = {
    .name = "Rad",
    .description = "radiation memory (convolution)",
    .create = conv_create,
    .layout = conv_layout,
    .entry_info = conv_entry,
    .compute = conv_compute,
    .advance = conv_advance,
    .destroy = conv_destroy,
};
