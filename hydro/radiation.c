/* Radiation memory forces (radiation.h). */
#include "hydro/radiation.h"

#include <complex.h>
#include <hydrode/hd_error.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"
#include "hydro/radiation_irf.h"

static const char *const dof_name[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

void hd_radiation_free(hd_radiation *r) {
  if (!r) return;
  for (int p = 0; p < r->npair; p++) hd_ss_pair_free(&r->pair[p]);
  free(r->pair);
  free(r->K);
  free(r);
}

/* K(t) of force DOF i of `body` and velocity DOF j of body `jb`. */
static double irf(const hd_hydro_db *db, int body, int i, int jb, int j, double t) {
  int n = db->ndof, di = 6 * body + i, dj = 6 * jb + j;
  return hd_irf_value(db->w, db->B + (size_t)di * n + dj, db->nw, n * n, t);
}

static int build_state_space(hd_radiation *r, const hd_hydro_db *db, int body, char *err, size_t errlen) {
  int nt = (int)lround(r->opts.tmax / r->opts.dt) + 1, n = db->ndof;
  double *K = malloc(sizeof(double) * (size_t)nt);
  r->pair = calloc((size_t)36 * db->nbody, sizeof(hd_ss_pair));
  if (!K || !r->pair) {
    free(K);
    snprintf(err, errlen, "out of memory (radiation fit)");
    return HD_ENOMEM;
  }
  double kdiag = 0;
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < nt; k++) kdiag = fmax(kdiag, fabs(irf(db, body, i, body, i, k * r->opts.dt)));
  int rc = HD_OK;
  for (int jb = 0; jb < db->nbody && !rc; jb++)
    for (int i = 0; i < 6 && !rc; i++)
      for (int j = 0; j < 6 && !rc; j++) {
        double kmax = 0;
        for (int k = 0; k < nt; k++) {
          K[k] = irf(db, body, i, jb, j, k * r->opts.dt);
          kmax = fmax(kmax, fabs(K[k]));
        }
        if (kmax <= 1e-4 * kdiag) continue;
        hd_ss_pair *p = &r->pair[r->npair];
        int di = 6 * body + i, dj = 6 * jb + j;
        char msg[200];
        rc = hd_ss_fit(K, 1, nt, db->w, db->B + (size_t)di * n + dj, n * n, db->nw, &r->opts, p, msg, sizeof msg);
        if (rc) {
          snprintf(err, errlen, "radiation fit of %s-%s (body %d) failed: %s", dof_name[i], dof_name[j], jb + 1,
                   msg);
          break;
        }
        p->i = i;
        p->j = j;
        p->jb = jb;
        r->nstate += p->order;
        r->npair++;
      }
  free(K);
  return rc;
}

hd_radiation *hd_radiation_build(const hd_hydro_db *db, int body, hd_radiation_mode mode,
                                 double tmax, double dt_sim, const hd_ss_opts *opts, char *err,
                                 size_t errlen) {
  hd_radiation *r = calloc(1, sizeof *r);
  if (!r) {
    snprintf(err, errlen, "out of memory (radiation model)");
    return NULL;
  }
  r->mode = mode;
  r->body = body;
  r->tmax = tmax;
  r->dt = dt_sim;
  r->opts = opts ? *opts : hd_ss_opts_default();
  r->opts.tmax = tmax;
  if (mode == HD_RADIATION_STATE_SPACE) {
    if (build_state_space(r, db, body, err, errlen)) {
      hd_radiation_free(r);
      return NULL;
    }
  } else if (mode == HD_RADIATION_CONVOLUTION) {
    r->nk = (int)lround(tmax / dt_sim) + 1;
    r->ndof = db->ndof;
    r->K = malloc(sizeof(double) * (size_t)r->nk * 6 * r->ndof);
    if (!r->K) {
      snprintf(err, errlen, "out of memory (impulse response, %d samples)", r->nk);
      hd_radiation_free(r);
      return NULL;
    }
    for (int k = 0; k < r->nk; k++)
      for (int i = 0; i < 6; i++)
        for (int jb = 0; jb < db->nbody; jb++)
          for (int j = 0; j < 6; j++)
            r->K[((size_t)k * 6 + i) * r->ndof + 6 * jb + j] = irf(db, body, i, jb, j, k * dt_sim);
  }
  return r;
}

