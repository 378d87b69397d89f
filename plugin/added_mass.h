/* hydrode (internal) — implicit added mass of the multibody (ODE) back-end
 * (plugin/added_mass.c, the method in its header comment). The blocks come
 * from the force modules' added_mass op, assembled by plugin/forces.c. */
#ifndef HYDRODE_PLUGIN_ADDED_MASS_H
#define HYDRODE_PLUGIN_ADDED_MASS_H

#include "plugin/forces.h"
#include "plugin/ode_world.h"

typedef struct hd_mb_added_mass hd_mb_added_mass;

/* One step's context: the world, the pose every trial step starts from
 * (placed before the call; HD_ODE_POSE per ODE body), the modules, the
 * committed time and kinematics and the wrench W (6 per model body at the
 * CMs) about to be applied. */
typedef struct hd_mb_step {
  hd_ode_world *w;
  const double *pose;
  hd_forces *forces;
  double t;
  const hd_body_state *bodies;
  const double *W;
  char *err;
  size_t errlen;
} hd_mb_step;

/* For the model bodies with has[b] != 0 (bodies the modules give added
 * mass). NULL when out of memory. */
hd_mb_added_mass *hd_mb_added_mass_create(const hd_model *m, const hd_ode_world *w, const int *has);
void hd_mb_added_mass_destroy(hd_mb_added_mass *am);

/* Doubles of its memory in the integrator's history, their names and
 * units, and their state at the start (no probe yet). */
int hd_mb_added_mass_history(const hd_mb_added_mass *am);
void hd_mb_added_mass_entry(const hd_mb_added_mass *am, int i, char *name, char *unit);
void hd_mb_added_mass_reset(const hd_mb_added_mass *am, double *hist);

/* The added-mass wrench per ODE body (the `extra` of hd_ode_world_step)
 * that makes this step equivalent to integrating with (M + A); each body's
 * share of it, at its CM, into added (6 per model body). Re-probes the
 * response when the configuration has moved (its memory in hist). NULL on
 * failure (message in st->err). The returned array belongs to am. */
const double *hd_mb_added_mass_apply(hd_mb_added_mass *am, const hd_mb_step *st, double *hist, double *added);

#endif
