/* A small owner of one CVODE integrator (Adams-Moulton with Newton iteration
 * and a dense linear solver, so mildly stiff states are fine too) over a
 * caller's array, wrapped without copying. One SUNContext per integrator;
 * a sim has at most one. All memory is allocated at create. */
#ifndef HYDRODE_PLUGIN_CVODE_INTEGRATOR_H
#define HYDRODE_PLUGIN_CVODE_INTEGRATOR_H

#include <stddef.h>

/* Right-hand side: SUNDIALS' contract, 0 ok, >0 recoverable, <0 fatal. */
typedef int (*hd_rhs_fn)(double t, const double *y, double *ydot, void *user);

typedef struct hd_cvode hd_cvode;

/* y (n doubles) is the state array the integrator advances in place. */
hd_cvode *hd_cvode_create(int n, double *y, double t0, hd_rhs_fn f, void *user, double rtol,
                          double atol, char *err, size_t errlen);
void hd_cvode_destroy(hd_cvode *c);
/* Restart from the current content of y at time t0 (after a discontinuity). */
int hd_cvode_reinit(hd_cvode *c, double t0);
/* Integrate to exactly t1 (never past it); y holds the result. 0 or HD_ENUMERIC. */
int hd_cvode_advance(hd_cvode *c, double t1);

#endif