void hd_radiation_report(const hd_radiation *r, FILE *f) {
  fprintf(f, "radiation state space: %d pairs, %d states (fit dt %.3g s, K over %.3g s, target error %.3g)\n",
          r->npair, r->nstate, r->opts.dt, r->opts.tmax, r->opts.tol);
  fprintf(f, "  %-13s %5s %10s %10s %12s %9s %s\n", "pair", "order", "err K(t)", "err B(w)", "max Re(pole)",
          "reflected", "stable");
  for (int p = 0; p < r->npair; p++) {
    const hd_ss_pair *q = &r->pair[p];
    char name[48];
    if (q->jb == r->body)
      snprintf(name, sizeof name, "%s-%s", dof_name[q->i], dof_name[q->j]);
    else
      snprintf(name, sizeof name, "%s-%s@%d", dof_name[q->i], dof_name[q->j], q->jb + 1);
    fprintf(f, "  %-13s %5d %10.3e %10.3e %12.4g %9d %s\n", name, q->order, q->err_K, q->err_B, q->max_re,
            q->nreflected, q->max_re < 0 ? "yes" : "NO");
  }
}

/* nu = (velocity of the reference point, angular velocity) and the offset
 * d = ref - CM for moving the wrench to the CM. */
static void ref_velocity(const hd_linear_hydro *hy, const hd_body_state *s, double nu[6], double d[3]) {
  double p[3];
  hd_body_state_point(s, hy->ref, p);
  hd_body_state_point_velocity(s, p, nu);
  memcpy(nu + 3, s->omega, 3 * sizeof(double));
  for (int k = 0; k < 3; k++) d[k] = p[k] - s->com[k];
}

static void add_at_cm(double *wrench, int b, const double f[6], const double d[3]) {
  double w[6];
  hd_wrench_transfer(f, d, w);
  for (int i = 0; i < 6; i++) wrench[6 * b + i] += w[i];
}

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

/* Index in list[n] of the hydro entry that is body `body` of database db, or -1. */
static int entry_of(const hd_model *m, const int *list, int n, const hd_hydro_db *db, int body) {
  for (int e = 0; e < n; e++)
    if (m->hydro[list[e]].db == db && m->hydro[list[e]].db_body == body) return e;
  return -1;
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
      int no = pr->order, src = entry_of(m, q->h, q->ne, hy->db, pr->jb);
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
    ref_velocity(hy, &bodies[m->hydro_body[q->h[e]]], nu[e], d[e]);
    memset(f[e], 0, sizeof f[e]);
  }
  for (int k = 0; k < q->nmode; k++) {
    const ss_mode *md = &q->mode[k];
    f[md->entry][md->i] -= creal(md->w * predict(q, k, nu[md->src], t));
  }
  for (int e = 0; e < q->ne; e++) add_at_cm(wrench, m->hydro_body[q->h[e]], f[e], d[e]);
  return 0;
}

static void ss_advance(void *self, const hd_model *m, double t, const hd_body_state *bodies,
                       const double *x) {
  ss *q = self;
  double nu[64][6], d[3];
  for (int e = 0; e < q->ne && e < 64; e++)
    ref_velocity(&m->hydro[q->h[e]], &bodies[m->hydro_body[q->h[e]]], nu[e], d);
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
    ref_velocity(&m->hydro[c->h[e]], &bodies[m->hydro_body[c->h[e]]], nu[e], d[e]);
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
    add_at_cm(wrench, m->hydro_body[c->h[e]], f, d[e]);
  }
  return 0;
}

static void conv_advance(void *self, const hd_model *m, double t, const hd_body_state *bodies,
                         const double *x) {
  conv *c = self;
  int head = c->count == 0 ? 0 : (c->head + 1) % c->cap;
  for (int e = 0; e < c->nh; e++) {
    double nu[6], d[3];
    ref_velocity(&m->hydro[c->h[e]], &bodies[m->hydro_body[c->h[e]]], nu, d);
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
