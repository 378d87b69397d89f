/* Free-decay analysis; the method is described in app/decay.h. */
#include "app/decay.h"

#include <hydrode/hd_error.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define OFFSET_MAX_ITER 50

app_decay_opts app_decay_default(void) {
  app_decay_opts o = {0};
  o.have_offset = 0;
  o.offset = 0.0;
  o.max_cycles = 0;
  o.min_height_ratio = 1e-3;
  o.k = 0.0;
  o.m = 0.0;
  return o;
}

static int fail(char *err, size_t errlen, const char *fmt, ...) {
  if (err && errlen > 0) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
  }
  return HD_EINVAL;
}

/* Time-weighted (trapezoidal) mean of x over samples a..b, b > a. */
static double span_mean(const double *t, const double *x, int a, int b) {
  double s = 0.0;
  for (int i = a; i < b; i++)
    s += 0.5 * (x[i] + x[i + 1]) * (t[i + 1] - t[i]);
  return s / (t[b] - t[a]);
}

/* Indices of the last (up to) three upward crossings of level c: the first
 * sample at or above c after one below it. Returns how many were found. The
 * crossings are at sample resolution; the slice of a cycle this leaves out
 * or adds lies next to the level, so it barely moves the mean. */
static int last_upcrossings(const double *x, int n, double c, int idx[3]) {
  int k = 0;
  for (int i = 1; i < n; i++) {
    if (x[i - 1] < c && x[i] >= c) {
      if (k == 3) {
        idx[0] = idx[1];
        idx[1] = idx[2];
        k = 2;
      }
      idx[k++] = i;
    }
  }
  return k;
}

/* Mean of the last two full cycles (one if that is all there is), iterated
 * because the cycles are found as crossings of the level being estimated.
 * Returns the number of cycles averaged over (0: none found). */
static int estimate_offset(const double *t, const double *x, int n, double *c_out) {
  double lo = x[0], hi = x[0];
  for (int i = 1; i < n; i++) {
    lo = x[i] < lo ? x[i] : lo;
    hi = x[i] > hi ? x[i] : hi;
  }
  double c = span_mean(t, x, 0, n - 1);
  int ncyc = 0;
  for (int it = 0; it < OFFSET_MAX_ITER; it++) {
    int idx[3];
    int k = last_upcrossings(x, n, c, idx);
    if (k < 2)
      break;
    ncyc = k - 1;
    double c_new = span_mean(t, x, idx[0], idx[k - 1]);
    int settled = fabs(c_new - c) <= 1e-13 * (hi - lo);
    c = c_new;
    if (settled)
      break;
  }
  *c_out = c;
  return ncyc;
}

/* Vertex of the parabola through three samples around a discrete maximum
 * (uneven spacing allowed); falls back to the middle sample when the three
 * points are not strictly concave. */
static void refine_peak(const double *t, const double *x, int i, double *tp, double *xp) {
  double h1 = t[i] - t[i - 1], h2 = t[i + 1] - t[i];
  double d1 = (x[i] - x[i - 1]) / h1, d2 = (x[i + 1] - x[i]) / h2;
  double a = (d2 - d1) / (h1 + h2); /* half the second derivative */
  *tp = t[i];
  *xp = x[i];
  if (!(a < 0.0))
    return;
  /* x(s) = x[i] + b s + a s^2 about t[i]; b from the two secant slopes. */
  double b = d1 + a * h1;
  double s = -b / (2.0 * a);
  if (s < -h1 || s > h2)
    return; /* not a maximum between the neighbours: keep the sample */
  *tp = t[i] + s;
  *xp = x[i] + b * s + a * s * s;
}

int app_decay_analyse(const double *t, const double *x, int n, const app_decay_opts *o,
                      app_decay_result *r, char *err, size_t errlen) {
  if (err && errlen > 0)
    err[0] = '\0';
  if (!t || !x || !r)
    return fail(err, errlen, "decay analysis: NULL argument");
  app_decay_opts def = app_decay_default();
  if (!o)
    o = &def;
  if (n < 3)
    return fail(err, errlen, "too few cycles: %d samples", n);
  if (!(o->min_height_ratio >= 0.0 && o->min_height_ratio < 1.0))
    return fail(err, errlen, "noise guard must be in [0, 1), got %g", o->min_height_ratio);
  if (o->max_cycles < 0)
    return fail(err, errlen, "cycle cap must be >= 0, got %d", o->max_cycles);
  if (!(o->k >= 0.0 && isfinite(o->k)) || !(o->m >= 0.0 && isfinite(o->m)))
    return fail(err, errlen, "k and m must be finite and >= 0, got k = %g, m = %g", o->k, o->m);
  if (o->have_offset && !isfinite(o->offset))
    return fail(err, errlen, "offset must be finite, got %g", o->offset);
  for (int i = 0; i < n; i++) {
    if (!isfinite(t[i]) || !isfinite(x[i]))
      return fail(err, errlen, "non-finite sample at t = %g", t[i]);
    if (i > 0 && !(t[i] > t[i - 1]))
      return fail(err, errlen, "time not increasing at t = %g", t[i]);
  }

  double c = o->offset;
  if (!o->have_offset && estimate_offset(t, x, n, &c) == 0)
    return fail(err, errlen,
                "too few cycles: no full cycle to estimate the equilibrium from");

  double top = 0.0;
  for (int i = 0; i < n; i++)
    top = x[i] - c > top ? x[i] - c : top;
  double h = o->min_height_ratio * top;

  /* Lobe state machine: armed once below c - h; inside a lobe once above
   * c + h; the lobe completes when the signal drops below c - h again. */
  int armed = 0, inside = 0, imax = -1, npeak = 0, cycles = 0;
  double t_prev = 0.0, a_prev = 0.0, t_first = 0.0, sum_period = 0.0, sum_log = 0.0;
  for (int i = 0; i < n; i++) {
    double y = x[i] - c;
    if (inside && y < -h) {
      double tp, xp;
      refine_peak(t, x, imax, &tp, &xp);
      double a = xp - c;
      if (npeak == 0) {
        t_first = t_prev = tp;
        a_prev = a;
      } else if (o->max_cycles == 0 || cycles < o->max_cycles) {
        sum_period += tp - t_prev;
        sum_log += log(a_prev / a);
        cycles++;
        t_prev = tp;
        a_prev = a;
      }
      npeak++;
      inside = 0;
      imax = -1;
    }
    if (y < -h) {
      armed = 1;
    } else if (armed) {
      if (imax < 0 || x[i] > x[imax])
        imax = i;
      if (y > h) {
        inside = 1;
        armed = 0;
      }
    } else if (inside && x[i] > x[imax]) {
      imax = i;
    }
  }
  if (cycles < 1)
    return fail(err, errlen, "too few cycles: found %d complete peak%s above the equilibrium %g, need 2",
                npeak, npeak == 1 ? "" : "s", c);

  r->offset = c;
  r->cycles = cycles;
  r->npeak = npeak;
  r->period = sum_period / cycles;
  r->delta = sum_log / cycles;
  r->zeta = r->delta / sqrt(4.0 * M_PI * M_PI + r->delta * r->delta);
  r->has_c_eq = o->k > 0.0 && o->m > 0.0;
  r->c_eq = r->has_c_eq ? 2.0 * r->zeta * sqrt(o->k * o->m) : 0.0;
  r->t_first = t_first;
  r->t_last = t_prev;
  return 0;
}
