/* Benchmark of the linearisation (plugin/linearize.c): the reference
 * operating scene (tests/scenes/iti_barge_wamit_operating.yaml: the ITI
 * barge's WAMIT database read in place, 85 state-space radiation states, 8
 * catenaries, the NREL 5-MW) in steady 16 m/s wind and still water, with
 * the seed paper's Cp rotor or, given OpenFAST's AeroDyn files, the
 * blade-element rotor. Times the scene's load and build, the static
 * equilibrium, the closed-loop trim and the linearisation (open loop, closed
 * loop, 1 and 12 azimuths), on one thread.
 *
 *   ./build/bench/bench_linearize [REFERENCE_DIR]
 *
 * REFERENCE_DIR: shared/reference/openfast-5mw-itibarge (default: beside the
 * source tree). Nothing is asserted. */
#include <hydrode/hydrode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void openblas_set_num_threads(int num_threads);

static int run(const char *ref, int bem) {
  char scene[1200], sets[8][1200];
  snprintf(scene, sizeof scene, "%s/tests/scenes/iti_barge_wamit_operating.yaml", HD_SOURCE_DIR);
  int n = 0;
  snprintf(sets[n++], sizeof sets[0], "wind={type: steady, speed: 16, reference_height: 90}");
  snprintf(sets[n++], sizeof sets[0], "waves={type: none}");
  if (bem) {
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.model=bem");
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.aerodyn=%s/aerodyn/NRELOffshrBsline5MW_ITIBarge4_AeroDyn.dat", ref);
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.airfoil_dir=%s/airfoils", ref);
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.blade=%s/aerodyn/NRELOffshrBsline5MW_AeroDyn_blade.dat", ref);
  }
  const char *p[8];
  for (int i = 0; i < n; i++) p[i] = sets[i];
  char err[2048];
  double t0 = now();
  hd_model *m = hd_model_load(scene, p, n, err, sizeof err);
  hd_sim *s = m ? hd_sim_create(m, err, sizeof err) : NULL;
  if (!s) {
    fprintf(stderr, "bench_linearize: %s\n", err);
    hd_model_free(m);
    return 1;
  }
  double t1 = now();
  hd_equilibrium_info ei;
  hd_trim_info ti;
  if (hd_sim_equilibrium(s, &ei) || hd_sim_trim(s, 1, &ti)) {
    fprintf(stderr, "bench_linearize: %s\n", hd_sim_last_error(s));
    return 1;
  }
  double t2 = now();
  printf("%s rotor: load + build %.3f s, equilibrium + trim %.3f s (trim: pitch %.3f deg)\n",
         bem ? "blade-element" : "seed Cp", t1 - t0, t2 - t1, ti.pitch * 57.29577951308232);
  static const struct {
    int closed, azimuths;
  } cases[] = {{0, 1}, {1, 1}, {1, 12}};
  for (int c = 0; c < 3; c++) {
    hd_lin_opts o = hd_lin_default();
    o.closed_loop = cases[c].closed;
    o.azimuths = cases[c].azimuths;
    double best = 1e30;
    hd_linear *l = NULL;
    for (int rep = 0; rep < 5; rep++) {
      hd_linear_free(l);
      double a = now();
      l = hd_sim_linearize(s, &o, err, sizeof err);
      if (!l) {
        fprintf(stderr, "bench_linearize: %s\n", err);
        return 1;
      }
      best = now() - a < best ? now() - a : best;
    }
    printf("  %-11s %2d azimuth%s: %3d states, %d inputs, %2d outputs: %8.4f s (best of 5; fd error %.2g)\n",
           o.closed_loop ? "closed loop" : "open loop", o.azimuths, o.azimuths == 1 ? " " : "s", l->nx, l->nu, l->ny,
           best, l->fd_error);
    hd_linear_free(l);
  }
  hd_sim_destroy(s);
  hd_model_free(m);
  return 0;
}

int main(int argc, char **argv) {
  openblas_set_num_threads(1);
  char ref[1024];
  snprintf(ref, sizeof ref, "%s", argc > 1 ? argv[1] : HD_SOURCE_DIR "/../shared/reference/openfast-5mw-itibarge");
  int rc = run(ref, 0);
  char probe[1100];
  snprintf(probe, sizeof probe, "%s/airfoils", ref);
  FILE *f = fopen(probe, "r");
  if (f) {
    fclose(f);
    rc = rc || run(ref, 1);
  } else
    printf("(no %s: the blade-element rotor is not timed)\n", probe);
  return rc;
}
