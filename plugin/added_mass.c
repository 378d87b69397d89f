/* Implicit added mass for the multibody (ODE) path. "Body" below is an ODE
 * body (a welded group of model bodies, see ode_world.h).
 *
 * ODE bodies carry a scalar mass and a 3x3 inertia, but a body in water moves
 * as if its mass matrix were M + A with A a full 6x6 (6N x 6N between bodies).
 * Applying -A a with the previous step's acceleration is unstable once A
 * exceeds M (the known failure of lagged schemes). Instead we use that, for a
 * fixed state, an ODE step (dWorldStep, a direct constraint solve) is affine
 * in the applied wrenches: the new velocities of the added-mass bodies are
 *     u(W + f) = u(W) + P f,
 * with P (n x n, n = 6 x bodies with added mass) the constrained response,
 * joints and all. P is measured by probing: step with unit wrenches on each
 * DOF from a saved state and restore. Then the added-mass wrench that makes
 * f = -A (u_new - u_old)/h exact solves
 *     (h I + A P) f = -A (u(W) - u_old),
 * and the real step is taken with W + f: the same as integrating (M + A),
 * couplings through joints included, stable for any A/M.
 *
 * How exact P must be: with A >> M an error d in P becomes an error of about
 * d A/M in the acceleration, so P may not go stale. P depends only on the
 * configuration (ODE's gyroscopic term is explicit, see ode_world.c), and a
 * rigid rotation of the whole system rotates it: P_ij = Q_i Pb_ij Q_j^T with
 * Q = diag(R, R) of bodies i and j. So P is kept in body axes (Pb) and rotated
 * to the current orientations every step, which is exact while the bodies
 * keep their relative configuration (fixed joints); it is re-probed when any
 * body has turned relative to the first added-mass body by more than
 * model.probe_angle, or moved relative to it by more than that angle times
 * the system's size.
 *
 * The probe's memory (Pb and the configuration it was taken at) is state:
 * a response measured at another configuration changes the last digits, so
 * it lives in the multibody integrator's history, not here. */
#include "plugin/added_mass.h"

#include <hydrode/hd_error.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/composite.h"
#include "bodies/spatial.h"

/* The probe's memory in the history: Pb (n x n), then per model body the
 * relative orientation (4), CM (3) and spin axis (3) at the probe, then the
 * system's size (m), valid and the probe count. */
struct hd_mb_added_mass {
  const hd_model *m;
  int nb;          /* ODE bodies carrying added mass */
  int *ib;         /* their ODE body indices */
  int *rep;        /* one model body of each (gives its orientation) */
  int *slot_of;    /* per model body: its ODE body's index in ib, or -1 */
  double *points;  /* 3 per model body: its ODE body's CM (the assembly's points) */
  int n;           /* 6 nb */
  int nhist;
  int o_q, o_r, o_a, o_size, o_valid, o_count; /* offsets in the history */
  double *P;       /* n x n response, column-major (unit wrench -> velocity change): scratch */
  double *Msys;    /* n x n system matrix, column-major */
  double *A;       /* n x n added mass at the ODE bodies' CMs, row-major */
  double *bias;    /* n: velocity-dependent added-mass wrench at the CMs */
  double *u_old, *u_base, *u, *rhs, *acc;
  double *extra;   /* 6 per ODE body: wrench passed to the ODE step */
  double *scale;   /* n: probe magnitude per DOF */
  int *ipiv;
  double *spin;    /* 3 per model body: axis of a body free to spin on it (hd_body_spin_joint), else 0 */
};

void hd_mb_added_mass_destroy(hd_mb_added_mass *am) {
  if (!am) return;
  free(am->ib);
  free(am->rep);
  free(am->slot_of);
  free(am->points);
  free(am->P);
  free(am->Msys);
  free(am->A);
  free(am->bias);
  free(am->u_old);
  free(am->u_base);
  free(am->u);
  free(am->rhs);
  free(am->acc);
  free(am->extra);
  free(am->scale);
  free(am->ipiv);
  free(am->spin);
  free(am);
}

