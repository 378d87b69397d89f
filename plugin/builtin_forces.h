/* Force modules every sim has: gravity and the controller's external wrench. */
#ifndef HYDRODE_PLUGIN_BUILTIN_FORCES_H
#define HYDRODE_PLUGIN_BUILTIN_FORCES_H

#include <hydrode/hd_force.h>

/* Weight m g along -z at each body's CM. */
extern const hd_force_ops hd_gravity_ops;

/* The commanded external wrench (hd_sim_set_command_wrench). Its `user` at
 * create is the sim's command array: 6 doubles per body, force and moment
 * about the body frame origin, inertial frame. */
extern const hd_force_ops hd_command_ops;

#endif
