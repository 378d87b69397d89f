/* Radiation memory forces (radiation.h). */
#include "hydro/radiation.h"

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
void hd_radiation_ref_velocity(const hd_linear_hydro *hy, const hd_body_state *s, double nu[6], double d[3]) {
  double p[3];
  hd_body_state_point(s, hy->ref, p);
  hd_body_state_point_velocity(s, p, nu);
  memcpy(nu + 3, s->omega, 3 * sizeof(double));
  for (int k = 0; k < 3; k++) d[k] = p[k] - s->com[k];
}

void hd_radiation_add_at_cm(double *wrench, int b, const double f[6], const double d[3]) {
  double w[6];
  hd_wrench_transfer(f, d, w);
  for (int i = 0; i < 6; i++) wrench[6 * b + i] += w[i];
}

/* Index in list[n] of the hydro entry that is body `body` of database db, or -1. */
int hd_radiation_entry_of(const hd_model *m, const int *list, int n, const hd_hydro_db *db, int body) {
  for (int e = 0; e < n; e++)
    if (m->hydro[list[e]].db == db && m->hydro[list[e]].db_body == body) return e;
  return -1;
}

