/* The state derivative as a function of deviations (lin_eval.h). */
#include "plugin/lin_eval.h"

#include <hydrode/hd_error.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"

#define NY_FRAME 13 /* a rigid body's block entries: CM, quaternion, velocity, angular velocity */
#define NX_FRAME 12 /* its linear states: dr, rotation vector, v, w */

static int fail(char *err, size_t n, int code, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (err && n) vsnprintf(err, n, fmt, ap);
  va_end(ap);
  return code;
}

/* q = exp(theta) (x) q0: the attitude q0 turned by the rotation vector theta
 * (inertial axes): R = R(theta) R0. */
static void turn(const double th[3], const double q0[4], double q[4]) {
  double a = sqrt(hd_dot3(th, th)), s = a > 1e-12 ? sin(0.5 * a) / a : 0.5 - a * a / 48.0, c = cos(0.5 * a);
  double p[4] = {c, s * th[0], s * th[1], s * th[2]};
  q[0] = p[0] * q0[0] - p[1] * q0[1] - p[2] * q0[2] - p[3] * q0[3];
  q[1] = p[0] * q0[1] + p[1] * q0[0] + p[2] * q0[3] - p[3] * q0[2];
  q[2] = p[0] * q0[2] - p[1] * q0[3] + p[2] * q0[0] + p[3] * q0[1];
  q[3] = p[0] * q0[3] + p[1] * q0[2] - p[2] * q0[1] + p[3] * q0[0];
}

/* The rotation vector of a unit quaternion. */
static void rotation_vector(const double q[4], double th[3]) {
  double s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), w = q[0] >= 0 ? 1.0 : -1.0;
  double a = 2.0 * atan2(s, fabs(q[0]));
  for (int k = 0; k < 3; k++) th[k] = s > 0 ? w * a * q[k + 1] / s : 0.0;
}

/* The rotation vector's rate for the angular velocity w (inertial) at
 * theta: theta' = J_l(theta)^-1 w, J_l^-1 = I - [theta]x / 2 + c [theta]x^2,
 * c = (1 - (a/2) cot(a/2)) / a^2 (-> 1/12). */
static void rotation_rate(const double th[3], const double w[3], double out[3]) {
  double a = sqrt(hd_dot3(th, th));
  double c = a < 1e-4 ? 1.0 / 12.0 + a * a / 720.0 : (1.0 - 0.5 * a / tan(0.5 * a)) / (a * a);
  double tw[3], ttw[3];
  hd_cross(th, w, tw);
  hd_cross(th, tw, ttw);
  for (int k = 0; k < 3; k++) out[k] = w[k] - 0.5 * tw[k] + c * ttw[k];
}

void hd_lin_eval_free(hd_lin_eval *e) {
  if (!e) return;
  if (e->sb) hd_single_body_ops.destroy(e->sb);
  hd_sim_destroy(e->c);
  free(e->y0);
  free(e->y);
  free(e->ydot);
  free(e->bodies0);
  free(e->bodies);
  free(e->acc);
  free(e->added);
  free(e->applied);
  free(e->lin_off);
  free(e->lin_n);
  free(e->z0);
  free(e->z);
  free(e->zdot);
  free(e->ulaw);
  free(e->x_name);
  free(e->x_unit);
  free(e->x_op);
  free(e->u_first);
  free(e->u_count);
  free(e->u_name);
  free(e->u_unit);
  free(e->u_op);
  free(e->u_block0);
  free(e->y_ch);
  free(e);
}