hd_mb_added_mass *hd_mb_added_mass_create(const hd_model *m, const hd_ode_world *w, const int *has) {
  hd_mb_added_mass *am = calloc(1, sizeof *am);
  if (!am) return NULL;
  am->m = m;
  int nib = hd_ode_world_ibody_count(w), nbody = m->nbody;
  am->ib = malloc(sizeof(int) * (size_t)(nib ? nib : 1));
  am->rep = malloc(sizeof(int) * (size_t)(nib ? nib : 1));
  am->slot_of = malloc(sizeof(int) * (size_t)(nbody ? nbody : 1));
  am->points = calloc((size_t)(nbody ? nbody : 1) * 3, sizeof(double));
  if (!am->ib || !am->rep || !am->slot_of || !am->points) goto fail;
  for (int i = 0; i < nib; i++) {
    int on = 0;
    for (int b = 0; b < nbody; b++) on |= has[b] && hd_ode_world_ibody_of(w, b) == i;
    if (!on) continue;
    am->ib[am->nb] = i;
    am->rep[am->nb++] = hd_ode_world_ibody_member(w, i);
  }
  for (int b = 0; b < nbody; b++) {
    int ib = hd_ode_world_ibody_of(w, b);
    am->slot_of[b] = -1;
    for (int i = 0; ib >= 0 && i < am->nb; i++)
      if (am->ib[i] == ib) am->slot_of[b] = i;
  }
  int n = am->n = 6 * am->nb;
  size_t nn = (size_t)n * (size_t)n, nv = (size_t)(n ? n : 1);
  am->o_q = (int)nn;
  am->o_r = am->o_q + 4 * nbody;
  am->o_a = am->o_r + 3 * nbody;
  am->o_size = am->o_a + 3 * nbody;
  am->o_valid = am->o_size + 1;
  am->o_count = am->o_valid + 1;
  am->nhist = am->o_count + 1;
  am->P = calloc(nn ? nn : 1, sizeof(double));
  am->Msys = calloc(nn ? nn : 1, sizeof(double));
  am->A = calloc(nn ? nn : 1, sizeof(double));
  am->bias = calloc(nv, sizeof(double));
  am->u_old = calloc(nv, sizeof(double));
  am->u_base = calloc(nv, sizeof(double));
  am->u = calloc(nv, sizeof(double));
  am->rhs = calloc(nv, sizeof(double));
  am->acc = calloc(nv, sizeof(double));
  am->scale = calloc(nv, sizeof(double));
  am->ipiv = calloc(nv, sizeof(int));
  am->extra = calloc((size_t)(nib ? nib : 1) * 6, sizeof(double));
  am->spin = calloc((size_t)(nbody ? nbody : 1) * 3, sizeof(double));
  if (!am->P || !am->Msys || !am->A || !am->bias || !am->u_old || !am->u_base || !am->u || !am->rhs || !am->acc ||
      !am->scale || !am->ipiv || !am->extra || !am->spin)
    goto fail;
  /* A body on a hinge through its CM with an inertia symmetric about the
   * hinge (a rotor) leaves the constrained response unchanged when it
   * spins: its spin must not trigger a re-probe (a turning rotor would
   * re-probe every step). */
  for (int b = 0; b < nbody; b++) hd_body_spin_joint(m, b, am->spin + 3 * b, NULL);
  for (int i = 0; i < am->nb; i++) {
    /* Probe magnitudes giving velocity changes of order 1 m/s or 1 rad/s:
     * the response is affine, so any size is exact up to round-off. */
    double mass, inertia;
    hd_ode_world_ibody_mass(w, am->ib[i], &mass, &inertia);
    for (int c = 0; c < 3; c++) {
      am->scale[6 * i + c] = mass / m->dt;
      am->scale[6 * i + 3 + c] = inertia / m->dt;
    }
  }
  return am;
fail:
  hd_mb_added_mass_destroy(am);
  return NULL;
}

int hd_mb_added_mass_history(const hd_mb_added_mass *am) { return am ? am->nhist : 0; }

void hd_mb_added_mass_entry(const hd_mb_added_mass *am, int i, char *name, char *unit) {
  const hd_model *m = am->m;
  snprintf(unit, 16, "-");
  if (i < am->o_q) {
    snprintf(name, HD_NAME_MAX, "probe.P%d_%d", i % am->n + 1, i / am->n + 1);
  } else if (i < am->o_r) {
    snprintf(name, HD_NAME_MAX, "probe.%.40s.q%c", m->body[(i - am->o_q) / 4].name, "wxyz"[(i - am->o_q) % 4]);
  } else if (i < am->o_a) {
    snprintf(name, HD_NAME_MAX, "probe.%.40s.r%c", m->body[(i - am->o_r) / 3].name, "xyz"[(i - am->o_r) % 3]);
    snprintf(unit, 16, "m");
  } else if (i < am->o_size) {
    snprintf(name, HD_NAME_MAX, "probe.%.40s.axis%c", m->body[(i - am->o_a) / 3].name, "xyz"[(i - am->o_a) % 3]);
  } else {
    snprintf(name, HD_NAME_MAX, "probe.%s", i == am->o_size ? "size" : i == am->o_valid ? "valid" : "count");
    if (i == am->o_size) snprintf(unit, 16, "m");
  }
}

