/* Running moments and extremes (see stats.h). */
#include "app/stats.h"

#include <math.h>

void app_stats_init(app_stats *s) {
  s->n = 0;
  s->mean = s->m2 = s->m3 = s->m4 = 0.0;
  s->min = s->max = s->tmin = s->tmax = NAN;
}

/* Terriberry's update of the central sums for one more sample: the order
 * (m4, then m3, then m2) matters, each uses the previous values of the
 * lower ones. */
void app_stats_push(app_stats *s, double t, double x) {
  double n1 = (double)s->n;
  s->n++;
  double n = (double)s->n;
  double delta = x - s->mean;
  double dn = delta / n, dn2 = dn * dn;
  double term1 = delta * dn * n1;
  s->mean += dn;
  s->m4 += term1 * dn2 * (n * n - 3.0 * n + 3.0) + 6.0 * dn2 * s->m2 - 4.0 * dn * s->m3;
  s->m3 += term1 * dn * (n - 2.0) - 3.0 * dn * s->m2;
  s->m2 += term1;
  /* Strict comparisons keep the first time an extreme is reached. */
  if (s->n == 1 || x < s->min) {
    s->min = x;
    s->tmin = t;
  }
  if (s->n == 1 || x > s->max) {
    s->max = x;
    s->tmax = t;
  }
}

app_stats_result app_stats_get(const app_stats *s) {
  app_stats_result r = {0, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
  if (s->n <= 0) return r;
  double n = (double)s->n;
  r.n = s->n;
  r.mean = s->mean;
  r.std = sqrt(s->m2 / n);
  r.min = s->min;
  r.max = s->max;
  r.tmin = s->tmin;
  r.tmax = s->tmax;
  if (s->m2 > 0.0) {
    r.skewness = sqrt(n) * s->m3 / pow(s->m2, 1.5);
    r.kurtosis = n * s->m4 / (s->m2 * s->m2);
  }
  return r;
}
