/* Continuous states of the force modules in the multibody path: integrated
 * by CVODE across each body step, with the bodies' kinematics interpolated
 * linearly between the two ends of the step (the orientation by normalised
 * quaternion interpolation); both ends are second-order accurate (see
 * sim_step.c), so is the interpolation. */
#include <hydrode/hd_error.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"
#include "plugin/cvode_integrator.h"
#include "plugin/sim_internal.h"

struct hd_substates {
  hd_cvode *cv;
  hd_sim *sim;
  double t0, t1;   /* the current step */
};

static void interpolate(const hd_sim *s, double a, hd_body_state *out) {
  for (int b = 0; b < s->m->nbody; b++) {
    const hd_body_state *p = &s->bs_prev[b], *q = &s->bs[b];
    hd_body_state *o = &out[b];
    double sign = hd_dot3(p->quat + 1, q->quat + 1) + p->quat[0] * q->quat[0] < 0 ? -1.0 : 1.0;
    for (int d = 0; d < 4; d++) o->quat[d] = (1 - a) * p->quat[d] + a * sign * q->quat[d];
    hd_quat_normalize(o->quat);
    hd_quat_to_mat(o->quat, o->R);
    for (int d = 0; d < 3; d++) {
      o->com[d] = (1 - a) * p->com[d] + a * q->com[d];
      o->vel[d] = (1 - a) * p->vel[d] + a * q->vel[d];
      o->omega[d] = (1 - a) * p->omega[d] + a * q->omega[d];
    }
    double rc[3];
    hd_mat3_vec(o->R, s->m->body[b].com, rc);
    for (int d = 0; d < 3; d++) o->origin[d] = o->com[d] - rc[d];
  }
}

static int rhs(double t, const double *x, double *xdot, void *user) {
  hd_substates *sub = user;
  hd_sim *s = sub->sim;
  double h = sub->t1 - sub->t0;
  double a = h > 0 ? (t - sub->t0) / h : 1.0;
  if (a < 0) a = 0;
  if (a > 1) a = 1;
  interpolate(s, a, s->bs_tmp);
  return hd_sim_eval_derivatives(s, t, s->bs_tmp, x, xdot);
}

hd_substates *hd_substates_create(hd_sim *s, char *err, size_t errlen) {
  hd_substates *sub = calloc(1, sizeof *sub);
  if (!sub) return NULL;
  sub->sim = s;
  sub->t0 = sub->t1 = s->t;
  /* Tight tolerances: the right-hand side steps at every body step (the
   * velocity is piecewise constant), so CVODE's local errors add up over the
   * steps; at 1e-8 they showed as a floor in the convergence test
   * (tests/plugin/test_substates.c), at 1e-12 they do not. */
  sub->cv = hd_cvode_create(s->nx, s->x, s->t, rhs, sub, 1e-12, 1e-14, err, errlen);
  if (!sub->cv) {
    free(sub);
    return NULL;
  }
  return sub;
}

void hd_substates_destroy(hd_substates *sub) {
  if (!sub) return;
  hd_cvode_destroy(sub->cv);
  free(sub);
}

int hd_substates_reset(hd_substates *sub, hd_sim *s) {
  sub->t0 = sub->t1 = s->t;
  return hd_cvode_reinit(sub->cv, s->t) ? hd_sim_fail(s, HD_ENUMERIC, "CVODE reinit failed") : HD_OK;
}

int hd_substates_advance(hd_substates *sub, hd_sim *s, double t0, double t1) {
  sub->t0 = t0;
  sub->t1 = t1;
  if (hd_cvode_advance(sub->cv, t1))
    return hd_sim_fail(s, HD_ENUMERIC, "CVODE failed on the continuous states at t = %.6g s", t0);
  return HD_OK;
}
