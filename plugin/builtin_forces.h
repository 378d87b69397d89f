/* Force modules every sim has: gravity and the commanded external wrench. */
#ifndef HYDRODE_PLUGIN_BUILTIN_FORCES_H
#define HYDRODE_PLUGIN_BUILTIN_FORCES_H

#include <hydrode/hd_force.h>

/* Weight m g along -z at each body's CM. */
extern const hd_force_ops hd_gravity_ops;

/* The commanded external wrench: inputs <body>.Fx, .Fy, .Fz (N) and .Mx,
 * .My, .Mz (N m, about the body frame origin), inertial frame, 6 per body
 * in body order (hd_sim_set_command_wrench sets a body's six). */
extern const hd_force_ops hd_command_ops;

#endif
