/* Static equilibrium (hd_sim_equilibrium): the pose of every free joint tree,
 * held rigid, at which the static forces balance: gravity, the linear hydro
 * terms (constant force and restoring; velocities are zero), the mooring,
 * the commanded wrench, the mean drift, and the viscous drag of a current
 * (only in still water, where it is steady). Newton on the 6 pose DOFs of
 * each tree (translation of the frame origin and roll-pitch-yaw, the
 * convention of initial_displacement) with a central-difference Jacobian and
 * a backtracking line search. */
#include <hydrode/hd_error.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"
#include "bodies/composite.h"
#include "plugin/sim_internal.h"

#define EQ_MAX_ITER 50

/* Kinematics of every body of tree `c` at pose xi (about the origin). */
static void place_tree(const hd_model *m, const hd_cluster *c, const double xi[6], hd_body_state *bs) {
  double R[9];
  hd_rpy_to_mat(xi + 3, R);
  for (int k = 0; k < c->nmember; k++) {
    int b = c->member[k];
    hd_body_state *s = &bs[b];
    memset(s, 0, sizeof *s);
    memcpy(s->R, R, sizeof R);
    hd_mat_to_quat(R, s->quat);
    memcpy(s->origin, xi, 3 * sizeof(double));
    hd_mat3_vec(R, m->body[b].com, s->com);
    for (int d = 0; d < 3; d++) s->com[d] += xi[d];
  }
}

/* Net static wrench on tree c about its frame origin xi[0..2]: the modules
 * that say they are static loads (HD_FORCE_STATIC), at the sim's current
 * history and inputs. */
static int residual(hd_sim *s, const hd_cluster *c, const double xi[6], hd_body_state *bs, double W[6]) {
  const hd_model *m = s->m;
  place_tree(m, c, xi, bs);
  memset(W, 0, 6 * sizeof(double));
  size_t n6 = (size_t)m->nbody * 6;
  double *scratch = s->W;
  for (int i = 0; i < s->forces.n; i++) {
    hd_module *md = &s->forces.mod[i];
    if (!(md->lay.flags & HD_FORCE_STATIC)) continue;
    memset(scratch, 0, n6 * sizeof(double));
    hd_force_at at = hd_forces_at(&s->forces, i, 0.0, bs, NULL);
    if (md->ops->compute(md->self, m, &at, scratch) < 0)
      return hd_sim_fail(s, HD_ENUMERIC, "equilibrium: force module '%s' failed", md->ops->name);
    for (int k = 0; k < c->nmember; k++) {
      int b = c->member[k];
      double d[3] = {bs[b].com[0] - xi[0], bs[b].com[1] - xi[1], bs[b].com[2] - xi[2]}, w[6];
      hd_wrench_transfer(scratch + 6 * b, d, w);
      for (int q = 0; q < 6; q++) W[q] += w[q];
    }
  }
  return HD_OK;
}

/* A norm mixing forces and moments: moments over the tree's size. */
static double wnorm(const double W[6], double L) {
  double s = 0;
  for (int q = 0; q < 6; q++) s += (q < 3 ? W[q] * W[q] : W[q] * W[q] / (L * L));
  return sqrt(s);
}

