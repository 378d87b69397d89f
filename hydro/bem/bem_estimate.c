/* How long one frequency of a BEM solver will take, measured on this machine
 * before the run (hd_bem.h): a sample of the wave-term panel integrals the
 * assembly evaluates, and one LU of a smaller complex system, scaled to the
 * solver's sizes. */
#include <hydrode/hd_bem.h>

#include "hydro/bem/bem_solver.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>


double hd_bem_solver_estimate(const hd_bem_solver *s, int nhead) {
  if (!s || s->nr < 1) return NAN;
  int nu = s->nr, ng = s->ng, nc = 6 * s->nbody + (nhead > 0 ? nhead : 0);
  /* The assembly: nu x nu x ng panel integrals; time every column for a
   * spread of rows (about 32), at the frequency 1 rad/s. */
  double K = 1.0 / s->def.g;
  int stride = nu > 32 ? nu / 32 : 1, rows = 0;
  volatile double sink = 0;
  {
    /* first use builds the Green function's tables: not part of a solve */
    double complex sw;
    bem_wave_panel(s, K, s->P[0].c, 0, &s->P[0], NULL, &sw, NULL);
    sink += creal(sw);
  }
  /* finite depth: the solve's per-frequency table, its build timed once */
  bem_depth_table dtab, *dt = NULL;
  double t0 = bem_now();
  if (isfinite(s->depth) && s->depth * K <= 1e3 && !bem_depth_table_for(s, K, &dtab)) dt = &dtab;
  double t_table = bem_now() - t0;
  t0 = bem_now();
  for (int i = 0; i < nu; i += stride, rows++) {
    const double *x = s->P[s->img[i * ng]].c;
    int xlid = i >= s->nrw;
    for (int j = 0; j < nu; j++)
      for (int r = 0; r < ng; r++) {
        double complex sw, dw = 0;
        bem_wave_panel(s, K, x, xlid, &s->P[s->img[j * ng + r]], dt, &sw, j < s->nrw ? &dw : NULL);
        sink += creal(sw) + creal(dw);
      }
  }
  double t_wave = (bem_now() - t0) * (double)nu / rows + t_table;
  if (dt) bem_depth_table_free(dt);
  /* The solves: ng LU of nu unknowns with nc right-hand sides; timed on at
   * most 400 unknowns and scaled by the cube. */
  int m = nu < 400 ? nu : 400;
  double complex *a = malloc(sizeof *a * (size_t)m * m), *b = malloc(sizeof *b * (size_t)m * nc);
  lapack_int *piv = malloc(sizeof *piv * m);
  double t_lu = 0;
  if (a && b && piv) {
    for (int i = 0; i < m; i++) {
      for (int j = 0; j < m; j++) a[(size_t)i * m + j] = (i == j ? 2 * M_PI : 0) + 1.0 / (1 + abs(i - j)) + I * 0.01;
      for (int k = 0; k < nc; k++) b[(size_t)i * nc + k] = 1;
    }
    /* the second of two runs: the first pays the BLAS's start-up */
    double dt = 0;
    for (int run = 0; run < 2; run++) {
      double complex *c = malloc(sizeof *c * (size_t)m * m);
      if (!c) break;
      for (size_t k = 0; k < (size_t)m * m; k++) c[k] = a[k];
      t0 = bem_now();
      LAPACKE_zgesv(LAPACK_ROW_MAJOR, m, nc, c, m, piv, b, nc);
      dt = bem_now() - t0;
      free(c);
    }
    double r = (double)nu / m;
    t_lu = dt * r * r * r * ng;
  }
  free(a);
  free(b);
  free(piv);
  (void)sink;
  return t_wave + t_lu;
}
