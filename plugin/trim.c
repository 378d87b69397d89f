/* Trim of a turbine in steady wind (hd_sim_trim, docs/linearization.md):
 * Newton's method on the single-body equations of the model (lin_eval.h)
 * with a forward-difference Jacobian and a backtracking line search.
 *
 * Open loop the rotor speed is held at its current value; the unknowns are
 * the pose of every free body (6 each) and one command, the generator
 * torque with the blades at the controller's minimum pitch (PC_MinPit), or,
 * when that torque would take more than the controller's rated power
 * (VS_RtPwr), the collective pitch with the torque at rated power;
 * the residuals are the bodies' accelerations and the rotor's. Closed loop
 * (a native controller) the rotor speed and every linear state (the
 * controller's and the radiation's) are unknowns too, and their rates
 * residuals: the steady state of the controlled turbine. Velocities are
 * zero at the trim. */
#include <hydrode/hd_error.h>
#include <hydrode/hd_linear.h>
#include <hydrode/hd_wind.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/ptfm_pitch_feedback.h"
#include "plugin/lin_eval.h"
#include "turbine/turbine.h"

#define TRIM_MAX_ITER 40
#define TRIM_TOL 1e-9 /* m/s^2, rad/s^2 (and the linear states' rates) */

typedef struct trim {
  hd_lin_eval *e;
  int np;             /* unknowns = residuals */
  int *var;           /* per unknown: its linear state, or -1 - j for input j */
  int *res;           /* per residual: its linear state */
  double *dx, *du, *xdot;
} trim;

static int residual(trim *t, const double *p, double *r) {
  hd_lin_eval *e = t->e;
  for (int k = 0; k < t->np; k++) {
    if (t->var[k] >= 0) t->dx[t->var[k]] = p[k];
    else t->du[-1 - t->var[k]] = p[k];
  }
  int rc = hd_lin_eval_at(e, t->dx, t->du, t->xdot, NULL);
  for (int k = 0; !rc && k < t->np; k++) r[k] = t->xdot[t->res[k]];
  return rc;
}

static double norm_inf(const double *r, int n) {
  double m = 0;
  for (int k = 0; k < n; k++) m = fmax(m, fabs(r[k]));
  return m;
}

/* Newton from p (np); returns 0 converged, 1 not, <0 failure; *iters, *worst. */
static int newton(trim *t, double *p, int *iters, double *worst) {
  int n = t->np, rc = 0, it;
  double *r = calloc((size_t)n + 1, sizeof(double)), *rp = calloc((size_t)n + 1, sizeof(double));
  double *J = calloc((size_t)n * n + 1, sizeof(double)), *step = calloc((size_t)n + 1, sizeof(double));
  double *pn = calloc((size_t)n + 1, sizeof(double));
  lapack_int *ipiv = calloc((size_t)n + 1, sizeof(lapack_int));
  if (!r || !rp || !J || !step || !pn || !ipiv) rc = HD_ENOMEM;
  if (!rc) rc = residual(t, p, r);
  for (it = 0; !rc && it < TRIM_MAX_ITER && norm_inf(r, n) > TRIM_TOL; it++) {
    for (int j = 0; j < n && !rc; j++) {
      int v = t->var[j];
      double h = v >= 0 ? hd_lin_eval_xstep(t->e, v, 1e-6) : hd_lin_eval_ustep(t->e, -1 - v, 1e-6);
      double keep = p[j];
      p[j] += h;
      rc = residual(t, p, rp);
      p[j] = keep;
      for (int i = 0; i < n; i++) J[(size_t)i * n + j] = (rp[i] - r[i]) / h;
    }
    if (rc) break;
    for (int i = 0; i < n; i++) step[i] = -r[i];
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, J, n, ipiv, step, 1) != 0) {
      rc = HD_ENUMERIC;
      break;
    }
    double r0 = norm_inf(r, n), lam = 1.0;
    if (getenv("TRIM_DEBUG")) { int w = 0; for (int i = 0; i < n; i++) if (fabs(r[i]) > fabs(r[w])) w = i;
      fprintf(stderr, "it %d |r| %.3g at %s; step", it, r0, t->e->x_name[t->res[w]]); for (int i = 0; i < n && i < 8; i++) fprintf(stderr, " %.3g", step[i]); fprintf(stderr, "\n"); }
    for (int k = 0; k < 30; k++, lam *= 0.5) {
      for (int i = 0; i < n; i++) pn[i] = p[i] + lam * step[i];
      if ((rc = residual(t, pn, rp))) break;
      if (norm_inf(rp, n) < r0) break;
    }
    if (rc) break;
    memcpy(p, pn, sizeof(double) * (size_t)n);
    memcpy(r, rp, sizeof(double) * (size_t)n);
  }
  *iters = it;
  *worst = r ? norm_inf(r, n) : INFINITY;
  if (!rc) rc = *worst <= TRIM_TOL ? 0 : 1;
  free(r), free(rp), free(J), free(step), free(pn), free(ipiv);
  return rc;
}

