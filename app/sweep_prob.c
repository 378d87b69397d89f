/* Case probabilities of a sweep (see app_sweep_probabilities in sweep.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep.h"
#include "app/weibull.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Probability of the Weibull bin of each case of group g, split by weight
 * among the cases of the same speed. */
static int wind_group(const app_sweep *s, const app_sweep_group *g, double *p, char *err, size_t errlen) {
  int n = g->ncase, nv = 0;
  double *v = malloc((size_t)n * sizeof *v), *pb = malloc((size_t)n * sizeof *pb);
  double *wsum = calloc((size_t)n, sizeof *wsum);
  int rc = 0;
  if (!v || !pb || !wsum) {
    snprintf(err, errlen, "%s: out of memory", s->path);
    rc = -1;
  }
  for (int i = 0; !rc && i < n; i++) v[i] = s->cases[g->first + i].wind;
  if (!rc) qsort(v, (size_t)n, sizeof *v, cmp_double);
  for (int i = 0; !rc && i < n; i++)
    if (nv == 0 || v[i] != v[nv - 1]) v[nv++] = v[i];
  if (!rc && app_weibull_bins(s->weibull_k, s->weibull_c, v, nv, g->wind_lo, g->wind_hi, pb)) {
    snprintf(err, errlen, "%s:%d: group '%s': wind speeds %g .. %g make no bins (a single speed needs "
             "wind_bins.range)", s->path, g->line, g->name, v[0], v[nv - 1]);
    rc = -1;
  }
  /* bin of each case by bisection over the sorted distinct speeds */
  int *bin = rc ? NULL : malloc((size_t)n * sizeof *bin);
  if (!rc && !bin) rc = -1;
  for (int i = 0; !rc && i < n; i++) {
    const app_sweep_case *k = &s->cases[g->first + i];
    int lo = 0, hi = nv - 1;
    while (lo < hi) {
      int mid = (lo + hi) / 2;
      if (v[mid] < k->wind) lo = mid + 1;
      else hi = mid;
    }
    bin[i] = lo;
    wsum[lo] += k->weight;
  }
  for (int i = 0; !rc && i < n; i++) {
    const app_sweep_case *k = &s->cases[g->first + i];
    p[g->first + i] = wsum[bin[i]] > 0 ? g->fraction * pb[bin[i]] * k->weight / wsum[bin[i]] : 0.0;
  }
  free(bin);
  free(v);
  free(pb);
  free(wsum);
  return rc;
}

int app_sweep_probabilities(const app_sweep *s, double *p, char *err, size_t errlen) {
  for (int gi = 0; gi < s->ngroup; gi++) {
    const app_sweep_group *g = &s->group[gi];
    if (g->ncase == 0) continue;
    if (g->wind_bins) {
      if (!s->weibull) {
        snprintf(err, errlen, "%s:%d: group '%s' has wind bins but the sweep no lifetime.weibull", s->path,
                 g->line, g->name);
        return -1;
      }
      if (wind_group(s, g, p, err, errlen)) return -1;
      continue;
    }
    double wsum = 0;
    for (int i = 0; i < g->ncase; i++) wsum += s->cases[g->first + i].weight;
    for (int i = 0; i < g->ncase; i++)
      p[g->first + i] = wsum > 0 ? g->fraction * s->cases[g->first + i].weight / wsum : 0.0;
  }
  return 0;
}
