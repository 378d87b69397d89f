/* Benchmark of the core engine: real-time factor of the shipped ITI-barge
 * pitch decay (three bodies, linear hydro with a full added mass) in each
 * formulation, and the cost of the implicit added mass.
 *
 *   ./build/bench/bench_core [SCENE] [seconds]
 *
 * Reports simulated seconds per wall second (RTF) and ratios; nothing here is
 * asserted (speed is measured, never tested). */
#include <hydrode/hydrode.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double run(const char *scene, const char *const *ov, int nov, double seconds) {
  char err[512];
  hd_model *m = hd_model_load(scene, ov, nov, err, sizeof err);
  if (!m) {
    fprintf(stderr, "%s\n", err);
    exit(1);
  }
  hd_sim *s = hd_sim_create(m, err, sizeof err);
  if (!s) {
    fprintf(stderr, "%s\n", err);
    exit(1);
  }
  long steps = (long)(seconds / m->dt);
  double t0 = now();
  for (long k = 0; k < steps; k++)
    if (hd_sim_step(s)) {
      fprintf(stderr, "%s\n", hd_sim_last_error(s));
      exit(2);
    }
  double wall = now() - t0, rtf = steps * m->dt / wall;
  hd_sim_destroy(s);
  hd_model_free(m);
  return rtf;
}

int main(int argc, char **argv) {
  const char *scene = argc > 1 ? argv[1] : "scenes/iti_barge_pitch_decay.yaml";
  double seconds = argc > 2 ? atof(argv[2]) : 600;
  const char *mb[] = {"simulation.formulation=multibody"};
  const char *mc[] = {"simulation.formulation=multibody", "simulation.fixed_joints=constraint"};
  const char *sb[] = {"simulation.formulation=single-body"};
  const char *na[] = {"simulation.formulation=multibody", "bodies[0].hydro.added_mass=[0,0,0,0,0,0]",
                      "outputs.channels=[PtfmPitch]"};
  double r_mb = run(scene, mb, 1, seconds), r_mc = run(scene, mc, 2, seconds);
  double r_sb = run(scene, sb, 1, seconds), r_na = run(scene, na, 3, seconds);
  printf("scene %s, %.0f s simulated per case, one core\n", scene, seconds);
  printf("  multibody, welded fixed joints     RTF %8.0f\n", r_mb);
  printf("  multibody, ODE fixed joints        RTF %8.0f\n", r_mc);
  printf("  single-body (ARKODE)               RTF %8.0f\n", r_sb);
  printf("  multibody without added mass       RTF %8.0f\n", r_na);
  printf("  cost of implicit added mass: %.2fx; welded vs ODE joints: %.2fx; multibody vs single-body: %.2fx\n",
         r_na / r_mb, r_mb / r_mc, r_mb / r_sb);
  return 0;
}
