/* Viscous drag on the velocity relative to the water (hydro.drag): at each
 * drag element's point, u_rel = water velocity (incident-wave particle
 * velocity, Wheeler-stretched, plus the uniform current) minus the point's
 * velocity; in the body's axes, F_i = 1/2 rho cd_i area_i |u_rel,i| u_rel,i,
 * applied at the point. This is OpenFAST's Morison drag on a member lumped
 * at one point, and what makes a moored barge feel the current. */
#ifndef HYDRODE_HYDRO_DRAG_H
#define HYDRODE_HYDRO_DRAG_H

#include <hydrode/hd_force.h>

extern const hd_force_ops hd_drag_ops;

#endif
