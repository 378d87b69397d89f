/* hydrode CLI — statistics of one channel over a run, accumulated sample by
 * sample (no storage of the series): mean, standard deviation, skewness,
 * kurtosis, and the extremes with their times.
 *
 * Definitions (the population moments pCrunch and MLife report, numpy's
 * std with ddof = 0), for the n samples x_i kept:
 *   mean     = sum x_i / n
 *   std      = sqrt(m2),  m_k = sum (x_i - mean)^k / n
 *   skewness = m3 / m2^1.5
 *   kurtosis = m4 / m2^2  (Pearson's: 3 for a Gaussian, 1.5 for a sine; not the excess)
 *   tmin, tmax: the first time the minimum (maximum) is reached.
 * Skewness and kurtosis of a constant signal (m2 = 0) are NaN.
 *
 * The central sums are updated one sample at a time (Terriberry's extension
 * of Welford's update), which keeps them accurate for a large mean and a
 * small spread (a mooring tension of 1e6 N varying by 1e3 N). Engine-free. */
#ifndef HYDRODE_APP_STATS_H
#define HYDRODE_APP_STATS_H

typedef struct app_stats {
  long n;                 /* samples so far */
  double mean;            /* running mean, unit of x */
  double m2, m3, m4;      /* running sums of (x - mean)^2, ^3, ^4 (not divided by n) */
  double min, max;        /* extremes, unit of x */
  double tmin, tmax;      /* s, first times of the extremes */
} app_stats;

typedef struct app_stats_result {
  long n;                 /* samples */
  double mean, std, min, max; /* unit of x */
  double skewness, kurtosis;  /* - */
  double tmin, tmax;      /* s */
} app_stats_result;

/* Empty accumulator. */
void app_stats_init(app_stats *s);

/* Add the sample x taken at time t (s). */
void app_stats_push(app_stats *s, double t, double x);

/* The statistics of the samples so far; every field NaN (n 0) when there are none. */
app_stats_result app_stats_get(const app_stats *s);

#endif
