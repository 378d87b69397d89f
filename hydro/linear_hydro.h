/* The linear hydrodynamic terms of the scene's per-body `hydro:` blocks as a
 * force module: restoring stiffness, linear and quadratic damping and a
 * constant force, all about each body's hydro reference point in the
 * inertial frame (OpenFAST HydroDyn's AddCLin / AddBLin / AddBQuad / AddF0).
 * The constant added mass is not a force here: the engine makes it implicit
 * (plugin/added_mass.c) through hd_linear_hydro_added_mass. */
#ifndef HYDRODE_HYDRO_LINEAR_HYDRO_H
#define HYDRODE_HYDRO_LINEAR_HYDRO_H

#include <hydrode/hd_force.h>

extern const hd_force_ops hd_linear_hydro_ops;

/* Displacement of hydro entry h's reference point: m and rad (roll, pitch, yaw). */
void hd_linear_hydro_displacement(const hd_model *m, int h, const hd_body_state *s, double xi[6]);

/* Added-mass matrix of hydro entry h transferred to its body's current CM
 * (6x6 row-major, inertial axes). */
void hd_linear_hydro_added_mass(const hd_model *m, int h, const hd_body_state *s, double A_cm[36]);

#endif
