/* The thin adapter between hydrode and ODE: the only code that includes
 * <ode/ode.h>. It builds ODE bodies and joints from the model, steps them
 * under given wrenches and saves / restores their states, which the
 * added-mass probe needs. Its interface speaks plain doubles.
 *
 * Model bodies and ODE bodies: with fixed_joints = weld, every group of
 * model bodies welded by fixed joints is ONE ODE body (composite mass
 * properties, at the group's CM), as ODE's manual advises; a group welded
 * to the world has no ODE body at all. The force modules keep seeing each
 * model body: its kinematics follow from its ODE body's. "ibody" below is an
 * ODE (integration) body index. */
#ifndef HYDRODE_PLUGIN_ODE_WORLD_H
#define HYDRODE_PLUGIN_ODE_WORLD_H

#include <hydrode/hd_force.h>
#include <hydrode/hd_model.h>

typedef struct hd_ode_world hd_ode_world;

/* Bodies placed at `init` (one state per model body, rigidly consistent
 * within each welded group); joints built at that pose (their reference:
 * hinge angles and slider positions are zero there). */
hd_ode_world *hd_ode_world_create(const hd_model *m, const hd_body_state *init, char *err,
                                  size_t errlen);
void hd_ode_world_destroy(hd_ode_world *w);

/* Number of ODE bodies; the ODE body of model body b (-1 if grounded); one
 * model body of ODE body i (its orientation is the ODE body's). */
int hd_ode_world_ibody_count(const hd_ode_world *w);
int hd_ode_world_ibody_of(const hd_ode_world *w, int body);
int hd_ode_world_ibody_member(const hd_ode_world *w, int ibody);
/* Mass (kg) and mean principal inertia (kg m^2) of ODE body i. */
void hd_ode_world_ibody_mass(const hd_ode_world *w, int ibody, double *mass, double *inertia);
/* Current CM of ODE body i (m, inertial). */
void hd_ode_world_ibody_com(const hd_ode_world *w, int ibody, double com[3]);

/* An ODE body's pose as data: 13 doubles per ODE body, CM position (m),
 * orientation quaternion (w, x, y, z), CM velocity (m/s), angular velocity
 * (rad/s), inertial. ODE keeps no state of its own between steps: every
 * step (trial or real) starts from `place` of the sim's copy. */
#define HD_ODE_POSE 13

/* The pose of every ODE body for the model bodies' kinematics `init`. */
void hd_ode_world_initial_pose(const hd_ode_world *w, const hd_body_state *init, double *pose);
/* Put every ODE body at pose (ODE normalises the quaternion). */
void hd_ode_world_place(hd_ode_world *w, const double *pose);
/* Read every ODE body's pose (as ODE holds it, bit for bit). */
void hd_ode_world_read(const hd_ode_world *w, double *pose);
/* Every model body's kinematics from the ODE bodies' poses; `vel` (6 per
 * ODE body) replaces the poses' velocities when not NULL. Reads nothing
 * from ODE: the same poses give the same bits. */
void hd_ode_world_states(const hd_ode_world *w, const double *pose, const double *vel, hd_body_state *s);
/* Linear and angular velocity of ODE body i (6 doubles, its CM, inertial). */
void hd_ode_world_get_velocity(const hd_ode_world *w, int ibody, double v[6]);

/* One ODE step of dt. `wrench`: 6 per MODEL body (force, moment about that
 * body's CM, inertial), at the kinematics `bodies`; `extra`: 6 per ODE body
 * about its CM, or NULL. Joint springs and dampers are added here.
 * 0 or HD_ENUMERIC (with ODE's message, if it gave one, in err). */
int hd_ode_world_step(hd_ode_world *w, const hd_body_state *bodies, const double *wrench,
                      const double *extra, double dt, char *err, size_t errlen);

#endif
