/* Gravity and the commanded external wrench as force modules. Gravity is a
 * module (not ODE's world gravity) so that both formulations apply it the
 * same way and it is published as a channel like every other force. */
#include "plugin/builtin_forces.h"

#include <stdio.h>

#include "bodies/spatial.h"

static void gravity_layout(const void *self, const hd_model *m, hd_force_layout *out) {
  out->flags = HD_FORCE_ALL_BODIES | HD_FORCE_STATIC;
}

static int gravity_compute(const void *self, const hd_model *m, const hd_force_at *at, double *wrench) {
  for (int b = 0; b < m->nbody; b++) wrench[6 * b + 2] -= m->body[b].mass * m->g;
  return 0;
}

const hd_force_ops hd_gravity_ops = {
    .name = "Grav",
    .description = "gravity",
    .layout = gravity_layout,
    .compute = gravity_compute,
};

static void command_layout(const void *self, const hd_model *m, hd_force_layout *out) {
  out->ninput = 6 * m->nbody;
  out->flags = HD_FORCE_ALL_BODIES | HD_FORCE_STATIC;
}

static void command_entry(const void *self, const hd_model *m, hd_entry_kind kind, int i, hd_entry_info *out) {
  static const char *const comp[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
  if (kind != HD_ENTRY_INPUT) return;
  snprintf(out->name, sizeof out->name, "%.50s.%s", m->body[i / 6].name, comp[i % 6]);
  snprintf(out->unit, sizeof out->unit, "%s", i % 6 < 3 ? "N" : "N m");
}

static int command_compute(const void *self, const hd_model *m, const hd_force_at *at, double *wrench) {
  const double *cmd = at->u;
  for (int b = 0; b < m->nbody; b++) {
    const hd_body_state *s = &at->bodies[b];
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
    .layout = command_layout,
    .entry_info = command_entry,
    .compute = command_compute,
};
