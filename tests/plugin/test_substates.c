/* Verification: continuous states declared by a force module are integrated
 * (ARKODE) and fed back through the module's wrench, in both formulations.
 * Independent answers: exp(-t/tau) for a decoupled state, and a classical
 * RK4 integration (step 1e-4 s) of the coupled linear system for a heave
 * oscillator with a memory force (a radiation-like state):
 *     (M + A) x'' = -C x - k z,   z' = x' - z / tau. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

#define MASS 1.0e5
#define A33 5.0e4
#define C33 2.0e5
#define KM 4.0e5
#define TAU 0.8
#define G 9.80665

typedef struct memory { double k, tau, z0; int coupled; } memory;

static int mem_create(const hd_model *m, void *user, void **self, char *err, size_t n) {
  *self = user;
  return 0;
}
static void mem_layout(const void *self, const hd_model *m, hd_force_layout *l) { l->nstate = 1; }
static int mem_init(void *self, const hd_model *m, double *x, double *h, double *u) {
  x[0] = ((const memory *)self)->z0;
  return 0;
}
static int mem_compute(const void *self, const hd_model *m, const hd_force_at *at, double *w) {
  w[2] -= ((const memory *)self)->k * at->x[0];
  return 0;
}
static int mem_derivative(const void *self, const hd_model *m, const hd_force_at *at, double *xd) {
  const memory *p = self;
  xd[0] = (p->coupled ? at->bodies[0].vel[2] : 0.0) - at->x[0] / p->tau;
  return 0;
}
static const hd_force_ops mem_ops = {
    .name = "Mem", .create = mem_create, .layout = mem_layout, .init = mem_init,
    .compute = mem_compute, .derivative = mem_derivative};

static hd_model *oscillator(const char *formulation, double dt, double dur) {
  return tu_model(
      "simulation: {dt: %.17g, duration: %.17g, formulation: %s}\n"
      "environment: {g: %.17g}\n"
      "bodies:\n"
      "  - name: float\n"
      "    mass: %.17g\n"
      "    inertia: [1e6, 1e6, 1e6]\n"
      "    initial_displacement: [0, 0, 0.3, 0, 0, 0]\n"
      "    hydro:\n"
      "      stiffness: [0, 0, %.17g, 1e7, 1e7, 0]\n"
      "      added_mass: [0, 0, %.17g, 0, 0, 0]\n"
      "      constant_force: [0, 0, %.17g, 0, 0, 0]\n",
      dt, dur, formulation, G, MASS, C33, A33, MASS * G);
}

static void test_decoupled_state(void **state) {
  const char *forms[2] = {"multibody", "single-body"};
  for (int f = 0; f < 2; f++) {
    hd_model *m = oscillator(forms[f], 0.01, 5);
    hd_sim *s = tu_sim(m);
    memory p = {0.0, TAU, 1.0, 0};
    assert_int_equal(hd_sim_add_force(s, &mem_ops, &p), 0);
    int n = 0;
    assert_non_null(hd_sim_continuous_states(s, &n));
    assert_int_equal(n, 1);
    double worst = 0;
    for (int k = 0; k < 500; k++) {
      assert_int_equal(hd_sim_step(s), 0);
      double z = hd_sim_continuous_states(s, &n)[0], ref = exp(-hd_sim_time(s) / TAU);
      worst = fmax(worst, fabs(z - ref));
    }
    printf("%s: decoupled state, max |z - exp(-t/tau)| = %.2e\n", forms[f], worst);
    assert_true(worst < 1e-6);
    /* Reset brings the state back to its initial value. */
    assert_int_equal(hd_sim_reset(s), 0);
    assert_true(fabs(hd_sim_continuous_states(s, &n)[0] - 1.0) < 1e-15);
    hd_sim_destroy(s);
    hd_model_free(m);
  }
}

static void rk4_reference(double dt_out, int nout, double *x_out) {
  double y[3] = {0.3, 0.0, 0.0}, h = 1e-4;
  int sub = (int)lround(dt_out / h);
  for (int i = 0; i < nout; i++) {
    x_out[i] = y[0];
    for (int k = 0; k < sub; k++) {
      double kk[4][3], yt[3];
      for (int st = 0; st < 4; st++) {
        double c = st == 0 ? 0 : (st == 3 ? 1.0 : 0.5);
        for (int j = 0; j < 3; j++) yt[j] = y[j] + (st ? c * h * kk[st - 1][j] : 0);
        kk[st][0] = yt[1];
        kk[st][1] = (-C33 * yt[0] - KM * yt[2]) / (MASS + A33);
        kk[st][2] = yt[1] - yt[2] / TAU;
      }
      for (int j = 0; j < 3; j++) y[j] += h / 6 * (kk[0][j] + 2 * kk[1][j] + 2 * kk[2][j] + kk[3][j]);
    }
  }
}

static double memory_force_error(const char *form, double dt) {
  double dur = 30;
  int n = (int)lround(dur / dt) + 1;
  double *ref = malloc(sizeof(double) * n), *x = malloc(sizeof(double) * n);
  rk4_reference(dt, n, ref);
  {
    hd_model *m = oscillator(form, dt, dur);
    hd_sim *s = tu_sim(m);
    memory p = {KM, TAU, 0.0, 1};
    assert_int_equal(hd_sim_add_force(s, &mem_ops, &p), 0);
    int ich = hd_sim_channel_index(s, "PtfmMemFzi");
    assert_true(ich >= 0);
    for (int i = 0; i < n; i++) {
      double q[6];
      hd_sim_body_displacement(s, 0, q);
      x[i] = q[2];
      int nx;
      /* The module's channel shows its force at the committed state. */
      assert_true(fabs(hd_sim_channel_value(s, ich) + KM * hd_sim_continuous_states(s, &nx)[0]) <= 1e-9 * KM);
      if (i + 1 < n) assert_int_equal(hd_sim_step(s), 0);
    }
    double rms = tu_rel_rms(x, ref, n);
    printf("%s, dt %.4f s: heave with memory force vs RK4 reference, relative RMS %.2e\n", form, dt, rms);
    hd_sim_destroy(s);
    hd_model_free(m);
    free(ref);
    free(x);
    return rms;
  }
}

static void test_memory_force(void **state) {
  double e1 = memory_force_error("multibody", 0.01), e2 = memory_force_error("multibody", 0.005);
  assert_true(e1 < 5e-3);
  /* Second order: halving dt divides the error by about four. */
  assert_true(e2 < e1 / 3);
  assert_true(memory_force_error("single-body", 0.01) < 1e-6);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_decoupled_state),
      cmocka_unit_test(test_memory_force),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
