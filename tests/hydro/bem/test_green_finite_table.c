/* The tabulated finite-depth Green function (hydro/bem/green_finite_table.c)
 * against the direct evaluation (hydro/bem/green_finite.c): its integral
 * form below R = h/2 and its eigenfunction series above (a different
 * representation of the same function), for water from shallow (K h 0.05)
 * to nearly deep (K h 300), points from the free surface to the deepest
 * point the table covers, R from 0 to its end. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hydro/bem/bem_internal.h"

static double urand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((*s >> 8) & 0xffffff) / 16777216.0;
}

static void test_table_vs_direct(void **st) {
  (void)st;
  struct {
    double K, h, Rmax, zmin;
  } cases[] = {
      {0.005, 10, 57, -4},    /* K h 0.05: shallow, R up to 5.7 h */
      {0.05, 15, 57, -4},     /* the barge at 15 m, T about 9 s */
      {0.2, 15, 57, -4},      /* K h 3 */
      {0.4, 150, 57, -4},     /* K h 60 */
      {0.1, 30, 20, -25},     /* a deep draft in shallow water */
      {2.0, 150, 12, -120},   /* K h 300, a spar */
      {1.0, 1.001, 2, -0.5},  /* OpenFLASH's cylinder (k0 = 1 1/m) */
  };
  unsigned seed = 7;
  double worst = 0;
  for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
    bem_depth_table t;
    double K = cases[c].K, h = cases[c].h, zmin = cases[c].zmin;
    assert_int_equal(bem_depth_table_build(&t, K, h, cases[c].Rmax, zmin), 0);
    double e = 0, scale = 0;
    for (int n = 0; n < 4000; n++) {
      double R = n < 200 ? (n / 10) * cases[c].Rmax / 19 : urand(&seed) * cases[c].Rmax;
      double th = 2 * M_PI * urand(&seed);
      double z = n % 7 == 0 ? 0 : zmin * urand(&seed), zeta = n % 11 == 0 ? 0 : zmin * urand(&seed);
      if (n % 13 == 0) zeta = zmin;
      double x[3] = {R * cos(th), R * sin(th), z}, xi[3] = {0, 0, zeta};
      if (R < 1e-3 * h && fabs(z - zeta) < 1e-3 * h && z + zeta > -1e-3 * h) continue; /* the log singularity */
      double complex g1, g2, d1[3], d2[3], t1, t2;
      bem_green_wave_depth_tab(&t, x, xi, &g1, d1, &t1);
      hd_bem_green_wave_depth_ex(K, h, x, xi, &g2, d2, &t2, 1);
      /* Relative to K and K^2, the size of the wave part (1/h, 1/h^2 in shallow water). */
      double s0 = fmax(K, 1 / h), s1 = s0 * s0;
      double ei = cabs(g1 - g2) / s0;
      for (int k = 0; k < 3; k++) ei = fmax(ei, cabs(d1[k] - d2[k]) / s1);
      ei = fmax(ei, cabs(t1 - t2) / s1);
      e = fmax(e, ei);
      scale = fmax(scale, cabs(g2) / s0);
    }
    printf("  K %5.3f h %6.3f (K h %6.2f, R <= %g m, z >= %g m): %d x %d + %d nodes, largest "
           "error %.1e (of K, K^2)\n", K, h, K * h, cases[c].Rmax, zmin, t.nR + 1, t.ns + 1, t.nd + 1, e);
    worst = fmax(worst, e);
    bem_depth_table_free(&t);
  }
  printf("  worst %.1e\n", worst);
  assert_true(worst < 2e-7);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_table_vs_direct)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
