/* hydrode CLI — the Weibull distribution of the hub-height wind speed and
 * the probability of wind-speed bins, for lifetime loads and annual energy.
 *
 *   F(v) = 1 - exp(-(v / c)^k),   mean = c Gamma(1 + 1/k)
 *
 * (k = 2 is the Rayleigh distribution of IEC 61400-1, whose classes give
 * the mean.) A sweep's wind speeds v_1 < ... < v_n stand for bins whose
 * edges lie halfway between neighbours; the outer edges are given, or lie
 * half a step beyond the end speeds (MLife's and pCrunch's centred bins).
 * P_i = F(hi_i) - F(lo_i). Engine-free. */
#ifndef HYDRODE_APP_WEIBULL_H
#define HYDRODE_APP_WEIBULL_H

/* Scale c (m/s) of the Weibull distribution with shape k > 0 and the given
 * mean (m/s); NaN for bad input. */
double app_weibull_scale(double k, double mean);

/* F(v) for shape k and scale c; 0 for v <= 0. */
double app_weibull_cdf(double k, double c, double v);

/* Probability p[i] of the bin around each of the n strictly increasing
 * speeds v[i]. lo, hi: the outer edges, or NaN for half a step beyond the
 * end speeds (a lower edge below 0 is 0). Returns 0, or -1 when the speeds
 * do not increase, n < 1, a single speed has no given edges, or an outer
 * edge does not enclose its speed. */
int app_weibull_bins(double k, double c, const double *v, int n, double lo, double hi, double *p);

#endif
