/* Weibull wind-speed bins (see weibull.h). */
#include "app/weibull.h"

#include <math.h>

double app_weibull_scale(double k, double mean) {
  if (!(k > 0.0) || !(mean > 0.0)) return NAN;
  return mean / tgamma(1.0 + 1.0 / k);
}

double app_weibull_cdf(double k, double c, double v) {
  if (!(v > 0.0)) return 0.0;
  /* -expm1 keeps the small probabilities of low speeds accurate. */
  return -expm1(-pow(v / c, k));
}

int app_weibull_bins(double k, double c, const double *v, int n, double lo, double hi, double *p) {
  if (n < 1 || !(k > 0.0) || !(c > 0.0)) return -1;
  for (int i = 1; i < n; i++)
    if (!(v[i] > v[i - 1])) return -1;
  if (n == 1 && (isnan(lo) || isnan(hi))) return -1;
  if (isnan(lo)) lo = v[0] - 0.5 * (v[1] - v[0]);
  if (isnan(hi)) hi = v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]);
  if (lo < 0.0) lo = 0.0;
  if (!(lo <= v[0]) || !(hi >= v[n - 1])) return -1;
  for (int i = 0; i < n; i++) {
    double a = i == 0 ? lo : 0.5 * (v[i - 1] + v[i]);
    double b = i == n - 1 ? hi : 0.5 * (v[i] + v[i + 1]);
    p[i] = app_weibull_cdf(k, c, b) - app_weibull_cdf(k, c, a);
  }
  return 0;
}