void hd_mb_added_mass_reset(const hd_mb_added_mass *am, double *hist) {
  if (am) memset(hist, 0, sizeof(double) * (size_t)am->nhist);
}

static void read_velocities(const hd_mb_added_mass *am, const hd_ode_world *w, double *u) {
  for (int i = 0; i < am->nb; i++) hd_ode_world_get_velocity(w, am->ib[i], u + 6 * i);
}

/* Configuration of body b relative to the reference (first added-mass) body:
 * relative orientation and CM position in the reference body's axes. */
static void relative_config(const hd_mb_added_mass *am, const hd_body_state *bs, int b, double q[4], double r[3]) {
  const hd_body_state *ref = &bs[am->rep[0]], *bb = &bs[b];
  double Rt[9], Rrel[9], d[3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Rt[3 * i + j] = ref->R[3 * j + i];
  hd_mat3_mul(Rt, bb->R, Rrel);
  hd_mat_to_quat(Rrel, q);
  for (int k = 0; k < 3; k++) d[k] = bb->com[k] - ref->com[k];
  hd_mat3t_vec(ref->R, d, r);
}

/* The spin axis of body b in the reference body's axes (zeros if none). */
static void relative_axis(const hd_mb_added_mass *am, const hd_body_state *bs, int b, double out[3]) {
  const double *a = am->spin + 3 * b;
  double w[3];
  hd_mat3_vec(bs[b].R, a, w);
  hd_mat3t_vec(bs[am->rep[0]].R, w, out);
}

static int needs_probe(const hd_mb_added_mass *am, const hd_body_state *bs, const double *hist) {
  if (hist[am->o_valid] == 0) return 1;
  const hd_model *m = am->m;
  for (int b = 0; b < m->nbody; b++) {
    double q[4], r[3];
    relative_config(am, bs, b, q, r);
    const double *sp = am->spin + 3 * b;
    if (sp[0] != 0.0 || sp[1] != 0.0 || sp[2] != 0.0) {
      double ax[3];
      relative_axis(am, bs, b, ax);
      double c = fmin(1.0, hd_dot3(ax, hist + am->o_a + 3 * b));
      if (acos(c) > m->probe_angle) return 1;
    } else if (hd_quat_angle_between(q, hist + am->o_q + 4 * b) > m->probe_angle) {
      return 1;
    }
    const double *r0 = hist + am->o_r + 3 * b;
    double dr[3] = {r[0] - r0[0], r[1] - r0[1], r[2] - r0[2]};
    if (sqrt(hd_dot3(dr, dr)) > m->probe_angle * hist[am->o_size]) return 1;
  }
  return 0;
}

/* P = Q Pb Q^T (to_world = 1) or Pb = Q^T P Q (0), block by 3x3 block. */
static void rotate_response(hd_mb_added_mass *am, const hd_body_state *bs, double *Pb, int to_world) {
  int n = am->n, nblk = n / 3;
  const double *src = to_world ? Pb : am->P;
  double *dst = to_world ? am->P : Pb;
  for (int bi = 0; bi < nblk; bi++)
    for (int bj = 0; bj < nblk; bj++) {
      const double *Ri = bs[am->rep[bi / 2]].R, *Rj = bs[am->rep[bj / 2]].R;
      double B[9], T[9], O[9], Rt[9];
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) B[3 * a + c] = src[(3 * bi + a) + (size_t)n * (3 * bj + c)];
      const double *L = to_world ? Ri : Rt, *Rr = to_world ? Rt : Rj;
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) Rt[3 * a + c] = to_world ? Rj[3 * c + a] : Ri[3 * c + a];
      hd_mat3_mul(L, B, T);
      hd_mat3_mul(T, Rr, O);
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) dst[(3 * bi + a) + (size_t)n * (3 * bj + c)] = O[3 * a + c];
    }
}

/* One trial step from the placed pose, its velocities read, and the pose
 * placed again. */
static int step_and_read(hd_mb_added_mass *am, const hd_mb_step *st, double *u) {
  if (hd_ode_world_step(st->w, st->bodies, st->W, am->extra, am->m->dt, st->err, st->errlen)) return HD_ENUMERIC;
  read_velocities(am, st->w, u);
  hd_ode_world_place(st->w, st->pose);
  return HD_OK;
}

