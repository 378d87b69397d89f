/* Damage-equivalent loads (see fatigue.h). */
#include "app/fatigue.h"

#include <math.h>
#include <stdlib.h>

/* ( sum_i w_i s_i^m / total )^(1/m) over values s and weights w read every
 * `stride` doubles, with the largest s factored out of the power. */
static double equivalent(const double *s, const double *w, int stride, int n, double m,
                         double total) {
  if (!(m > 0.0) || !(total > 0.0)) return NAN;
  double big = 0.0;
  for (int i = 0; i < n; i++)
    if (w[i * stride] > 0.0) big = fmax(big, fabs(s[i * stride]));
  if (big == 0.0) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < n; i++)
    if (w[i * stride] > 0.0) sum += w[i * stride] * pow(fabs(s[i * stride]) / big, m);
  return big * pow(sum / total, 1.0 / m);
}

double app_fatigue_del(const app_cycle *cycle, int n, double m, double neq) {
  if (n <= 0) return (m > 0.0 && neq > 0.0) ? 0.0 : NAN;
  /* app_cycle is three doubles: range, mean, count. */
  return equivalent(&cycle[0].range, &cycle[0].count, (int)(sizeof *cycle / sizeof(double)), n, m,
                    neq);
}

double app_fatigue_del_lifetime(const double *del, const double *neq, const double *w, int n,
                                double m, double neq_life) {
  if (n <= 0) return (m > 0.0 && neq_life > 0.0) ? 0.0 : NAN;
  /* The damage weight of case c is w_c N_c: the count its DEL refers to. */
  double *weight = malloc((size_t)n * sizeof *weight);
  if (!weight) return NAN;
  for (int c = 0; c < n; c++) weight[c] = w[c] > 0.0 ? w[c] * neq[c] : 0.0;
  double v = equivalent(del, weight, 1, n, m, neq_life);
  free(weight);
  return v;
}
