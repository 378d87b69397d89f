/* Benchmark of the panel BEM solver (hydro/bem/bem_solver.c) on the ITI
 * barge preset: the solver's build (panels, symmetry, cached Rankine
 * integrals) and the time split of one frequency (wave-term assembly, LU,
 * whole solve) with radiation and two headings of excitation.
 *
 *   ./build/bench/bench_bem [panel_size_m ...]      (default 2 1)
 *
 * Wall-clock seconds (the LU runs in OpenBLAS, which may use both cores);
 * nothing is asserted (speed is measured, never tested). Options: the
 * environment variables BEM_NOSYM=1 and BEM_NOLID=1 switch symmetry and
 * the lid off, BEM_DEPTH=H solves in water H m deep (finite depth: the
 * per-frequency table's build is in the wave time). */
#include <hydrode/hd_bem.h>
#include <hydrode/hd_mesh.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "hydro/bem/bem_solver.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
  double sizes[8] = {2.0, 1.0};
  int ns = 2;
  if (argc > 1) {
    ns = 0;
    for (int k = 1; k < argc && ns < 8; k++) sizes[ns++] = atof(argv[k]);
  }
  for (int k = 0; k < ns; k++) {
    hd_barge_def d;
    hd_barge_preset("iti", &d);
    d.panel_size = sizes[k];
    char err[256];
    hd_mesh *m = hd_barge_mesh(&d, err, sizeof err);
    if (!m) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    hd_bem_def def = hd_bem_default();
    if (getenv("BEM_NOSYM")) def.symmetry = 0;
    if (getenv("BEM_NOLID")) def.lid = 0;
    if (getenv("BEM_DEPTH")) def.depth = atof(getenv("BEM_DEPTH"));
    double t0 = now();
    hd_bem_solver *s = NULL;
    if (hd_bem_solver_create(m, &def, &s, err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    double tc = now() - t0;
    hd_bem_info info;
    hd_bem_solver_info(s, 2, &info);
    printf("iti barge, %.2f m panels: %d wetted + %d lid panels, symmetry %d (%d systems of %d), "
           "shared %.1f MB, per solve %.1f MB\n",
           sizes[k], info.npanel, info.nlid, info.symmetry, info.nsystem, info.nunknown,
           info.bytes_shared / 1e6, info.bytes_per_solve / 1e6);
    printf("  create %.3f s%s%s\n", tc, getenv("BEM_DEPTH") ? ", depth (m) " : "",
           getenv("BEM_DEPTH") ? getenv("BEM_DEPTH") : "");
    const double w[3] = {0.3, 0.65, 1.05}, head[2] = {0.0, M_PI / 4};
    if (k == 0) { /* the Green function's tables are built at first use: not timed */
      double A[36];
      bem_solve_timed(s, w[0], 0, NULL, A, NULL, NULL, NULL, NULL, NULL, NULL, err, sizeof err);
    }
    for (int j = 0; j < 3; j++) {
      double A[36], B[36];
      double complex X[12];
      bem_timing tm;
      if (bem_solve_timed(s, w[j], 2, head, A, B, X, NULL, NULL, NULL, &tm, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      printf("  w %.2f: total %.3f s (wave %.3f, LU %.3f); A11 %.6e A33 %.6e B55 %.6e |X1| %.6e\n",
             w[j], tm.total, tm.wave, tm.lu, A[0], A[14], B[28], cabs(X[0]));
    }
    bem_timing tm;
    double A[36];
    if (!(def.depth > 0 && isfinite(def.depth))) { /* no limits in finite depth */
      bem_solve_timed(s, INFINITY, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, &tm, err, sizeof err);
      printf("  w inf: total %.3f s (odd image %.3f, LU %.3f)\n", tm.total, tm.rankine, tm.lu);
    }
    hd_bem_solver_free(s);
    hd_mesh_free(m);
  }
  return 0;
}