/* The unknowns and residuals: the pose and acceleration of every free
 * body; open loop one command and the rotor's rate; closed loop every spin
 * rate and linear state but `held` (-1: none), a state whose rate is zero
 * whatever the others (the speed-error integral below rated, held by the
 * anti-windup). */
static int setup(trim *t, int closed_loop, int command, int held) {
  hd_lin_eval *e = t->e;
  int nf = e->lay.nframe, ns = e->lay.nspin, nz = e->nz - (closed_loop && held >= 0);
  int np = 6 * nf + (closed_loop ? ns + nz : 1);
  int nres = 6 * nf + ns + (closed_loop ? nz : 0);
  if (np != nres) return HD_EINVAL;
  t->np = np;
  t->var = calloc((size_t)np + 1, sizeof(int));
  t->res = calloc((size_t)np + 1, sizeof(int));
  t->dx = calloc((size_t)e->nx + 1, sizeof(double));
  t->du = calloc((size_t)e->nu + 1, sizeof(double));
  t->xdot = calloc((size_t)e->nx + 1, sizeof(double));
  if (!t->var || !t->res || !t->dx || !t->du || !t->xdot) return HD_ENOMEM;
  int k = 0, q = 0;
  for (int i = 0; i < nf; i++)
    for (int d = 0; d < 6; d++) {
      t->var[k++] = 12 * i + d;
      t->res[q++] = 12 * i + 6 + d;
    }
  for (int s = 0; s < ns; s++) {
    if (closed_loop) t->var[k++] = e->o_spin + s;
    t->res[q++] = e->o_spin + s;
  }
  for (int z = 0; closed_loop && z < e->nz; z++) {
    if (e->o_z + z == held) continue;
    t->var[k++] = e->o_z + z;
    t->res[q++] = e->o_z + z;
  }
  if (!closed_loop) t->var[k++] = -1 - command;
  /* At rest: the velocities' deviations cancel the operating point's. */
  for (int i = 0; i < nf; i++)
    for (int d = 6; d < 12; d++) t->dx[12 * i + d] = -e->x_op[12 * i + d];
  return HD_OK;
}

/* The linear state whose name ends with `suffix`, or -1. */
static int find_state(const hd_lin_eval *e, const char *suffix) {
  size_t n = strlen(suffix);
  for (int i = e->o_z; i < e->nx; i++) {
    size_t k = strlen(e->x_name[i]);
    if (k >= n && strcmp(e->x_name[i] + k - n, suffix) == 0) return i;
  }
  return -1;
}

static void trim_free(trim *t) {
  free(t->var);
  free(t->res);
  free(t->dx);
  free(t->du);
  free(t->xdot);
  hd_lin_eval_free(t->e);
  memset(t, 0, sizeof *t);
}