static int probe(hd_mb_added_mass *am, const hd_mb_step *st, double *hist) {
  for (int k = 0; k < am->n; k++) {
    double *e = am->extra + 6 * am->ib[k / 6] + k % 6;
    *e += am->scale[k];
    int rc = step_and_read(am, st, am->u);
    *e -= am->scale[k];
    if (rc) return rc;
    for (int i = 0; i < am->n; i++) am->P[i + (size_t)am->n * k] = (am->u[i] - am->u_base[i]) / am->scale[k];
  }
  rotate_response(am, st->bodies, hist, 0);
  double size = 1.0;
  for (int b = 0; b < am->m->nbody; b++) {
    double *r = hist + am->o_r + 3 * b;
    relative_config(am, st->bodies, b, hist + am->o_q + 4 * b, r);
    relative_axis(am, st->bodies, b, hist + am->o_a + 3 * b);
    size = fmax(size, sqrt(hd_dot3(r, r)));
  }
  hist[am->o_size] = size;
  hist[am->o_valid] = 1;
  hist[am->o_count] += 1;
  return HD_OK;
}

const double *hd_mb_added_mass_apply(hd_mb_added_mass *am, const hd_mb_step *st, double *hist, double *added) {
  const hd_model *m = am->m;
  int n = am->n, nib = hd_ode_world_ibody_count(st->w);
  double h = m->dt;
  if (n == 0) {
    /* Every added-mass body is welded to the world: nothing moves. */
    memset(added, 0, sizeof(double) * (size_t)m->nbody * 6);
    memset(am->extra, 0, sizeof(double) * (size_t)nib * 6);
    return am->extra;
  }
  /* The integrator's own velocities (they lead the reported state by half a
   * step after the start-up kick, see multibody.c). */
  read_velocities(am, st->w, am->u_old);
  for (int b = 0; b < m->nbody; b++)
    if (am->slot_of[b] >= 0) hd_ode_world_ibody_com(st->w, am->ib[am->slot_of[b]], am->points + 3 * b);
  memset(am->A, 0, sizeof(double) * (size_t)n * (size_t)n);
  memset(am->bias, 0, sizeof(double) * (size_t)n);
  if (hd_forces_added_mass(st->forces, st->t, st->bodies, NULL, am->slot_of, am->points, n, am->A, am->bias)) {
    snprintf(st->err, st->errlen, "%s", st->forces->err);
    return NULL;
  }
  memset(am->extra, 0, sizeof(double) * (size_t)nib * 6);
  for (int i = 0; i < am->nb; i++)
    for (int r = 0; r < 6; r++) am->extra[6 * am->ib[i] + r] = am->bias[6 * i + r];
  if (step_and_read(am, st, am->u_base) ||
      (needs_probe(am, st->bodies, hist) ? probe(am, st, hist) : (rotate_response(am, st->bodies, hist, 1), 0))) {
    char why[200];
    snprintf(why, sizeof why, "%s", st->err);
    snprintf(st->err, st->errlen, "ODE step failed in the added-mass probe at t = %.6g s (%s)", st->t, why);
    return NULL;
  }
  for (int r = 0; r < n; r++) {
    double acc = 0;
    for (int c = 0; c < n; c++) {
      double ap = 0;
      for (int k = 0; k < n; k++) ap += am->A[(size_t)r * n + k] * am->P[k + (size_t)n * c];
      am->Msys[r + (size_t)n * c] = ap + (r == c ? h : 0.0);
      acc += am->A[(size_t)r * n + c] * (am->u_base[c] - am->u_old[c]);
    }
    am->rhs[r] = -acc;
  }
  lapack_int info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, am->Msys, n, am->ipiv, am->rhs, n);
  if (info != 0) {
    snprintf(st->err, st->errlen, "added-mass system is singular at t = %.6g s", st->t);
    return NULL;
  }
  /* The step's accelerations, (u(W + f) - u_old) / h with u(W + f) = u_base + P f. */
  for (int r = 0; r < n; r++) {
    double pf = 0;
    for (int c = 0; c < n; c++) pf += am->P[r + (size_t)n * c] * am->rhs[c];
    am->acc[r] = (am->u_base[r] + pf - am->u_old[r]) / h;
  }
  for (int i = 0; i < am->nb; i++)
    for (int r = 0; r < 6; r++) am->extra[6 * am->ib[i] + r] += am->rhs[6 * i + r];
  /* Each body's own share of the solved wrench, moved to its CM, for its
   * AddMass channels. */
  if (hd_forces_added_mass_shares(st->forces, st->t, st->bodies, NULL, am->slot_of, am->points, am->acc, added)) {
    snprintf(st->err, st->errlen, "%s", st->forces->err);
    return NULL;
  }
  return am->extra;
}
