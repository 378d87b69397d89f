/* hydrode CLI — damage-equivalent loads (DEL) from rainflow cycles, and
 * their combination over a lifetime, as MLife, pCrunch and fatpack define
 * them (Palmgren-Miner linear damage, a Wohler (S-N) curve N(S) ~ S^-m
 * through the origin, no mean-stress correction):
 *
 *   DEL = ( sum_i n_i S_i^m / N_eq )^(1/m)
 *
 * with S_i the cycle ranges, n_i their counts (1 or 1/2) and N_eq the
 * equivalent cycle count (pCrunch's default: the record length in seconds,
 * i.e. 1 Hz). Over a lifetime in which case c (window T_c, equivalent count
 * N_c, probability p_c) occurs w_c = p_c T_life / T_c times,
 *
 *   DEL_life = ( sum_c w_c N_c DEL_c^m / N_life )^(1/m),
 *
 * i.e. the damages n S^m add up, only their reference count changes. Both
 * factor out the largest range before the power, so exponents like 10 or
 * 12 on loads of 1e7 N stay far from overflow. Engine-free. */
#ifndef HYDRODE_APP_FATIGUE_H
#define HYDRODE_APP_FATIGUE_H

#include "app/rainflow.h"

/* DEL of n cycles for Wohler exponent m > 0 over neq > 0 equivalent cycles
 * (unit of the ranges). 0 when there are no cycles; NaN for bad m or neq. */
double app_fatigue_del(const app_cycle *cycle, int n, double m, double neq);

/* Lifetime DEL from n cases: del[c] each case's DEL for the same m, neq[c]
 * its equivalent count, w[c] >= 0 how many times it occurs in the lifetime,
 * neq_life the lifetime's equivalent count. NaN for bad m or neq_life. */
double app_fatigue_del_lifetime(const double *del, const double *neq, const double *w, int n,
                                double m, double neq_life);

#endif
