/* Radiation impulse response from a database's damping:
 *   K_ij(t) = (2/pi) int_0^inf B_ij(w) cos(w t) dw.
 * B is taken piecewise linear between the database frequencies, with
 * B(0) = 0, and each segment is integrated exactly (no aliasing however
 * large t is). Tail: B is cut off at the highest database frequency
 * (truncation); a database whose B has not decayed there shows it as a
 * ripple of period 2 pi / w_max in K, visible in the fit report. */
#ifndef HYDRODE_HYDRO_RADIATION_IRF_H
#define HYDRODE_HYDRO_RADIATION_IRF_H

#include "hydro/hydro_db.h"

/* K_ij at one time for damping samples Bij[nw] at w[nw] (ascending, > 0). */
double hd_irf_value(const double *w, const double *Bij, int nw, int stride, double t);

/* How much of B_ij's area, int_0^inf |B_ij| dw, lies beyond the table's last
 * frequency w_max (the part the truncated kernel misses): the table by the
 * trapezoid, the tail as |B(w_max)| (w_max / w)^p with p the log-log slope
 * of |B| over the table's top fifth (at least 3 frequencies, B of one sign).
 * Returns the fraction in [0, 1), or NAN when that does not decay (p <= 1)
 * or B is 0 there; *p (may be NULL) gets the slope. */
double hd_irf_tail_fraction(const double *w, const double *Bij, int nw, int stride, double *p);

/* K for every DOF pair at t_k = k dt, k = 0 .. nt-1: K[(k ndof + i) ndof + j].
 * Returns a malloc'd array or NULL. */
double *hd_irf_compute(const hd_hydro_db *db, double dt, int nt);

/* Infinite-frequency added mass from A(w) and K(t) by Ogilvie's relation,
 *   A_inf = A(w) + (1/w) int_0^inf K(t) sin(w t) dt,
 * evaluated at every database frequency w with w tmax >= 2 pi, and the
 * median taken (the relation holds at every w; the median ignores the
 * frequencies spoiled by irregular-frequency spikes, which a BEM database
 * without lid removal has). out: ndof x ndof row-major. */
void hd_irf_ainf_ogilvie(const hd_hydro_db *db, double tmax, double *out);

#endif
