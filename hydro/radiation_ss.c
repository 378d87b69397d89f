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
 * The module's history holds z at the last committed time t_c and the input
 * u_c there; compute(t) predicts z(t) from them with u(t) from the bodies it
 * is given (pure, any t >= t_c); advance commits. No CVODE states are needed.
 *
 * History layout: [t_c, started, u_c (6 per entry), z (re, im per mode)]. */
#define H_TC 0
#define H_STARTED 1
#define H_U 2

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
} ss;

static void ss_destroy(void *self) {
  ss *q = self;
  if (!q) return;
  free(q->h);
  free(q->mode);
  free(q);
}

static int z_offset(const ss *q) { return H_U + 6 * q->ne; }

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
  if (!q->h || !q->mode) {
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

/* A real pole's mode is one real state; a complex one two (re, im). */
static int mode_states(const ss_mode *md) { return cimag(md->s) != 0.0 ? 2 : 1; }

static int lin_count(const ss *q) {
  int n = 0;
  for (int k = 0; k < q->nmode; k++) n += mode_states(&q->mode[k]);
  return n;
}

static void ss_layout(const void *self, const hd_model *m, hd_force_layout *out) {
  const ss *q = self;
  out->nhistory = z_offset(q) + 2 * q->nmode;
  out->nlin = lin_count(q);
}

static void ss_entry(const void *self, const hd_model *m, hd_entry_kind kind, int i, hd_entry_info *out) {
  static const char *const dof[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  const ss *q = self;
  if (kind != HD_ENTRY_HISTORY) return;
  if (i == H_TC) {
    snprintf(out->name, sizeof out->name, "committed_time");
    snprintf(out->unit, sizeof out->unit, "s");
  } else if (i == H_STARTED) {
    snprintf(out->name, sizeof out->name, "started");
  } else if (i < z_offset(q)) {
    int e = (i - H_U) / 6, d = (i - H_U) % 6;
    snprintf(out->name, sizeof out->name, "%.40s.nu_%s", m->body[m->hydro_body[q->h[e]]].name, dof[d]);
    snprintf(out->unit, sizeof out->unit, "%s", d < 3 ? "m/s" : "rad/s");
  } else {
    int k = (i - z_offset(q)) / 2;
    const ss_mode *md = &q->mode[k];
    /* Mode k: force DOF i of the entry's body driven by DOF j of src's. */
    snprintf(out->name, sizeof out->name, "%.24s.z%d_%d%d@%.16s.%s", m->body[m->hydro_body[q->h[md->entry]]].name,
             k + 1, md->i + 1, md->j + 1, m->body[m->hydro_body[q->h[md->src]]].name,
             (i - z_offset(q)) % 2 ? "im" : "re");
    snprintf(out->unit, sizeof out->unit, "%s", md->j < 3 ? "m" : "rad");
  }
}

/* Mode state at t from the committed one, the input u(t) given by nu. */
static double complex predict(const ss *q, const double *hist, int k, const double *nu_now, double t) {
  const ss_mode *md = &q->mode[k];
  double complex z; /* stored as (re, im): the layout of double complex (C11 6.2.5) */
  memcpy(&z, hist + z_offset(q) + 2 * k, sizeof z);
  double h = t - hist[H_TC];
  if (hist[H_STARTED] == 0 || h <= 0) return z;
  double u0 = hist[H_U + 6 * md->src + md->j], u1 = nu_now[md->j];
  double complex E, g0, g1;
  if (fabs(h - q->m->dt) <= 1e-12 * q->m->dt) {
    E = md->E;
    g0 = md->g0;
    g1 = md->g1;
  } else {
    mode_coefficients(md->s, h, &E, &g0, &g1);
  }
  return E * z + g0 * u0 + g1 * (u1 - u0);
}

static int ss_compute(const void *self, const hd_model *m, const hd_force_at *at, double *wrench) {
  const ss *q = self;
  const hd_body_state *bodies = at->bodies;
  double nu[64][6], d[64][3], f[64][6]; /* per entry; 64 floating bodies at most here */
  if (q->ne > 64) return -1;
  for (int e = 0; e < q->ne; e++) {
    const hd_linear_hydro *hy = &m->hydro[q->h[e]];
    hd_radiation_ref_velocity(hy, &bodies[m->hydro_body[q->h[e]]], nu[e], d[e]);
    memset(f[e], 0, sizeof f[e]);
  }
  for (int k = 0; k < q->nmode; k++) {
    const ss_mode *md = &q->mode[k];
    f[md->entry][md->i] -= creal(md->w * predict(q, at->hist, k, nu[md->src], at->t));
  }
  for (int e = 0; e < q->ne; e++) hd_radiation_add_at_cm(wrench, m->hydro_body[q->h[e]], f[e], d[e]);
  return 0;
}

static int ss_advance(void *self, const hd_model *m, const hd_force_at *at, double *hist) {
  ss *q = self;
  double nu[64][6], d[3];
  for (int e = 0; e < q->ne && e < 64; e++)
    hd_radiation_ref_velocity(&m->hydro[q->h[e]], &at->bodies[m->hydro_body[q->h[e]]], nu[e], d);
  /* Predicted from the old history first, then written over it. */
  double *z = hist + z_offset(q);
  for (int k = 0; k < q->nmode; k++) {
    double complex zk = predict(q, hist, k, nu[q->mode[k].src], at->t);
    memcpy(z + 2 * k, &zk, sizeof zk);
  }
  for (int e = 0; e < q->ne && e < 64; e++) memcpy(hist + H_U + 6 * e, nu[e], 6 * sizeof(double));
  hist[H_TC] = at->t;
  hist[H_STARTED] = 1;
  return 0;
}

/* Linearisation: the modes at t (predicted from the history) are the
 * states; z' = s z + u, the force -Re(w z) at the reference point. */
static int ss_lin_state(const void *self, const hd_model *m, const hd_force_at *at, int closed_loop, double *z,
                        char (*names)[HD_NAME_MAX], char (*units)[16]) {
  const ss *q = self;
  double nu[64][6], d[3];
  if (q->ne > 64) return HD_EINVAL;
  for (int e = 0; e < q->ne; e++)
    hd_radiation_ref_velocity(&m->hydro[q->h[e]], &at->bodies[m->hydro_body[q->h[e]]], nu[e], d);
  int n = 0;
  for (int k = 0; k < q->nmode; k++) {
    const ss_mode *md = &q->mode[k];
    double complex zk = predict(q, at->hist, k, nu[md->src], at->t);
    for (int c = 0; c < mode_states(md); c++, n++) {
      z[n] = c ? cimag(zk) : creal(zk);
      hd_entry_info e;
      memset(&e, 0, sizeof e);
      ss_entry(self, m, HD_ENTRY_HISTORY, z_offset(q) + 2 * k + c, &e);
      if (names) snprintf(names[n], HD_NAME_MAX, "%s", e.name);
      if (units) snprintf(units[n], 16, "%s", e.unit);
    }
  }
  return n;
}

static int ss_lin_eval(const void *self, const hd_model *m, const hd_force_at *at, const double *z, int closed_loop,
                       double *zdot, double *wrench, double *u_out) {
  const ss *q = self;
  double nu[64][6], d[64][3], f[64][6];
  if (q->ne > 64) return HD_EINVAL;
  for (int e = 0; e < q->ne; e++) {
    hd_radiation_ref_velocity(&m->hydro[q->h[e]], &at->bodies[m->hydro_body[q->h[e]]], nu[e], d[e]);
    memset(f[e], 0, sizeof f[e]);
  }
  int n = 0;
  for (int k = 0; k < q->nmode; k++) {
    const ss_mode *md = &q->mode[k];
    int nc = mode_states(md);
    double complex zk = nc == 2 ? z[n] + I * z[n + 1] : z[n];
    double complex zd = md->s * zk + nu[md->src][md->j];
    zdot[n] = creal(zd);
    if (nc == 2) zdot[n + 1] = cimag(zd);
    n += nc;
    f[md->entry][md->i] -= creal(md->w * zk);
  }
  for (int e = 0; e < q->ne; e++) hd_radiation_add_at_cm(wrench, m->hydro_body[q->h[e]], f[e], d[e]);
  return 0;
}

const hd_force_ops hd_radiation_ss_ops = {
    .name = "Rad",
    .description = "radiation memory (state space)",
    .create = ss_create,
    .layout = ss_layout,
    .entry_info = ss_entry,
    .compute = ss_compute,
    .advance = ss_advance,
    .lin_state = ss_lin_state,
    .lin_eval = ss_lin_eval,
    .destroy = ss_destroy,
};
