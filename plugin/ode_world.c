/* ODE adapter (ode_world.h). ODE's own conventions stop here: dReal, 1-means-
 * success, and its world/body/joint handles. */
#include "plugin/ode_world.h"

#include <hydrode/hd_error.h>
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"

#ifndef dDOUBLE
#error "hydrode needs ODE built in double precision (dDOUBLE)"
#endif
_Static_assert(sizeof(dReal) == sizeof(double), "ODE must be double precision");

struct hd_ode_world {
  const hd_model *m;
  dWorldID world;
  dBodyID *body;
  dJointID *joint;
  double *snap;   /* 13 per body: pos, quat, linvel, angvel */
};

static void place_body(dBodyID b, const hd_body_state *s) {
  dBodySetPosition(b, s->com[0], s->com[1], s->com[2]);
  dQuaternion q = {s->quat[0], s->quat[1], s->quat[2], s->quat[3]};
  dBodySetQuaternion(b, q);
  dBodySetLinearVel(b, s->vel[0], s->vel[1], s->vel[2]);
  dBodySetAngularVel(b, s->omega[0], s->omega[1], s->omega[2]);
}

static dBodyID joint_body(const hd_ode_world *w, int i) {
  return i == HD_WORLD ? 0 : w->body[i];
}

static int build_joint(hd_ode_world *w, int j, const hd_body_state *init) {
  const hd_joint_def *jd = &w->m->joint[j];
  int ref = jd->body1 != HD_WORLD ? jd->body1 : jd->body2;
  const hd_body_state *s = &init[ref];
  double anchor[3], axis[3];
  hd_body_state_point(s, jd->anchor, anchor);
  hd_mat3_vec(s->R, jd->axis, axis);
  dJointID id = 0;
  switch (jd->type) {
    case HD_JOINT_FIXED:
      id = dJointCreateFixed(w->world, 0);
      break;
    case HD_JOINT_HINGE:
      id = dJointCreateHinge(w->world, 0);
      break;
    case HD_JOINT_SLIDER:
      id = dJointCreateSlider(w->world, 0);
      break;
  }
  if (!id) return HD_ENOMEM;
  dJointAttach(id, joint_body(w, jd->body1), joint_body(w, jd->body2));
  if (jd->type == HD_JOINT_FIXED) {
    dJointSetFixed(id);
  } else if (jd->type == HD_JOINT_HINGE) {
    dJointSetHingeAnchor(id, anchor[0], anchor[1], anchor[2]);
    dJointSetHingeAxis(id, axis[0], axis[1], axis[2]);
  } else {
    dJointSetSliderAxis(id, axis[0], axis[1], axis[2]);
  }
  w->joint[j] = id;
  return HD_OK;
}

hd_ode_world *hd_ode_world_create(const hd_model *m, const hd_body_state *init, char *err,
                                  size_t errlen) {
  hd_ode_world *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->m = m;
  /* ODE keeps a process-wide reference count for its own tables; one
   * init/close pair per world keeps two sims independent. */
  dInitODE2(0);
  w->world = dWorldCreate();
  dWorldSetGravity(w->world, 0, 0, 0); /* gravity is a force module */
  dWorldSetAutoDisableFlag(w->world, 0);
  w->body = calloc((size_t)m->nbody, sizeof(dBodyID));
  w->joint = calloc((size_t)(m->njoint ? m->njoint : 1), sizeof(dJointID));
  w->snap = calloc((size_t)m->nbody * 13, sizeof(double));
  if (!w->body || !w->joint || !w->snap) {
    hd_ode_world_destroy(w);
    return NULL;
  }
  for (int b = 0; b < m->nbody; b++) {
    const hd_body_def *bd = &m->body[b];
    w->body[b] = dBodyCreate(w->world);
    dMass mass;
    const double *I = bd->inertia;
    dMassSetParameters(&mass, bd->mass, 0, 0, 0, I[0], I[4], I[8], I[1], I[2], I[5]);
    if (!dMassCheck(&mass)) {
      snprintf(err, errlen, "body '%s': ODE rejects its mass properties", bd->name);
      hd_ode_world_destroy(w);
      return NULL;
    }
    dBodySetMass(w->body[b], &mass);
    /* Explicit gyroscopic torque: ODE's implicit mode would make the step's
     * response to a wrench depend on the angular velocity, and the added-mass
     * probe needs a response that depends on the configuration only. */
    dBodySetGyroscopicMode(w->body[b], 0);
    place_body(w->body[b], &init[b]);
  }
  for (int j = 0; j < m->njoint; j++) {
    if (build_joint(w, j, init)) {
      snprintf(err, errlen, "joint '%s': could not be created", m->joint[j].name);
      hd_ode_world_destroy(w);
      return NULL;
    }
  }
  return w;
}