/* The linear states' names, units and operating values. */
static void name_states(hd_lin_eval *e, char (*zname)[HD_NAME_MAX], char (*zunit)[16]) {
  static const char *const fx[NX_FRAME] = {"x", "y", "z", "rx", "ry", "rz", "vx", "vy", "vz", "wx", "wy", "wz"};
  static const char *const fu[NX_FRAME] = {"m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s",
                                           "rad/s", "rad/s", "rad/s"};
  const hd_sim *c = e->c;
  char name[HD_NAME_MAX], unit[16];
  for (int i = 0; i < e->lay.nframe; i++) {
    hd_single_body_ops.entry_info(e->sb, HD_STATE_BODY, NY_FRAME * i, name, unit);
    char *dot = strrchr(name, '.');
    if (dot) *dot = 0;
    const double *y0 = e->y0 + NY_FRAME * i;
    double th[3];
    rotation_vector(y0 + 3, th);
    const double op[NX_FRAME] = {y0[0], y0[1], y0[2], th[0],  th[1],  th[2],
                                 y0[7], y0[8], y0[9], y0[10], y0[11], y0[12]};
    for (int k = 0; k < NX_FRAME; k++) {
      snprintf(e->x_name[NX_FRAME * i + k], HD_NAME_MAX, "%.50s.%s", name, fx[k]);
      snprintf(e->x_unit[NX_FRAME * i + k], 16, "%s", fu[k]);
      e->x_op[NX_FRAME * i + k] = op[k];
    }
  }
  int yspin = NY_FRAME * e->lay.nframe, j = e->o_spin;
  for (int s = 0; s < e->lay.nspin; s++)
    for (int k = e->with_azimuth ? 0 : 1; k < 2; k++, j++) {
      hd_single_body_ops.entry_info(e->sb, HD_STATE_BODY, yspin + 2 * s + k, e->x_name[j], e->x_unit[j]);
      e->x_op[j] = e->y0[yspin + 2 * s + k];
    }
  for (int i = 0; i < c->forces.nx; i++) {
    snprintf(e->x_name[e->o_x + i], HD_NAME_MAX, "%s", c->entry[c->o_x + i].name);
    snprintf(e->x_unit[e->o_x + i], 16, "%s", c->entry[c->o_x + i].unit);
    e->x_op[e->o_x + i] = e->y0[e->lay.nbody + i];
  }
  for (int k = 0; k < c->forces.n; k++)
    for (int i = 0; i < e->lin_n[k]; i++) {
      int q = e->o_z + e->lin_off[k] + i;
      snprintf(e->x_name[q], HD_NAME_MAX, "%.20s.%.42s", c->forces.mod[k].ops->name, zname[e->lin_off[k] + i]);
      snprintf(e->x_unit[q], 16, "%s", zunit[e->lin_off[k] + i]);
      e->x_op[q] = e->z0[e->lin_off[k] + i];
    }
}

