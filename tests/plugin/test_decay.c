/* Verification: free decay of a floating box with linear hydrostatic
 * stiffness and constant added mass, no damping (Done-when 2 of the core
 * issue). Independent answer: the undamped oscillator, T = 2 pi sqrt((M+A)/C),
 * whose mechanical energy 1/2 (M+A) v^2 + 1/2 C x^2 is constant. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

#define MASS 5.125e5
#define IYY 8.541667e6
#define A33 3.3e5
#define A55 1.2e6
#define C33 1.005182e6
#define C55 7.120108e6
#define G 9.80665

typedef struct decay {
  int dof;            /* 2 heave, 4 pitch */
  double inertia;     /* M or Iyy */
  double added, stiff;
  double x0;          /* initial displacement: m or deg */
  const char *formulation;
} decay;

static void run_decay(const decay *d) {
  double T = 2 * M_PI * sqrt((d->inertia + d->added) / d->stiff);
  double dt = T / 200;
  int nper = 20;
  double disp[6] = {0};
  disp[d->dof] = d->x0;
  hd_model *m = tu_model(
      "simulation: {dt: %.17g, duration: %.17g, formulation: %s}\n"
      "environment: {g: %.17g}\n"
      "bodies:\n"
      "  - name: box\n"
      "    mass: %.17g\n"
      "    inertia: [%.17g, %.17g, %.17g]\n"
      "    initial_displacement: [%g, %g, %g, %g, %g, %g]\n"
      "    hydro:\n"
      "      stiffness: [0, 0, %.17g, %.17g, %.17g, 0]\n"
      "      added_mass: [2.0e5, 2.0e5, %.17g, 1.0e6, %.17g, 1.0e6]\n"
      "      constant_force: [0, 0, %.17g, 0, 0, 0]\n",
      dt, (nper + 1.5) * T, d->formulation, G, MASS, IYY, IYY, IYY, disp[0], disp[1], disp[2], disp[3], disp[4],
      disp[5], C33, C55, C55, A33, A55, MASS * G);
  hd_sim *s = tu_sim(m);
  int n = (int)ceil((nper + 1.5) * T / dt) + 1;
  double *t = malloc(sizeof(double) * n), *x = malloc(sizeof(double) * n), *e = malloc(sizeof(double) * n);
  for (int i = 0; i < n; i++) {
    const hd_body_state *b = hd_sim_body_state(s, 0);
    double q[6];
    hd_sim_body_displacement(s, 0, q);
    double v = d->dof == 2 ? b->vel[2] : b->omega[1];
    t[i] = hd_sim_time(s);
    x[i] = q[d->dof];
    e[i] = 0.5 * (d->inertia + d->added) * v * v + 0.5 * d->stiff * x[i] * x[i];
    if (i + 1 < n) assert_int_equal(hd_sim_step(s), 0);
  }
  double up[64];
  int nup = tu_upcrossings(t, x, n, up, 64);
  assert_true(nup >= nper + 1);
  double Tnum = (up[nper] - up[0]) / nper;
  double err = fabs(Tnum - T) / T;
  printf("%s dof %d: T analytic %.6f s, simulated %.6f s, rel. error %.2e\n", d->formulation, d->dof, T, Tnum, err);
  assert_true(err < 1e-3);

  /* Energy averaged over each period, between successive up-crossings. */
  double first = 0, last = 0;
  for (int p = 0; p < nper; p++) {
    double sum = 0;
    int cnt = 0;
    for (int i = 0; i < n; i++)
      if (t[i] >= up[p] && t[i] < up[p + 1]) sum += e[i], cnt++;
    double avg = sum / cnt;
    if (p == 0) first = avg;
    last = avg;
  }
  double drift = fabs(last - first) / first;
  printf("%s dof %d: period-averaged energy change over %d periods %.2e\n", d->formulation, d->dof, nper, drift);
  assert_true(drift < 1e-3);
  free(t);
  free(x);
  free(e);
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_heave_decay(void **state) {
  decay d = {2, MASS, A33, C33, 0.5, "multibody"};
  run_decay(&d);
}

static void test_pitch_decay(void **state) {
  decay d = {4, IYY, A55, C55, 2.0, "multibody"};
  run_decay(&d);
}

/* The single-body (ARKODE) path must pass the same bar. */
static void test_heave_decay_single_body(void **state) {
  decay d = {2, MASS, A33, C33, 0.5, "single-body"};
  run_decay(&d);
}

static void test_pitch_decay_single_body(void **state) {
  decay d = {4, IYY, A55, C55, 2.0, "single-body"};
  run_decay(&d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_heave_decay),
      cmocka_unit_test(test_pitch_decay),
      cmocka_unit_test(test_heave_decay_single_body),
      cmocka_unit_test(test_pitch_decay_single_body),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