int hd_sim_equilibrium(hd_sim *s, hd_equilibrium_info *info) {
  if (!s) return HD_EINVAL;
  if (hd_sim_in_callback(s, "hd_sim_equilibrium")) return HD_ESTATE;
  const hd_model *m = s->m;
  hd_clusters trees;
  if (hd_clusters_build(m, HD_GROUP_TREES, &trees)) return hd_sim_fail(s, HD_ENOMEM, "out of memory");
  hd_body_state *bs = calloc((size_t)m->nbody, sizeof *bs);
  if (!bs) {
    hd_clusters_free(&trees);
    return hd_sim_fail(s, HD_ENOMEM, "out of memory");
  }
  memcpy(bs, s->bs0, sizeof *bs * (size_t)m->nbody);
  int rc = HD_OK, iters = 0;
  double worst = 0;
  for (int t = 0; t < trees.ncluster && !rc; t++) {
    const hd_cluster *c = &trees.cluster[t];
    if (c->grounded) continue;
    double weight = c->mass * (m->g > 0 ? m->g : 1.0), L = 1.0;
    for (int k = 0; k < c->nmember; k++) L = fmax(L, sqrt(hd_dot3(m->body[c->member[k]].com, m->body[c->member[k]].com)));
    double xi[6] = {0}, W[6], J[36], step[6];
    if ((rc = residual(s, c, xi, bs, W))) break;
    int it = 0;
    for (; it < EQ_MAX_ITER && wnorm(W, L) > 1e-9 * weight; it++) {
      for (int j = 0; j < 6; j++) {
        double h = j < 3 ? 1e-4 : 1e-6, xp[6], xm[6], Wp[6], Wm[6];
        memcpy(xp, xi, sizeof xp);
        memcpy(xm, xi, sizeof xm);
        xp[j] += h;
        xm[j] -= h;
        if ((rc = residual(s, c, xp, bs, Wp)) || (rc = residual(s, c, xm, bs, Wm))) break;
        for (int i = 0; i < 6; i++) J[6 * i + j] = (Wp[i] - Wm[i]) / (2 * h);
      }
      if (rc) break;
      /* A DOF without any stiffness (a free yaw, say) has a zero column:
       * hold it with a unit spring so the solve stays regular. */
      for (int j = 0; j < 6; j++) {
        double col = 0;
        for (int i = 0; i < 6; i++) col += fabs(J[6 * i + j]);
        if (col == 0) J[7 * j] = -1.0;
      }
      for (int i = 0; i < 6; i++) step[i] = -W[i];
      lapack_int ipiv[6];
      if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, J, 6, ipiv, step, 1) != 0) {
        rc = hd_sim_fail(s, HD_ENUMERIC, "equilibrium: singular stiffness for body '%s'", m->body[c->member[0]].name);
        break;
      }
      /* Backtracking: accept the first fraction that reduces the residual. */
      double r0 = wnorm(W, L), lam = 1.0, xn[6], Wn[6];
      for (int k = 0; k < 30; k++, lam *= 0.5) {
        for (int q = 0; q < 6; q++) xn[q] = xi[q] + lam * step[q];
        if ((rc = residual(s, c, xn, bs, Wn))) break;
        if (wnorm(Wn, L) < r0) break;
      }
      if (rc) break;
      memcpy(xi, xn, sizeof xi);
      memcpy(W, Wn, sizeof W);
    }
    if (rc) break;
    iters = it > iters ? it : iters;
    worst = fmax(worst, wnorm(W, L));
    if (wnorm(W, L) > 1e-6 * weight) {
      rc = hd_sim_fail(s, HD_ENUMERIC, "equilibrium: no convergence for body '%s' (residual %.3g N after %d iterations)",
                       m->body[c->member[0]].name, wnorm(W, L), it);
      break;
    }
    /* The scene's initial displacement and velocity go on top, DOF by DOF. */
    const hd_body_def *src = NULL;
    for (int k = 0; k < c->nmember; k++)
      if (m->body[c->member[k]].has_initial) src = &m->body[c->member[k]];
    double x0[6];
    for (int q = 0; q < 6; q++) x0[q] = xi[q] + (src ? src->disp0[q] : 0);
    place_tree(m, c, x0, s->bs0);
    if (src)
      for (int k = 0; k < c->nmember; k++) {
        hd_body_state *b = &s->bs0[c->member[k]];
        double r[3] = {b->com[0] - b->origin[0], b->com[1] - b->origin[1], b->com[2] - b->origin[2]}, wr[3];
        hd_cross(src->vel0 + 3, r, wr);
        for (int d = 0; d < 3; d++) {
          b->vel[d] = src->vel0[d] + wr[d];
          b->omega[d] = src->vel0[3 + d];
        }
      }
    for (int k = 0; k < c->nmember; k++) hd_body_add_spin(&m->body[c->member[k]], &s->bs0[c->member[k]]);
    for (int k = 0; k < c->nmember; k++)
      for (int q = 0; q < 6; q++) s->eq_disp[6 * c->member[k] + q] = xi[q];
  }
  free(bs);
  hd_clusters_free(&trees);
  if (info) {
    info->iterations = iters;
    info->residual = worst;
  }
  if (rc) return rc;
  return hd_sim_reset(s);
}

int hd_sim_equilibrium_displacement(const hd_sim *s, int body, double disp[6]) {
  if (!s || !disp || body < 0 || body >= s->m->nbody) return HD_EINVAL;
  memcpy(disp, s->eq_disp + 6 * body, 6 * sizeof(double));
  return HD_OK;
}
