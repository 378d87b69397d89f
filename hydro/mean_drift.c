/* Mean drift force (mean_drift.h). */
#include "hydro/mean_drift.h"

#include <hydrode/hd_error.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"
#include "hydro/excitation.h"
#include "hydro/hydro_db.h"
#include "hydro/waves.h"

typedef struct drift {
  int nh;
  int *h;
  double *F;   /* [nh][6]: the steady force after the ramp, about the reference point */
} drift;

static void drift_destroy(void *self) {
  drift *d = self;
  if (!d) return;
  free(d->h);
  free(d->F);
  free(d);
}

static int drift_create(const hd_model *m, void *user, void **self, char *err, size_t n) {
  drift *d = calloc(1, sizeof *d);
  if (!d) return HD_ENOMEM;
  d->h = malloc(sizeof(int) * (size_t)(m->nhydro > 0 ? m->nhydro : 1));
  d->F = calloc((size_t)(m->nhydro > 0 ? m->nhydro : 1) * 6, sizeof(double));
  if (!d->h || !d->F) {
    drift_destroy(d);
    return HD_ENOMEM;
  }
  for (int h = 0; h < m->nhydro; h++) {
    const hd_linear_hydro *hy = &m->hydro[h];
    if (!hy->db || !hy->db->has_drift || !hy->mean_drift || !m->waves) continue;
    const hd_hydro_db *db = hy->db;
    int e = d->nh++;
    d->h[e] = h;
    /* The sum is a constant of the sea state: computed once here. */
    for (int k = 0; k < m->waves->n; k++) {
      size_t idx[4];
      double wt[4];
      if (hd_grid_weights(db->wd, db->nwd, db->headd, db->nheadd, m->waves->w[k], m->waves->beta[k], idx, wt))
        continue;
      double a2 = m->waves->a[k] * m->waves->a[k];
      for (int i = 0; i < 6; i++)
        for (int q = 0; q < 4; q++) d->F[6 * e + i] += a2 * wt[q] * db->D[idx[q] * db->ndof + 6 * hy->db_body + i];
    }
  }
  *self = d;
  return 0;
}

static int drift_compute(const void *self, const hd_model *m, const hd_force_at *at, double *wrench) {
  const double t = at->t;
  const hd_body_state *bodies = at->bodies;
  const drift *d = self;
  double r = hd_waves_ramp(m->waves, t), r2 = r * r;
  for (int e = 0; e < d->nh; e++) {
    const hd_linear_hydro *hy = &m->hydro[d->h[e]];
    int b = m->hydro_body[d->h[e]];
    double f[6], p[3], dd[3], w6[6];
    for (int i = 0; i < 6; i++) f[i] = r2 * d->F[6 * e + i];
    hd_body_state_point(&bodies[b], hy->ref, p);
    for (int k = 0; k < 3; k++) dd[k] = p[k] - bodies[b].com[k];
    hd_wrench_transfer(f, dd, w6);
    for (int i = 0; i < 6; i++) wrench[6 * b + i] += w6[i];
  }
  return 0;
}

static void drift_layout(const void *self, const hd_model *m, hd_force_layout *out) { out->flags = HD_FORCE_STATIC; }

const hd_force_ops hd_mean_drift_ops = {
    .name = "Drift",
    .description = "mean wave drift",
    .create = drift_create,
    .layout = drift_layout,
    .compute = drift_compute,
    .destroy = drift_destroy,
};
