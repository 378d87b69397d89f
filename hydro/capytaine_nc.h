/* Capytaine NetCDF (.nc) results into an hd_hydro_db. Engine-free.
 *
 * Capytaine's layout (FACTS.md B3, capytaine/io/xarray.py): dimensional SI
 * variables
 *   added_mass, radiation_damping      (omega, influenced_dof, radiating_dof)
 *   excitation_force, or diffraction_force + Froude_Krylov_force
 *                                      (complex, omega, wave_direction, influenced_dof)
 *   hydrostatic_stiffness              (influenced_dof, radiating_dof), optional
 * with coordinate variables omega (rad/s), wave_direction (rad, the direction
 * the waves travel to, as the database's headings), influenced_dof and
 * radiating_dof (strings, "Surge" .. "Yaw"), complex (["re", "im"]).
 * Every dimension is found BY NAME, never by position, so any order of the
 * dimensions is read; any other dimension (g, rho, water_depth,
 * forward_speed, wave_direction on radiation, ...) must have length 1
 * (Capytaine squeezes single values out, leaving scalar variables). The
 * frequency dimension is the one the `omega` variable is defined on
 * (`omega` by default; Capytaine may index by `period`, `freq`, ...).
 *
 * Conversions:
 *   - phases: Capytaine's x(t) = Re(X e^{-iwt}) is WAMIT's conjugate, so
 *     X_im = -Im(X_capytaine);
 *   - omega = 0 and omega = inf (both allowed by Capytaine) give A0 and Ainf;
 *     other omegas must be finite and > 0; excitation at 0 or inf is dropped;
 *     omegas and headings are sorted ascending (repeats are an error);
 *   - matrices: row = influenced_dof, column = radiating_dof;
 *   - DOFs: a name "Surge" .. "Yaw" (any case) is a DOF of body 0; a name
 *     "PREFIX__Surge" (Capytaine's joined bodies) belongs to the body PREFIX,
 *     bodies numbered in order of first appearance in radiating_dof. Every
 *     body must have all six rigid DOFs once; generalized modes are refused.
 *     The same names must appear (in any order) on influenced_dof.
 *   - rho, g: the coefficients are linear in rho (A, B) and rho g (X, C), so
 *     when the file has scalar `rho` / `g` variables they are rescaled to the
 *     rho and g asked for (as WEC-Sim does through its normalisation); when it
 *     has none they are taken as computed with the rho and g asked for. */
#ifndef HYDRODE_HYDRO_CAPYTAINE_NC_H
#define HYDRODE_HYDRO_CAPYTAINE_NC_H

#include <stddef.h>

#include "hydro/hydro_db.h"

/* Read Capytaine results from the NetCDF file at path into a new database
 * with db->rho = rho and db->g = g (both > 0) and ulen = 1. added_mass and
 * radiation_damping are required; excitation and hydrostatic_stiffness are
 * optional (nwx = nhead = 0, has_C = 0 without them). Returns NULL and writes
 * "PATH: variable: what" into err on failure (err may be NULL). Free with
 * hd_hydro_db_free. */
hd_hydro_db *hd_capytaine_read(const char *path, double rho, double g, char *err, size_t errlen);

#endif
