/* The thin adapter between hydrode and ODE: the only code that includes
 * <ode/ode.h>. It builds ODE bodies and joints from the model, steps them
 * under given wrenches and saves / restores their states, which the
 * added-mass probe needs. Its interface speaks plain doubles. */
#ifndef HYDRODE_PLUGIN_ODE_WORLD_H
#define HYDRODE_PLUGIN_ODE_WORLD_H

#include <hydrode/hd_force.h>
#include <hydrode/hd_model.h>

typedef struct hd_ode_world hd_ode_world;

/* Bodies placed at `init` (one state per body); joints built at that pose. */
hd_ode_world *hd_ode_world_create(const hd_model *m, const hd_body_state *init, char *err,
                                  size_t errlen);
void hd_ode_world_destroy(hd_ode_world *w);

/* Put every body at the given states (used by reset). */
void hd_ode_world_set_states(hd_ode_world *w, const hd_body_state *s);
/* Read every body's kinematics. */
void hd_ode_world_get_states(const hd_ode_world *w, hd_body_state *s);
/* Linear and angular velocity of body b (6 doubles, CM, inertial). */
void hd_ode_world_get_velocity(const hd_ode_world *w, int b, double v[6]);

/* Set body b's linear and angular velocity (6 doubles, CM, inertial). */
void hd_ode_world_set_velocity(hd_ode_world *w, int b, const double v[6]);

/* Snapshot of every body's position, orientation and velocities; restore
 * puts them back bit for bit. */
void hd_ode_world_save(hd_ode_world *w);
void hd_ode_world_restore(hd_ode_world *w);

/* One ODE step of dt with wrench (6 per body: force, moment about the CM,
 * inertial) plus the joints' own springs and dampers. 0 or HD_ENUMERIC. */
int hd_ode_world_step(hd_ode_world *w, const double *wrench, double dt);

#endif
