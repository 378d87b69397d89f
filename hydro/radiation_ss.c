/* State-space radiation memory force module (radiation.h). */
#include <complex.h>
#include <hydrode/hd_error.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydro/radiation.h"

/* ---- state space: exact discretisation ----
 *
 * Each fitted pair is a sum of modes z' = s z + u(t) (u = nu_j, real poles
 * with real z, complex pairs with one complex z), output y = Re(w z). Over an
 * interval h with u linear from u0 to u1 the solution is exact:
 *   z(h) = E z0 + g0 u0 + g1 (u1 - u0),  E = e^{sh}, g0 = (E - 1)/s,
 *   g1 = (E - 1 - s h)/(s^2 h).
 * The module keeps z at the last committed time t_c and the input u_c there;
 * compute(t) predicts z(t) from them with u(t) from the bodies it is given
 * (pure, any t >= t_c); advance commits. No CVODE states are needed. */

typedef struct ss_mode {
  int entry;             /* entry the force acts on (index into ss->h) */
  int src;               /* entry whose velocity drives it */
  int i, j;              /* force DOF, velocity DOF */
  double complex s, w;   /* pole, output weight */
  double complex E, g0, g1; /* for h = dt */
} ss_mode;

typedef struct ss {
  const hd_model *m;
  int ne;
  int *h;                /* hydro entries with state-space radiation */
  int nmode;
  ss_mode *mode;
  double complex *z;     /* committed mode states */
  double *u;             /* [ne][6]: nu at t_c */
  double tc;
  int started;
} ss;

static void ss_destroy(void *self) {
  ss *q = self;
  if (!q) return;
  free(q->h);
  free(q->mode);
  free(q->z);
  free(q->u);
  free(q);
}

static void mode_coefficients(double complex s, double h, double complex *E, double complex *g0,
                              double complex *g1) {
  double complex sh = s * h;
  *E = cexp(sh);
  if (cabs(sh) < 1e-4) {
    /* Series: g0 = h (1 + sh/2 + ...), g1 = h (1/2 + sh/6 + ...). */
    *g0 = h * (1.0 + sh / 2.0 + sh * sh / 6.0);
    *g1 = h * (0.5 + sh / 6.0 + sh * sh / 24.0);
  } else {
    *g0 = (*E - 1.0) / s;
    *g1 = (*E - 1.0 - sh) / (s * s * h);
  }
}


static int ss_create(const hd_model *m, void *user, void **self, char *err, size_t n) {
  ss *q = calloc(1, sizeof *q);
  if (!q) return HD_ENOMEM;
  q->m = m;
  q->h = malloc(sizeof(int) * (size_t)(m->nhydro > 0 ? m->nhydro : 1));
  int total = 0;
  for (int h = 0; h < m->nhydro; h++)
    if (m->hydro[h].rad && m->hydro[h].radiation == HD_RADIATION_STATE_SPACE) total += m->hydro[h].rad->nstate;
  q->mode = calloc((size_t)(total > 0 ? total : 1), sizeof(ss_mode));
  q->z = calloc((size_t)(total > 0 ? total : 1), sizeof(double complex));
  q->u = calloc((size_t)(m->nhydro > 0 ? m->nhydro : 1) * 6, sizeof(double));
  if (!q->h || !q->mode || !q->z || !q->u) {
    ss_destroy(q);
    return HD_ENOMEM;
  }
  for (int h = 0; h < m->nhydro; h++)
    if (m->hydro[h].rad && m->hydro[h].radiation == HD_RADIATION_STATE_SPACE) q->h[q->ne++] = h;
  if (q->ne > 64) {
    snprintf(err, n, "state-space radiation supports at most 64 bodies (got %d)", q->ne);
    ss_destroy(q);
    return HD_EINVAL;
  }
  for (int e = 0; e < q->ne; e++) {
    const hd_linear_hydro *hy = &m->hydro[q->h[e]];
    for (int p = 0; p < hy->rad->npair; p++) {
      const hd_ss_pair *pr = &hy->rad->pair[p];
      int no = pr->order, src = hd_radiation_entry_of(m, q->h, q->ne, hy->db, pr->jb);
      if (src < 0) continue; /* that body of the database is not in the scene */
      for (int k = 0; k < no;) {
        ss_mode *md = &q->mode[q->nmode++];
        md->entry = e;
        md->src = src;
        md->i = pr->i;
        md->j = pr->j;
        double sr = pr->A[(size_t)k * no + k];
        if (k + 1 < no && pr->A[(size_t)(k + 1) * no + k] != 0) {
          md->s = sr + I * pr->A[(size_t)(k + 1) * no + k];
          md->w = pr->c[k] - I * pr->c[k + 1];
          k += 2;
        } else {
          md->s = sr;
          md->w = pr->c[k] * pr->b[k];
          k += 1;
        }
        mode_coefficients(md->s, m->dt, &md->E, &md->g0, &md->g1);
      }
    }
  }
  *self = q;
  return 0;
}