hd_lin_eval *hd_lin_eval_create(const hd_sim *sim, int closed_loop, int with_azimuth, const char *const *inputs,
                                int ninput, const char *const *outputs, int noutput, char *err, size_t errlen) {
  hd_lin_eval *e = calloc(1, sizeof *e);
  if (!e) {
    fail(err, errlen, HD_ENOMEM, "out of memory");
    return NULL;
  }
  char msg[512];
  if (!(e->c = hd_sim_copy(sim, msg, sizeof msg))) {
    fail(err, errlen, HD_EINVAL, "linearisation works on a copy of the sim: %s", msg);
    free(e);
    return NULL;
  }
  hd_sim *c = e->c;
  const hd_model *m = c->m;
  hd_forces *f = &c->forces;
  e->closed_loop = closed_loop;
  e->with_azimuth = with_azimuth;
  e->t = hd_sim_t(c);
  for (int k = 0; k < f->n; k++)
    if (f->mod[k].lay.flags & HD_FORCE_NOT_LINEAR) {
      fail(err, errlen, HD_EINVAL, "cannot linearise: force module '%s': %s", f->mod[k].ops->name,
           f->mod[k].lay.why_not_linear);
      goto fail;
    }
  size_t nb = (size_t)(m->nbody ? m->nbody : 1);
  e->bodies0 = malloc(nb * sizeof(hd_body_state));
  e->bodies = calloc(nb, sizeof(hd_body_state));
  e->acc = calloc(6 * nb, sizeof(double));
  e->added = calloc(6 * nb, sizeof(double));
  e->applied = calloc(6 * nb, sizeof(double));
  e->lin_off = calloc((size_t)(f->n ? f->n : 1), sizeof(int));
  e->lin_n = calloc((size_t)(f->n ? f->n : 1), sizeof(int));
  e->ulaw = calloc((size_t)(f->nu ? f->nu : 1), sizeof(double));
  e->u_block0 = calloc((size_t)(f->nu ? f->nu : 1), sizeof(double));
  if (!e->bodies0 || !e->bodies || !e->acc || !e->added || !e->applied || !e->lin_off || !e->lin_n || !e->ulaw ||
      !e->u_block0)
    goto nomem;
  memcpy(e->bodies0, c->bs, nb * sizeof(hd_body_state));
  memcpy(e->u_block0, c->state + c->o_u, sizeof(double) * (size_t)f->nu);
  /* The single-body equations on the copy's modules, at the current
   * kinematics: their coordinates are the system's own. */
  hd_integrator_env *env = &e->env;
  memset(env, 0, sizeof *env);
  env->m = m;
  env->forces = f;
  env->t = e->t;
  env->nstep = hd_sim_nstep(c);
  env->hist = e->hist;
  env->init = e->bodies0;
  env->bodies = e->bodies;
  env->start = e->bodies0;
  env->acc = e->acc;
  env->added = e->added;
  env->applied = e->applied;
  env->err = e->msg;
  env->errlen = sizeof e->msg;
  if (hd_single_body_ops.create(env, &e->sb, &e->lay)) {
    fail(err, errlen, HD_EINVAL, "linearisation uses the single-body equations of the model: %s", e->msg);
    goto fail;
  }
  e->nyb = e->lay.nbody + f->nx;
  e->y0 = calloc((size_t)e->nyb + 1, sizeof(double));
  e->y = calloc((size_t)e->nyb + 1, sizeof(double));
  e->ydot = calloc((size_t)e->nyb + 1, sizeof(double));
  if (!e->y0 || !e->y || !e->ydot) goto nomem;
  env->body = e->y0;
  env->x = e->y0 + e->lay.nbody;
  if (hd_single_body_ops.reset(e->sb, env)) {
    fail(err, errlen, HD_EINVAL, "linearisation: %s", e->msg);
    goto fail;
  }
  memcpy(e->y0 + e->lay.nbody, c->state + c->o_x, sizeof(double) * (size_t)f->nx);
  /* The modules' linear states at the operating point. */
  int nlin = 0;
  for (int k = 0; k < f->n; k++) nlin += f->mod[k].ops->lin_state ? f->mod[k].lay.nlin : 0;
  e->z0 = calloc((size_t)nlin + 1, sizeof(double));
  e->z = calloc((size_t)nlin + 1, sizeof(double));
  e->zdot = calloc((size_t)nlin + 1, sizeof(double));
  char(*zname)[HD_NAME_MAX] = calloc((size_t)nlin + 1, sizeof *zname);
  char(*zunit)[16] = calloc((size_t)nlin + 1, sizeof *zunit);
  if (!e->z0 || !e->z || !e->zdot || !zname || !zunit) {
    free(zname);
    free(zunit);
    goto nomem;
  }
  for (int k = 0; k < f->n; k++) {
    const hd_module *md = &f->mod[k];
    e->lin_off[k] = e->nz;
    if (!md->ops->lin_state || md->lay.nlin <= 0) continue;
    hd_force_at at = hd_forces_at(f, k, e->t, c->bs, NULL);
    int n = md->ops->lin_state(md->self, m, &at, closed_loop, e->z0 + e->nz, zname + e->nz, zunit + e->nz);
    if (n < 0 || n > md->lay.nlin) {
      free(zname);
      free(zunit);
      fail(err, errlen, HD_EINVAL, "force module '%s': its linear states failed", md->ops->name);
      goto fail;
    }
    e->lin_n[k] = n;
    e->nz += n;
  }
  /* The linear state vector. */
  e->o_spin = NX_FRAME * e->lay.nframe;
  e->o_x = e->o_spin + (with_azimuth ? 2 : 1) * e->lay.nspin;
  e->o_z = e->o_x + f->nx;
  e->nx = e->o_z + e->nz;
  e->x_name = calloc((size_t)e->nx + 1, sizeof *e->x_name);
  e->x_unit = calloc((size_t)e->nx + 1, sizeof *e->x_unit);
  e->x_op = calloc((size_t)e->nx + 1, sizeof(double));
  if (!e->x_name || !e->x_unit || !e->x_op) {
    free(zname);
    free(zunit);
    goto nomem;
  }
  name_states(e, zname, zunit);
  free(zname);
  free(zunit);
  /* Inputs by name, outputs by channel. */
  e->nu = ninput;
  e->u_first = calloc((size_t)ninput + 1, sizeof(int));
  e->u_count = calloc((size_t)ninput + 1, sizeof(int));
  e->u_name = calloc((size_t)ninput + 1, sizeof *e->u_name);
  e->u_unit = calloc((size_t)ninput + 1, sizeof *e->u_unit);
  e->u_op = calloc((size_t)ninput + 1, sizeof(double));
  e->ny = noutput;
  e->y_ch = calloc((size_t)noutput + 1, sizeof(int));
  if (!e->u_first || !e->u_count || !e->u_name || !e->u_unit || !e->u_op || !e->y_ch) goto nomem;
  for (int j = 0; j < ninput; j++) {
    int idx = hd_sim_input_index(c, inputs[j]);
    if (idx < 0) {
      char list[600] = "";
      for (int i = 0; hd_sim_input_name(c, i) && strlen(list) < 500; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", hd_sim_input_name(c, i));
      fail(err, errlen, HD_EINVAL, "linearise: no input named '%s' (inputs: %s)", inputs[j], list);
      goto fail;
    }
    e->u_first[j] = c->input[idx].first;
    e->u_count[j] = c->input[idx].count;
    snprintf(e->u_name[j], HD_NAME_MAX, "%s", c->input[idx].name);
    snprintf(e->u_unit[j], 16, "%s", c->input[idx].unit);
    e->u_op[j] = e->u_block0[e->u_first[j]];
  }
  for (int j = 0; j < noutput; j++)
    if ((e->y_ch[j] = hd_sim_channel_index(c, outputs[j])) < 0) {
      fail(err, errlen, HD_EINVAL, "linearise: no channel named '%s' (hydrode channels SCENE lists them)",
           outputs[j]);
      goto fail;
    }
  /* From here on the copy's modules are in linearisation mode. */
  f->lin_off = e->lin_off;
  f->lin_n = e->lin_n;
  f->closed_loop = closed_loop;
  return e;
nomem:
  fail(err, errlen, HD_ENOMEM, "out of memory (linearisation)");
fail:
  hd_lin_eval_free(e);
  return NULL;
}

/* The single-body block and the linear states at deviations dx. */
static void build(hd_lin_eval *e, const double *dx) {
  for (int i = 0; i < e->lay.nframe; i++) {
    const double *y0 = e->y0 + NY_FRAME * i, *d = dx + NX_FRAME * i;
    double *y = e->y + NY_FRAME * i;
    for (int k = 0; k < 3; k++) {
      y[k] = y0[k] + d[k];
      y[7 + k] = y0[7 + k] + d[6 + k];
      y[10 + k] = y0[10 + k] + d[9 + k];
    }
    turn(d + 3, y0 + 3, y + 3);
  }
  int yspin = NY_FRAME * e->lay.nframe;
  for (int s = 0; s < e->lay.nspin; s++) {
    const double *d = dx + e->o_spin + (e->with_azimuth ? 2 * s : s);
    e->y[yspin + 2 * s] = e->y0[yspin + 2 * s] + (e->with_azimuth ? d[0] : 0.0);
    e->y[yspin + 2 * s + 1] = e->y0[yspin + 2 * s + 1] + (e->with_azimuth ? d[1] : d[0]);
  }
  for (int i = 0; i < e->c->forces.nx; i++) e->y[e->lay.nbody + i] = e->y0[e->lay.nbody + i] + dx[e->o_x + i];
  for (int i = 0; i < e->nz; i++) e->z[i] = e->z0[i] + dx[e->o_z + i];
}

static void apply_inputs(hd_lin_eval *e, const double *du) {
  hd_sim *c = e->c;
  double *u = c->state + c->o_u;
  memcpy(u, e->u_block0, sizeof(double) * (size_t)c->forces.nu);
  for (int j = 0; du && j < e->nu; j++)
    for (int k = 0; k < e->u_count[j]; k++) u[e->u_first[j] + k] += du[j];
}

int hd_lin_eval_at(hd_lin_eval *e, const double *dx, const double *du, double *xdot, double *yout) {
  hd_sim *c = e->c;
  hd_forces *f = &c->forces;
  build(e, dx);
  apply_inputs(e, du);
  f->lin_z = e->z;
  f->lin_zdot = e->zdot;
  f->lin_u = NULL;
  e->env.body = e->y;
  e->env.x = e->y + e->lay.nbody;
  int rc = hd_single_body_ops.eval(e->sb, &e->env, e->y, e->ydot);
  if (rc) return rc;
  for (int i = 0; i < e->lay.nframe; i++) {
    const double *y = e->y + NY_FRAME * i, *yd = e->ydot + NY_FRAME * i, *d = dx + NX_FRAME * i;
    double *xd = xdot + NX_FRAME * i;
    memcpy(xd, yd, 3 * sizeof(double));
    rotation_rate(d + 3, y + 10, xd + 3);
    memcpy(xd + 6, yd + 7, 6 * sizeof(double));
  }
  int yspin = NY_FRAME * e->lay.nframe;
  for (int s = 0; s < e->lay.nspin; s++) {
    double *xd = xdot + e->o_spin + (e->with_azimuth ? 2 * s : s);
    if (e->with_azimuth) *xd++ = e->ydot[yspin + 2 * s];
    *xd = e->ydot[yspin + 2 * s + 1];
  }
  memcpy(xdot + e->o_x, e->ydot + e->lay.nbody, sizeof(double) * (size_t)f->nx);
  memcpy(xdot + e->o_z, e->zdot, sizeof(double) * (size_t)e->nz);
  if (!yout || e->ny == 0) return HD_OK;
  /* The outputs are the channels of the copy put at this point: its
   * continuous states, kinematics and accelerations, and (closed loop) the
   * commands its controller's law holds. */
  size_t nb = (size_t)c->m->nbody;
  memcpy(c->state + c->o_x, e->y + e->lay.nbody, sizeof(double) * (size_t)f->nx);
  memcpy(c->bs, e->bodies, nb * sizeof(hd_body_state));
  memcpy(c->acc, e->acc, 6 * nb * sizeof(double));
  if (e->closed_loop) {
    memcpy(e->ulaw, c->state + c->o_u, sizeof(double) * (size_t)f->nu);
    f->lin_u = e->ulaw;
    rc = hd_forces_eval(f, e->t, c->bs, NULL, c->W, 0, 0);
    f->lin_u = NULL;
    if (rc) return rc;
    memcpy(c->state + c->o_u, e->ulaw, sizeof(double) * (size_t)f->nu);
  }
  if ((rc = hd_sim_record(c))) return rc;
  for (int j = 0; j < e->ny; j++) yout[j] = hd_sim_channel_value(c, e->y_ch[j]);
  return HD_OK;
}

void hd_lin_eval_bodies(hd_lin_eval *e, const double *dx, hd_body_state *out) {
  build(e, dx);
  e->env.body = e->y;
  e->env.x = e->y + e->lay.nbody;
  hd_single_body_ops.load(e->sb, &e->env);
  memcpy(out, e->bodies, sizeof(hd_body_state) * (size_t)e->c->m->nbody);
}

double hd_lin_eval_xstep(const hd_lin_eval *e, int i, double h) {
  if (i < e->o_spin) {
    int k = i % NX_FRAME;
    return h * (k < 3 ? 10.0 : 1.0); /* 1e-4 m, 1e-5 rad, 1e-5 m/s, 1e-5 rad/s at the default h */
  }
  return h * fmax(fabs(e->x_op[i]), i < e->o_x ? 1.0 : 1e-2);
}

double hd_lin_eval_ustep(const hd_lin_eval *e, int i, double h) {
  const char *u = e->u_unit[i];
  double v = fabs(e->u_op[i]);
  if (!strcmp(u, "rad")) return h;
  if (!strcmp(u, "m/s")) return 10.0 * h;
  if (!strcmp(u, "N")) return h * fmax(v, 1e5);
  if (!strcmp(u, "N m")) return h * fmax(v, 1e6);
  return h * fmax(v, 1.0);
}
