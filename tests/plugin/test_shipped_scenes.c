/* Every shipped scene loads, builds and runs; the ITI-barge decays give the
 * same history in the multibody and single-body formulations (the second is
 * an independent integration of the same equations), and the pitch decay's
 * period matches the one computed here by hand from the scene's own numbers
 * for the coupled pitch-surge system linearised about rest. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

static hd_model *load(const char *name, const char *form) {
  char path[1024], set[128], err[512];
  snprintf(path, sizeof path, "%s/%s", HD_SHIPPED_SCENES, name);
  snprintf(set, sizeof set, "simulation.formulation=%s", form);
  const char *ov[1] = {set};
  hd_model *m = hd_model_load(path, ov, 1, err, sizeof err);
  if (!m) fail_msg("%s", err);
  return m;
}

static void test_every_scene_runs(void **state) {
  DIR *d = opendir(HD_SHIPPED_SCENES);
  assert_non_null(d);
  int count = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    size_t n = strlen(e->d_name);
    if (n < 6 || strcmp(e->d_name + n - 5, ".yaml") != 0) continue;
    hd_model *m = load(e->d_name, "multibody");
    hd_sim *s = tu_sim(m);
    for (int k = 0; k < 100; k++) assert_int_equal(hd_sim_step(s), 0);
    char err[256];
    assert_true(hd_output_select(s, NULL, 0, err, sizeof err) > 0);
    hd_sim_destroy(s);
    hd_model_free(m);
    count++;
  }
  closedir(d);
  printf("%d shipped scenes ran\n", count);
  assert_true(count >= 2);
}

static void both_formulations(const char *scene, int dof) {
  hd_model *mm = load(scene, "multibody"), *ms = load(scene, "single-body");
  hd_sim *a = tu_sim(mm), *b = tu_sim(ms);
  long steps = lround(mm->duration / mm->dt);
  double *ya = malloc(sizeof(double) * (steps + 1)), *yb = malloc(sizeof(double) * (steps + 1));
  for (long k = 0; k <= steps; k++) {
    double qa[6], qb[6];
    hd_sim_body_displacement(a, 0, qa);
    hd_sim_body_displacement(b, 0, qb);
    ya[k] = qa[dof];
    yb[k] = qb[dof];
    if (k < steps) {
      assert_int_equal(hd_sim_step(a), 0);
      assert_int_equal(hd_sim_step(b), 0);
    }
  }
  double rms = tu_rel_rms(ya, yb, (int)steps + 1);
  printf("%s: multibody vs single-body relative RMS of DOF %d over %.0f s: %.2e\n", scene, dof,
         mm->duration, rms);
  assert_true(rms < 5e-3);
  free(ya);
  free(yb);
  hd_sim_destroy(a);
  hd_sim_destroy(b);
  hd_model_free(mm);
  hd_model_free(ms);
}

/* Pitch period of the rigid system linearised about rest, from the model's
 * numbers: surge is free (no restoring), so the pitch mode has
 * w^2 = K55 / (M55 - M15^2 / M11) with, about the origin,
 * M11 = m + A11, M15 = sum m_i z_i, M55 = sum (Iyy_i + m_i (x_i^2 + z_i^2)) + A55,
 * K55 = C55 - g sum m_i z_i (the weight acts at the CM, the buoyancy F0 at the
 * origin). Heave coupling (sum m_i x_i, tiny here) and the drag are left out. */
static void test_iti_pitch_period(void **state) {
  hd_model *m = load("iti_barge_pitch_decay.yaml", "multibody");
  const hd_linear_hydro *hy = &m->hydro[0];
  assert_true(hy->ref[0] == 0 && hy->ref[1] == 0 && hy->ref[2] == 0);
  double mass = 0, S = 0, I = 0;
  for (int b = 0; b < m->nbody; b++) {
    const hd_body_def *bd = &m->body[b];
    mass += bd->mass;
    S += bd->mass * bd->com[2];
    I += bd->inertia[4] + bd->mass * (bd->com[0] * bd->com[0] + bd->com[2] * bd->com[2]);
  }
  double M11 = mass + hy->A[0], M55 = I + hy->A[28], K55 = hy->C[28] - m->g * S;
  double T = 2 * M_PI / sqrt(K55 / (M55 - S * S / M11));
  hd_sim *s = tu_sim(m);
  long steps = lround(m->duration / m->dt);
  double *t = malloc(sizeof(double) * (steps + 1)), *y = malloc(sizeof(double) * (steps + 1));
  for (long k = 0; k <= steps; k++) {
    double q[6];
    hd_sim_body_displacement(s, 0, q);
    t[k] = hd_sim_time(s);
    y[k] = q[4];
    if (k < steps) assert_int_equal(hd_sim_step(s), 0);
  }
  double up[64];
  int n = tu_upcrossings(t, y, (int)steps + 1, up, 64);
  assert_true(n >= 6);
  double Tm = (up[n - 1] - up[0]) / (n - 1);
  printf("ITI pitch period: linearised by hand %.4f s, simulated %.4f s (%.2e)\n", T, Tm, fabs(Tm - T) / T);
  assert_true(fabs(Tm - T) / T < 5e-3);
  free(t);
  free(y);
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_iti_pitch_decay_formulations(void **state) { both_formulations("iti_barge_pitch_decay.yaml", 4); }
static void test_iti_heave_decay_formulations(void **state) { both_formulations("iti_barge_heave_decay.yaml", 2); }

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_every_scene_runs),
      cmocka_unit_test(test_iti_pitch_decay_formulations),
      cmocka_unit_test(test_iti_pitch_period),
      cmocka_unit_test(test_iti_heave_decay_formulations),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