static void ss_reset(void *self) {
  ss *q = self;
  memset(q->z, 0, sizeof(double complex) * (size_t)(q->nmode ? q->nmode : 1));
  q->started = 0;
  q->tc = 0;
}

/* Mode state at t from the committed one, the input u(t) given by nu. */
static double complex predict(const ss *q, int k, const double *nu_now, double t) {
  const ss_mode *md = &q->mode[k];
  double h = t - q->tc;
  if (!q->started || h <= 0) return q->z[k];
  double u0 = q->u[6 * md->src + md->j], u1 = nu_now[md->j];
  double complex E, g0, g1;
  if (fabs(h - q->m->dt) <= 1e-12 * q->m->dt) {
    E = md->E;
    g0 = md->g0;
    g1 = md->g1;
  } else {
    mode_coefficients(md->s, h, &E, &g0, &g1);
  }
  return E * q->z[k] + g0 * u0 + g1 * (u1 - u0);
}

static int ss_compute(const void *self, const hd_model *m, double t, const hd_body_state *bodies,
                      const double *x, double *wrench) {
  const ss *q = self;
  double nu[64][6], d[64][3], f[64][6]; /* per entry; 64 floating bodies at most here */
  if (q->ne > 64) return -1;
  for (int e = 0; e < q->ne; e++) {
    const hd_linear_hydro *hy = &m->hydro[q->h[e]];
    hd_radiation_ref_velocity(hy, &bodies[m->hydro_body[q->h[e]]], nu[e], d[e]);
    memset(f[e], 0, sizeof f[e]);
  }
  for (int k = 0; k < q->nmode; k++) {
    const ss_mode *md = &q->mode[k];
    f[md->entry][md->i] -= creal(md->w * predict(q, k, nu[md->src], t));
  }
  for (int e = 0; e < q->ne; e++) hd_radiation_add_at_cm(wrench, m->hydro_body[q->h[e]], f[e], d[e]);
  return 0;
}

static void ss_advance(void *self, const hd_model *m, double t, const hd_body_state *bodies,
                       const double *x) {
  ss *q = self;
  double nu[64][6], d[3];
  for (int e = 0; e < q->ne && e < 64; e++)
    hd_radiation_ref_velocity(&m->hydro[q->h[e]], &bodies[m->hydro_body[q->h[e]]], nu[e], d);
  for (int k = 0; k < q->nmode; k++) q->z[k] = predict(q, k, nu[q->mode[k].src], t);
  for (int e = 0; e < q->ne && e < 64; e++) memcpy(q->u + 6 * e, nu[e], 6 * sizeof(double));
  q->tc = t;
  q->started = 1;
}

const hd_force_ops hd_radiation_ss_ops = {
    .name = "Rad",
    .description = "radiation memory (state space)",
    .create = ss_create,
    .compute = ss_compute,
    .advance = ss_advance,
    .reset = ss_reset,
    .destroy = ss_destroy,
};
