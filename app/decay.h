/* hydrode CLI — free-decay analysis: natural period, logarithmic decrement,
 * damping ratio and equivalent linear damping of one recorded channel.
 *
 * Pure analysis over arrays (no I/O, no allocation beyond what a call frees
 * before returning); `hydrode decay` (app/cmd_decay.c) reads the .out file.
 *
 * Method, for samples t[i], x[i] of a free decay:
 *  1. Equilibrium offset c: unless given, the time-weighted mean of x over the
 *     last two full cycles of the record (from the third-last to the last
 *     upward crossing of c; one cycle if only one is available). The crossings
 *     depend on c, so c starts as the mean of the whole record and the
 *     estimate is repeated until it settles. The mean of a decaying cycle is
 *     biased by about zeta times that cycle's amplitude, so records should run
 *     until the motion has largely died out -- or pass the offset explicitly.
 *  2. Peaks: one per complete positive lobe of x - c (the signal rises above
 *     c + h after having been below c - h, and falls below c - h again), the
 *     largest sample of the lobe, refined by the vertex of the parabola through
 *     it and its two neighbours. h = min_height_ratio times the largest
 *     excursion above c keeps sampling and solver noise in a decayed tail from
 *     being counted as cycles. A lobe cut off by the start or end of the
 *     record is not used.
 *  3. With N = min(peaks - 1, max_cycles) cycles and heights a_i = x_i - c:
 *        T     = mean of t_{i+1} - t_i                       (natural period)
 *        delta = mean of ln(a_i / a_{i+1})                   (seed paper eq. 35)
 *        zeta  = delta / sqrt(4 pi^2 + delta^2)              (eq. 36)
 *        c_eq  = 2 zeta sqrt(k m), when k and m are given    (eq. 37)
 *     T is the damped period T_d (peak to peak); for light damping it differs
 *     from 2 pi / omega_n by the factor 1 / sqrt(1 - zeta^2). */
#ifndef HYDRODE_APP_DECAY_H
#define HYDRODE_APP_DECAY_H

#include <stddef.h>

typedef struct app_decay_opts {
  int have_offset;          /* 1: use `offset` instead of estimating it */
  double offset;            /* equilibrium value, unit of x (used when have_offset) */
  int max_cycles;           /* use at most this many cycles from the first peak; 0 = all */
  double min_height_ratio;  /* noise guard h / max(x - c), dimensionless, [0, 1); default 1e-3 */
  double k;                 /* restoring stiffness, N/m or N m/rad; c_eq needs k > 0 and m > 0 */
  double m;                 /* mass or inertia incl. added mass, kg or kg m^2; 0 = no c_eq */
} app_decay_opts;

typedef struct app_decay_result {
  double offset;     /* equilibrium used, unit of x (estimated or given) */
  double period;     /* s, mean peak-to-peak period (damped period T_d) */
  double delta;      /* logarithmic decrement, dimensionless */
  double zeta;       /* damping ratio, dimensionless */
  double c_eq;       /* equivalent linear damping 2 zeta sqrt(k m), N s/m or N m s/rad; 0 unless has_c_eq */
  int has_c_eq;      /* 1 when k and m were given */
  int cycles;        /* cycles used (peaks used - 1) */
  int npeak;         /* complete peaks found in the record */
  double t_first;    /* s, time of the first peak used */
  double t_last;     /* s, time of the last peak used */
} app_decay_result;

/* Defaults: offset estimated, every cycle, noise guard 1e-3, no c_eq. */
app_decay_opts app_decay_default(void);

/* Analyses n samples (t strictly increasing, s; x in any unit). `o` may be
 * NULL for the defaults. Returns 0 and fills `r`; otherwise HD_EINVAL
 * (NULL pointers, n < 3, non-finite or unsorted samples, bad options, fewer
 * than 2 complete peaks) with a one-line message in `err` (may be NULL). */
int app_decay_analyse(const double *t, const double *x, int n, const app_decay_opts *o,
                      app_decay_result *r, char *err, size_t errlen);

#endif
