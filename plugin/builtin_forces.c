/* Gravity and the commanded external wrench as force modules. Gravity is a
 * module (not ODE's world gravity) so that both formulations apply it the
 * same way and it is published as a channel like every other force. */
#include "plugin/builtin_forces.h"

#include "bodies/spatial.h"

static int gravity_compute(const void *self, const hd_model *m, double t,
                           const hd_body_state *bodies, const double *x, double *wrench) {
  for (int b = 0; b < m->nbody; b++) wrench[6 * b + 2] -= m->body[b].mass * m->g;
  return 0;
}

const hd_force_ops hd_gravity_ops = {
    .name = "Grav",
    .description = "gravity",
    .compute = gravity_compute,
};

static int command_create(const hd_model *m, void *user, void **self, char *err, size_t n) {
  *self = user;
  return 0;
}

static int command_compute(const void *self, const hd_model *m, double t,
                           const hd_body_state *bodies, const double *x, double *wrench) {
  const double *cmd = self;
  for (int b = 0; b < m->nbody; b++) {
    const hd_body_state *s = &bodies[b];
    double d[3] = {s->origin[0] - s->com[0], s->origin[1] - s->com[1], s->origin[2] - s->com[2]};
    double w[6];
    hd_wrench_transfer(cmd + 6 * b, d, w);
    for (int i = 0; i < 6; i++) wrench[6 * b + i] += w[i];
  }
  return 0;
}

const hd_force_ops hd_command_ops = {
    .name = "Ext",
    .description = "commanded external",
    .create = command_create,
    .compute = command_compute,
};
