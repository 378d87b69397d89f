/* Benchmark of the infinite-depth Green function's wave part: the accurate
 * hd_bem_green_wave (green_deep.c: Struve series and Gauss quadrature per
 * call) against the tabulated hd_bem_green_wave_fast (green_table.c), in ns
 * per call with the gradient, over the point pairs a BEM solve meets.
 *
 *   ./build/bench/bench_green [stride]
 *
 * The points are the collocation points (panel centroids) of the `iti` barge
 * preset's wetted panels at 2 m (40 x 40 m, 4 m draft, moonpool capped
 * 0.01 m below the surface), visited as the solver does: every stride-th
 * (default 8) field point against all source points, at 40 wave numbers K
 * log-spaced over 0.004 ... 1.6 1/m (T 50 s ... 1.6 s); the accurate version
 * on every fourth of those field points. Times are the thread's CPU time,
 * best of 5 alternating repeats; the first call's table build is timed
 * separately. Nothing here is asserted (speed is measured, never tested). */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE
#endif
#include <hydrode/hd_mesh.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "hydro/bem/bem_internal.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef void (*green_fn)(double K, const double x[3], const double xi[3], double complex *gw,
                         double complex grad[3]);

#define NK 40

/* ns per call, in the solver's order: for each K, each field point of the
 * subset (every stride-th panel) against every source panel; sink keeps the
 * results alive. */
static double time_calls(green_fn f, const double *pts, int np, int stride, const double *K,
                         double complex *sink) {
  double complex acc = 0;
  long calls = 0;
  double t0 = now();
  for (int k = 0; k < NK; k++)
    for (int p = 0; p < np; p += stride)
      for (int q = 0; q < np; q++) {
        double complex gw, g[3];
        f(K[k], pts + 3 * p, pts + 3 * q, &gw, g);
        acc += gw + g[0] + g[2];
        calls++;
      }
  *sink += acc;
  return (now() - t0) / calls * 1e9;
}

int main(int argc, char **argv) {
  int stride = argc > 1 ? atoi(argv[1]) : 8;
  if (stride < 1) stride = 8;
  hd_barge_def d;
  hd_barge_preset("iti", &d);
  d.panel_size = 2.0;
  char err[256];
  hd_mesh *m = hd_barge_mesh(&d, err, sizeof err);
  if (!m) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  double *pts = malloc(3 * sizeof(double) * m->npanel);
  int np = 0;
  for (int p = 0; p < m->npanel; p++) {
    double nrm[3], area, c[3];
    hd_mesh_panel_geometry(m, p, nrm, &area, c);
    if (c[2] < 0) {
      for (int k = 0; k < 3; k++) pts[3 * np + k] = c[k];
      np++;
    }
  }
  double K[NK];
  for (int k = 0; k < NK; k++) K[k] = 0.004 * pow(1.6 / 0.004, k / (NK - 1.0));

  double complex sink = 0, gw;
  double t0 = now();
  hd_bem_green_wave_fast(K[0], pts, pts + 3, &gw, NULL); /* builds the tables */
  double tbuild = now() - t0;
  sink += gw;
  /* alternate the two, best of 5 each (the machine is shared) */
  double t_old = 1e30, t_new = 1e30;
  for (int rep = 0; rep < 5; rep++) {
    double a = time_calls(hd_bem_green_wave, pts, np, 4 * stride, K, &sink);
    double b = time_calls(hd_bem_green_wave_fast, pts, np, stride, K, &sink);
    if (a < t_old) t_old = a;
    if (b < t_new) t_new = b;
  }
  printf("iti barge at 2 m: %d wetted panels; %d K from %.3g to %.3g 1/m\n", np, NK, K[0],
         K[NK - 1]);
  printf("table build (first call)      %8.1f ms\n", 1e3 * tbuild);
  printf("hd_bem_green_wave (accurate)  %8.1f ns/call  (every %dth field point)\n", t_old,
         4 * stride);
  printf("hd_bem_green_wave_fast        %8.1f ns/call  (every %dth field point)\n", t_new, stride);
  printf("speed-up                      %8.1f x\n", t_old / t_new);
  printf("(checksum %g)\n", creal(sink) + cimag(sink));
  free(pts);
  hd_mesh_free(m);
  return 0;
}