void hd_ode_world_destroy(hd_ode_world *w) {
  if (!w) return;
  if (w->world) {
    dWorldDestroy(w->world); /* frees its bodies and joints */
    dCloseODE();
  }
  free(w->body);
  free(w->joint);
  free(w->snap);
  free(w);
}

void hd_ode_world_set_states(hd_ode_world *w, const hd_body_state *s) {
  for (int b = 0; b < w->m->nbody; b++) place_body(w->body[b], &s[b]);
}

void hd_ode_world_get_states(const hd_ode_world *w, hd_body_state *s) {
  for (int b = 0; b < w->m->nbody; b++) {
    dBodyID id = w->body[b];
    const dReal *p = dBodyGetPosition(id), *q = dBodyGetQuaternion(id);
    const dReal *v = dBodyGetLinearVel(id), *om = dBodyGetAngularVel(id);
    hd_body_state *o = &s[b];
    for (int d = 0; d < 3; d++) {
      o->com[d] = p[d];
      o->vel[d] = v[d];
      o->omega[d] = om[d];
    }
    for (int d = 0; d < 4; d++) o->quat[d] = q[d];
    hd_quat_to_mat(o->quat, o->R);
    double rc[3];
    hd_mat3_vec(o->R, w->m->body[b].com, rc);
    for (int d = 0; d < 3; d++) o->origin[d] = o->com[d] - rc[d];
  }
}

void hd_ode_world_get_velocity(const hd_ode_world *w, int b, double v[6]) {
  const dReal *l = dBodyGetLinearVel(w->body[b]), *a = dBodyGetAngularVel(w->body[b]);
  for (int d = 0; d < 3; d++) {
    v[d] = l[d];
    v[3 + d] = a[d];
  }
}

void hd_ode_world_set_velocity(hd_ode_world *w, int b, const double v[6]) {
  dBodySetLinearVel(w->body[b], v[0], v[1], v[2]);
  dBodySetAngularVel(w->body[b], v[3], v[4], v[5]);
}

void hd_ode_world_save(hd_ode_world *w) {
  for (int b = 0; b < w->m->nbody; b++) {
    dBodyID id = w->body[b];
    double *o = w->snap + 13 * b;
    memcpy(o, dBodyGetPosition(id), 3 * sizeof(double));
    memcpy(o + 3, dBodyGetQuaternion(id), 4 * sizeof(double));
    memcpy(o + 7, dBodyGetLinearVel(id), 3 * sizeof(double));
    memcpy(o + 10, dBodyGetAngularVel(id), 3 * sizeof(double));
  }
}

void hd_ode_world_restore(hd_ode_world *w) {
  for (int b = 0; b < w->m->nbody; b++) {
    dBodyID id = w->body[b];
    const double *o = w->snap + 13 * b;
    dBodySetPosition(id, o[0], o[1], o[2]);
    dQuaternion q = {o[3], o[4], o[5], o[6]};
    dBodySetQuaternion(id, q);
    dBodySetLinearVel(id, o[7], o[8], o[9]);
    dBodySetAngularVel(id, o[10], o[11], o[12]);
  }
}

static void add_joint_springs(hd_ode_world *w) {
  for (int j = 0; j < w->m->njoint; j++) {
    const hd_joint_def *jd = &w->m->joint[j];
    if (jd->stiffness == 0 && jd->damping == 0) continue;
    if (jd->type == HD_JOINT_HINGE) {
      double th = dJointGetHingeAngle(w->joint[j]), thd = dJointGetHingeAngleRate(w->joint[j]);
      dJointAddHingeTorque(w->joint[j], -jd->stiffness * th - jd->damping * thd);
    } else if (jd->type == HD_JOINT_SLIDER) {
      double x = dJointGetSliderPosition(w->joint[j]), xd = dJointGetSliderPositionRate(w->joint[j]);
      dJointAddSliderForce(w->joint[j], -jd->stiffness * x - jd->damping * xd);
    }
  }
}

int hd_ode_world_step(hd_ode_world *w, const double *wrench, double dt) {
  for (int b = 0; b < w->m->nbody; b++) {
    const double *f = wrench + 6 * b;
    dBodyAddForce(w->body[b], f[0], f[1], f[2]);
    dBodyAddTorque(w->body[b], f[3], f[4], f[5]);
  }
  add_joint_springs(w);
  /* dWorldStep (not QuickStep): a direct solve of the constraint forces, so
   * the step is exactly affine in the applied wrenches, which the added-mass
   * probe relies on. */
  return dWorldStep(w->world, dt) ? HD_OK : HD_ENUMERIC;
}