int hd_sim_trim(hd_sim *s, int closed_loop, hd_trim_info *info) {
  if (!s) return HD_EINVAL;
  if (hd_sim_in_callback(s, "hd_sim_trim")) return HD_ESTATE;
  const hd_model *m = s->m;
  if (!m->turbine.present) return hd_sim_fail(s, HD_EINVAL, "trim: the scene has no turbine");
  if (hd_wind_kind_of(m->wind) != HD_WIND_STEADY)
    return hd_sim_fail(s, HD_EINVAL, "trim: needs a steady wind (wind: {type: steady, speed: ...}); the scene has %s",
                       m->wind ? "an unsteady one" : "no wind");
  hd_ptfm_fb_params cp;
  hd_turbine_ctrl_params(&m->turbine, &cp);
  const double rated = cp.base.VS_RtPwr, gear = m->turbine.gearbox_ratio;
  static const char *const cmds[2] = {"GenTq", "BldPitchC"};
  char err[600] = "";
  trim t = {0};
  int rc = HD_OK, iters = 0, pitch_mode = 0, closed = 0;
  double worst = INFINITY, *p = NULL, *pose = NULL, theta = 0;
  /* Open loop first (torque, then pitch when the torque would exceed rated
   * power); closed loop then starts from the open-loop trim. */
  for (;;) {
    t.e = hd_lin_eval_create(s, closed, 0, cmds, 2, NULL, 0, err, sizeof err);
    if (!t.e) {
      free(pose);
      return hd_sim_fail(s, HD_EINVAL, "trim: %s", err);
    }
    if (t.e->lay.nspin != 1) {
      trim_free(&t);
      free(pose);
      return hd_sim_fail(s, HD_EINVAL, "trim: needs one spinning rotor (the model has %d)", t.e->lay.nspin);
    }
    if (!(fabs(t.e->x_op[t.e->o_spin]) > 1e-6)) {
      trim_free(&t);
      free(pose);
      return hd_sim_fail(s, HD_EINVAL, "trim: holds the rotor speed, which is 0 (set turbine.initial.rotor_speed)");
    }
    int wf = closed ? find_state(t.e, "ctrl.gen_speed_f") : -1, integ = closed ? find_state(t.e, "ctrl.int_spd_err") : -1;
    if (closed && (wf < 0 || integ < 0)) {
      rc = HD_EINVAL;
      snprintf(err, sizeof err, "the controller has no continuous law to trim with (a native baseline or "
                                "ptfm_pitch_feedback controller has)");
      break;
    }
    if ((rc = setup(&t, closed, pitch_mode, closed && !pitch_mode ? integ : -1))) break;
    double w = t.e->x_op[t.e->o_spin] * gear; /* generator speed held (open loop) */
    free(p);
    p = calloc((size_t)t.np + 1, sizeof(double));
    if (!p) {
      rc = HD_ENOMEM;
      break;
    }
    if (!closed && pitch_mode) t.du[0] = rated / w - t.e->u_op[0];
    if (!closed && !pitch_mode) t.du[1] = cp.base.PC_MinPit - t.e->u_op[1]; /* fine pitch below rated */
    if (closed) {
      /* The seed: the open-loop pose, the filter at the generator speed, the
       * integral that holds the open-loop pitch at zero speed error (theta =
       * GK(theta) KI I; below rated held at the minimum pitch). */
      const hd_baseline_params *b = &cp.base;
      memcpy(p, pose, sizeof(double) * 6 * (size_t)t.e->lay.nframe);
      double th = pitch_mode ? theta : b->PC_MinPit;
      double held_i = th * (1 + th / b->PC_KK) / b->PC_KI;
      for (int k = 0; k < t.np; k++) {
        if (t.var[k] == wf) p[k] = w - t.e->x_op[wf];
        if (t.var[k] == integ) p[k] = held_i - t.e->x_op[integ];
      }
      if (!pitch_mode) t.dx[integ] = held_i - t.e->x_op[integ];
    }
    rc = newton(&t, p, &iters, &worst);
    if (rc || closed) break;
    /* Open loop: more than rated power on torque means pitch regulation. */
    double torque = t.e->u_op[0] + (pitch_mode ? t.du[0] : p[t.np - 1]);
    if (!pitch_mode && torque * w > rated * (1 + 1e-9)) {
      pitch_mode = 1;
      trim_free(&t);
      continue;
    }
    if (!closed_loop) break;
    pose = malloc(sizeof(double) * 6 * (size_t)t.e->lay.nframe + 1);
    if (!pose) {
      rc = HD_ENOMEM;
      break;
    }
    memcpy(pose, p, sizeof(double) * 6 * (size_t)t.e->lay.nframe);
    theta = t.e->u_op[1] + (pitch_mode ? p[t.np - 1] : t.du[1]);
    closed = 1;
    trim_free(&t);
  }
  free(pose);
  if (rc == 0) {
    /* The trimmed state: bodies at rest at the solved pose, the rotor
     * spinning, the commands; the sim restarts there. */
    for (int k = 0; k < t.np; k++)
      if (t.var[k] >= 0) t.dx[t.var[k]] = p[k];
      else t.du[-1 - t.var[k]] = p[k];
    double *xd = calloc((size_t)t.e->nx + 1, sizeof(double)), *yv = NULL;
    rc = xd ? hd_lin_eval_at(t.e, t.dx, t.du, xd, yv) : HD_ENOMEM;
    free(xd);
    if (!rc && closed_loop) {
      /* The law's commands land in the copy's inputs with an output pass. */
      hd_sim *c = t.e->c;
      memcpy(t.e->ulaw, c->state + c->o_u, sizeof(double) * (size_t)c->forces.nu);
      c->forces.lin_u = t.e->ulaw;
      rc = hd_forces_eval(&c->forces, t.e->t, c->bs, NULL, c->W, 0, 0);
      c->forces.lin_u = NULL;
      if (!rc) memcpy(c->state + c->o_u, t.e->ulaw, sizeof(double) * (size_t)c->forces.nu);
    }
    if (!rc) {
      hd_body_state *bodies = malloc(sizeof *bodies * (size_t)m->nbody);
      double *u = malloc(sizeof(double) * ((size_t)s->forces.nu + 1));
      if (!bodies || !u) rc = HD_ENOMEM;
      if (!rc) {
        hd_lin_eval_bodies(t.e, t.dx, bodies);
        memcpy(u, t.e->c->state + t.e->c->o_u, sizeof(double) * (size_t)s->forces.nu);
        memcpy(s->bs0, bodies, sizeof *bodies * (size_t)m->nbody);
        rc = hd_sim_reset(s);
        if (!rc) {
          memcpy(s->state + s->o_u, u, sizeof(double) * (size_t)s->forces.nu);
          s->recorded = 0;
          hd_sim_settle(s);
        }
      }
      free(bodies);
      free(u);
    }
  }
  if (info) {
    memset(info, 0, sizeof *info);
    info->iterations = iters;
    info->residual = worst;
    info->pitch_regulated = pitch_mode;
    if (t.e) {
      int ig = hd_sim_input_index(s, "GenTq"), ip = hd_sim_input_index(s, "BldPitch1");
      if (ig >= 0) hd_sim_get_input(s, ig, &info->gen_torque);
      if (ip >= 0) hd_sim_get_input(s, ip, &info->pitch);
      info->rotor_speed = t.e->x_op[t.e->o_spin] + (closed_loop && t.np ? t.dx[t.e->o_spin] : 0.0);
    }
  }
  if (rc < 0 && t.e)
    snprintf(err, sizeof err, "%s%s", t.e->msg[0] ? t.e->msg : "", t.e->c->forces.err[0] ? t.e->c->forces.err : "");
  trim_free(&t);
  free(p);
  if (rc > 0)
    return hd_sim_fail(s, HD_ENUMERIC, "trim: no convergence (largest acceleration %.3g after %d iterations)", worst,
                       iters);
  if (rc < 0) return hd_sim_fail(s, rc, "trim failed: %s", err[0] ? err : "numerical failure");
  return HD_OK;
}
