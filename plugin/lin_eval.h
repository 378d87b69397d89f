/* hydrode (internal) — the state derivative of a sim as a function of a
 * small vector of deviations, for linearisation and trim: on a copy of the
 * sim, through the single-body back-end's equations (integrator.h, eval)
 * and the force modules' linearisation view (hd_force.h, lin_state and
 * lin_eval). Linear states, in order: per rigid body dr (3), rotation
 * vector (3), v (3), w (3); per spinning body [angle], rate; the modules'
 * continuous states; the modules' linear states. */
#ifndef HYDRODE_PLUGIN_LIN_EVAL_H
#define HYDRODE_PLUGIN_LIN_EVAL_H

#include <hydrode/hd_linear.h>

#include "plugin/sim_internal.h"

typedef struct hd_lin_eval {
  hd_sim *c;                 /* the copy everything is evaluated on */
  void *sb;                  /* its single-body back-end */
  hd_integrator_layout lay;
  hd_integrator_env env;
  char msg[512];
  double t;                  /* s, the operating point's time */
  int closed_loop, with_azimuth;
  int nyb;                   /* block + the modules' x */
  double *y0, *y, *ydot, hist[1];
  hd_body_state *bodies0, *bodies;
  double *acc, *added, *applied;
  int *lin_off, *lin_n;      /* per module: its linear states */
  int nz;
  double *z0, *z, *zdot, *ulaw;
  /* The linear state vector. */
  int nx;
  int o_spin, o_x, o_z;      /* offsets of the spin, module-state and linear-state parts */
  char (*x_name)[HD_NAME_MAX], (*x_unit)[16];
  double *x_op;
  /* Inputs (the sim's named inputs) and outputs (channels). */
  int nu;
  int *u_first, *u_count;
  char (*u_name)[HD_NAME_MAX], (*u_unit)[16];
  double *u_op;
  double *u_block0;          /* the copy's inputs block at the operating point */
  int ny;
  int *y_ch;
} hd_lin_eval;

/* Set up on a copy of sim (which is not changed): the inputs and outputs
 * named (NULL: none). NULL with a message in err. */
hd_lin_eval *hd_lin_eval_create(const hd_sim *sim, int closed_loop, int with_azimuth, const char *const *inputs,
                                int ninput, const char *const *outputs, int noutput, char *err, size_t errlen);
void hd_lin_eval_free(hd_lin_eval *e);

/* The derivative xdot (nx) at deviations dx (nx) and du (nu) from the
 * operating point, and the outputs y (ny, may be NULL). 0 or HD_E... with
 * e->msg. */
int hd_lin_eval_at(hd_lin_eval *e, const double *dx, const double *du, double *xdot, double *y);

/* The kinematics of every body at deviations dx (after hd_lin_eval_at, or
 * computed here), and the inputs block of the copy with du applied: what a
 * trim writes back into its sim. */
void hd_lin_eval_bodies(hd_lin_eval *e, const double *dx, hd_body_state *out);

/* The finite-difference step of linear state or input i (relative step h). */
double hd_lin_eval_xstep(const hd_lin_eval *e, int i, double h);
double hd_lin_eval_ustep(const hd_lin_eval *e, int i, double h);

#endif
