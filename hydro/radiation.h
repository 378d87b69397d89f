/* Radiation forces of the Cummins equation,
 *   F_rad(t) = -A_inf nu_dot - int_0^t K(t - tau) nu(tau) dtau,
 * for a body with a BEM database. The A_inf part is the engine's implicit
 * added mass; this file gives the memory part, two ways:
 *   state space  - every DOF pair's K fitted by hydro/radiation_fit.c and
 *                  its states integrated with the sim (the default);
 *   convolution  - the direct sum over the stored velocity history with K
 *                  sampled at the sim's dt (the reference path).
 * nu is the velocity of the database reference point and the angular
 * velocity, inertial frame, as in the linear theory. */
#ifndef HYDRODE_HYDRO_RADIATION_H
#define HYDRODE_HYDRO_RADIATION_H

#include <hydrode/hd_force.h>
#include <stdio.h>

#include "hydro/hydro_db.h"
#include "hydro/radiation_fit.h"

typedef struct hd_radiation {
  hd_radiation_mode mode;
  int body;             /* the database body this model is for */
  double tmax;          /* s */
  /* state space */
  int npair;
  hd_ss_pair *pair;     /* pairs (force DOF i of this body, DOF j of database body jb)
                           with non-negligible K: the body's own and its coupling to others */
  int nstate;           /* sum of the pairs' orders */
  hd_ss_opts opts;
  /* convolution */
  double dt;            /* s, the sim's step */
  int nk;               /* samples of K: t = 0 .. (nk - 1) dt */
  int ndof;             /* the database's DOFs (6 x bodies) */
  double *K;            /* [nk][6][ndof]: this body's rows, every body's columns */
} hd_radiation;

/* Build the radiation model of body `body` of the database: the memory force
 * on it from the motion of every body of the database. For the state space,
 * `opts` may be NULL (defaults); pairs whose K never exceeds 1e-4 of the
 * largest diagonal K of the body are left out. NULL with a message on failure. */
hd_radiation *hd_radiation_build(const hd_hydro_db *db, int body, hd_radiation_mode mode,
                                 double tmax, double dt_sim, const hd_ss_opts *opts, char *err,
                                 size_t errlen);
void hd_radiation_free(hd_radiation *r);

/* The fit report: one line per pair (DOFs, order, errors of K and B, largest
 * pole real part, reflected poles). */
void hd_radiation_report(const hd_radiation *r, FILE *f);

/* Shared by the two modules (radiation_ss.c, radiation_conv.c): nu of hydro
 * entry hy (velocity of its reference point, angular velocity) with d = ref -
 * CM; adding a wrench given at the reference point to body b's CM; and the
 * index in list[n] of the hydro entry that is body `body` of database db. */
void hd_radiation_ref_velocity(const hd_linear_hydro *hy, const hd_body_state *s, double nu[6], double d[3]);
void hd_radiation_add_at_cm(double *wrench, int b, const double f[6], const double d[3]);
int hd_radiation_entry_of(const hd_model *m, const int *list, int n, const struct hd_hydro_db *db, int body);

/* Force modules over every hydro entry whose radiation mode matches. */
extern const hd_force_ops hd_radiation_ss_ops;
extern const hd_force_ops hd_radiation_conv_ops;

#endif
