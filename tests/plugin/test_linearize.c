/* Linearisation (plugin/linearize.c, hd_sim_linearize) of the moored ITI
 * barge with the parked NREL 5-MW (tests/scenes/iti_barge_wamit_parked.yaml:
 * OpenFAST's WAMIT database read in place, state-space radiation, 8
 * catenaries, no drag), against independent answers:
 *  - its modes against small-amplitude free decays of the same scene,
 *    analysed as `hydrode decay` does (app/decay.c): surge, heave, pitch;
 *  - its frequency response from the platform force inputs, times the
 *    database's excitation, against the frequency-domain RAOs of the same
 *    scene (hydro/frequency_domain.c, `hydrode rao --frequency-domain`),
 *    which solve the database's A(w), B(w) directly: 20 periods 5-30 s;
 *  - the .mat file read back with libmatio;
 * the refusals (convolution radiation, lumped lines, unknown names) and
 * `hydrode linearize` (app/cmd_linearize.c). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <complex.h>
#include <hydrode/hydrode.h>
#include <lapacke.h>
#include <matio.h>
#include <sys/stat.h>

#include "app/decay.h"
#include "hydro/frequency_domain.h"
#include "test_cli_util.h"
#include "test_util.h"

#define PARKED HD_TEST_SCENES "/iti_barge_wamit_parked.yaml"

#define OPERATING HD_TEST_SCENES "/iti_barge_wamit_operating.yaml"

static hd_model *load_scene(const char *scene, const char *const *sets, int nset) {
  char err[2048];
  hd_model *m = hd_model_load(scene, sets, nset, err, sizeof err);
  if (!m) fprintf(stderr, "%s\n", err);
  assert_non_null(m);
  return m;
}

static hd_model *load(const char *const *sets, int nset) { return load_scene(PARKED, sets, nset); }

/* The scene at its static equilibrium, linearised with the given inputs
 * and outputs (NULL: the defaults). */
static hd_linear *linearize_parked(hd_model **mout, const char *const *in, int nin, const char *const *out, int nout) {
  hd_model *m = load(NULL, 0);
  hd_sim *s = tu_sim(m);
  hd_equilibrium_info ei;
  assert_int_equal(hd_sim_equilibrium(s, &ei), 0);
  hd_lin_opts o = hd_lin_default();
  o.inputs = in, o.ninput = nin, o.outputs = out, o.noutput = nout;
  char err[1024];
  hd_linear *l = hd_sim_linearize(s, &o, err, sizeof err);
  if (!l) fprintf(stderr, "%s\n", err);
  assert_non_null(l);
  hd_sim_destroy(s);
  if (mout) *mout = m;
  else hd_model_free(m);
  return l;
}

static int state_index(const hd_linear *l, const char *name) {
  for (int i = 0; i < l->nx; i++)
    if (strcmp(l->x_name[i], name) == 0) return i;
  return -1;
}

/* A free decay of the scene from the equilibrium plus `disp` (surge, sway,
 * heave m; roll, pitch, yaw deg), channel `ch` analysed about its value at
 * the equilibrium. */
static app_decay_result decay(const char *disp, double duration, const char *ch) {
  char s1[256], s2[64];
  snprintf(s1, sizeof s1, "bodies.barge.initial_displacement=%s", disp);
  snprintf(s2, sizeof s2, "simulation.duration=%g", duration);
  const char *sets[2] = {s1, s2};
  const char *rest[1] = {"bodies.barge.initial_displacement=[0,0,0,0,0,0]"};
  hd_model *m0 = load(rest, 1), *m = load(sets, 2);
  hd_sim *s0 = tu_sim(m0), *s = tu_sim(m);
  int c = hd_sim_channel_index(s, ch);
  assert_true(c >= 0);
  double offset = hd_sim_channel_value(s0, c);
  int n = (int)lround(duration / m->dt) + 1, k = 0;
  double *t = malloc(sizeof(double) * (size_t)n), *x = malloc(sizeof(double) * (size_t)n);
  t[k] = hd_sim_time(s), x[k++] = hd_sim_channel_value(s, c);
  while (k < n) {
    assert_int_equal(hd_sim_step(s), 0);
    t[k] = hd_sim_time(s), x[k++] = hd_sim_channel_value(s, c);
  }
  app_decay_opts o = app_decay_default();
  o.have_offset = 1, o.offset = offset;
  app_decay_result r;
  char err[256];
  int rc = app_decay_analyse(t, x, n, &o, &r, err, sizeof err);
  if (rc) fprintf(stderr, "%s: %s\n", ch, err);
  assert_int_equal(rc, 0);
  free(t), free(x);
  hd_sim_destroy(s0), hd_sim_destroy(s);
  hd_model_free(m0), hd_model_free(m);
  return r;
}

/* Done when 1: periods within 0.5 %, damping ratios within 5 %. The decays
 * are small (0.1 m, 0.2 m, 0.05 deg): the parked rotor's drag and the
 * catenaries make larger ones more damped (pitch at 1 deg: zeta 0.0078
 * against 0.0064 at 0.01 deg; surge at 1 m 0.00220, at 0.1 m 0.00205). */
static void test_modes_vs_decays(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  hd_linear *l = linearize_parked(NULL, NULL, 0, NULL, 0);
  static const struct {
    const char *dof, *disp, *channel;
    double duration;
  } c[3] = {{"barge.x", "[0.1,0,0,0,0,0]", "PtfmSurge", 1200},
            {"barge.z", "[0,0,0.2,0,0,0]", "PtfmHeave", 60},
            {"barge.ry", "[0,0,0,0,0.05,0]", "PtfmPitch", 300}};
  for (int i = 0; i < 3; i++) {
    hd_mode md = tu_mode_led_by(l, c[i].dof);
    app_decay_result r = decay(c[i].disp, c[i].duration, c[i].channel);
    double dT = md.period / r.period - 1, dz = md.zeta / r.zeta - 1;
    printf("%-9s linear: T_d %9.4f s zeta %.5f | decay (%d cycles): T_d %9.4f s zeta %.5f | %+.3f %% %+.2f %%\n",
           c[i].channel, md.period, md.zeta, r.cycles, r.period, r.zeta, 100 * dT, 100 * dz);
    assert_true(fabs(dT) < 0.005);
    assert_true(fabs(dz) < 0.05);
  }
  hd_linear_free(l);
}

/* Done when 2: the response to wave excitation, H(iw) F(w) with H = C (iw
 * - A)^-1 B + D from the platform's force inputs, against the RAOs of the
 * frequency-domain model, 20 periods from 5 to 30 s, heave and pitch within
 * 1 % in amplitude (and 1 deg in phase). */
static void test_frf_vs_frequency_domain(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  static const char *const in[6] = {"barge.Fx", "barge.Fy", "barge.Fz", "barge.Mx", "barge.My", "barge.Mz"};
  static const char *const out[3] = {"PtfmSurge", "PtfmHeave", "PtfmPitch"};
  hd_model *m;
  hd_linear *l = linearize_parked(&m, in, 6, out, 3);
  int n = l->nx;
  lapack_complex_double *M = malloc(sizeof *M * (size_t)n * n), *R = malloc(sizeof *R * (size_t)n * 6);
  lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)n);
  double worst[3] = {0, 0, 0}, worst_phase = 0;
  for (int k = 0; k < 20; k++) {
    double T = 5 + 25.0 * k / 19, w = 2 * M_PI / T;
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) M[(size_t)i * n + j] = (i == j ? I * w : 0) - l->A[(size_t)i * n + j];
    for (int i = 0; i < n * 6; i++) R[i] = l->B[i];
    assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, 6, M, n, ipiv, R, 6), 0);
    double complex F[6], X[6];
    assert_int_equal(hd_fd_excitation(m, 0, w, 0, F), 0);
    assert_int_equal(hd_fd_rao(m, 0, w, 0, X), 0);
    const double complex fd[3] = {X[0], X[2], X[4] * 180 / M_PI}; /* the channels' units: m, m, deg */
    printf("T %6.3f s", T);
    for (int q = 0; q < 3; q++) {
      double complex y = 0;
      for (int j = 0; j < 6; j++) {
        double complex h = l->D[q * 6 + j];
        for (int i = 0; i < n; i++) h += l->C[(size_t)q * n + i] * R[(size_t)i * 6 + j];
        y += h * F[j];
      }
      double da = cabs(y) / cabs(fd[q]) - 1, dp = carg(y / fd[q]) * 180 / M_PI;
      printf("  %s %.5g (%+.3f %%, %+.2f deg)", out[q] + 4, cabs(y), 100 * da, dp);
      worst[q] = fmax(worst[q], fabs(da));
      if (q > 0) worst_phase = fmax(worst_phase, fabs(dp));
    }
    printf("\n");
  }
  printf("largest differences: surge %.3f %%, heave %.3f %%, pitch %.3f %%, heave/pitch phase %.2f deg\n",
         100 * worst[0], 100 * worst[1], 100 * worst[2], worst_phase);
  assert_true(worst[1] < 0.01);
  assert_true(worst[2] < 0.01);
  assert_true(worst_phase < 1.0);
  free(M), free(R), free(ipiv);
  hd_linear_free(l);
  hd_model_free(m);
}

/* Done when 6: A, B, C, D, the operating point and the names read back
 * with libmatio equal the model in memory. */
static void expect_names(mat_t *f, const char *var, const char (*names)[HD_NAME_MAX], size_t stride, int n) {
  matvar_t *v = Mat_VarRead(f, var);
  assert_non_null(v);
  assert_int_equal(v->class_type, MAT_C_CELL);
  assert_int_equal((int)(v->dims[0] * v->dims[1]), n);
  for (int i = 0; i < n; i++) {
    matvar_t *c = Mat_VarGetCell(v, i);
    assert_non_null(c);
    const char *want = (const char *)names + stride * (size_t)i;
    assert_int_equal((int)(c->dims[0] * c->dims[1]), (int)strlen(want));
    assert_memory_equal(c->data, want, strlen(want));
  }
  Mat_VarFree(v);
}

static void expect_matrix(mat_t *f, const char *var, const double *a, int rows, int cols) {
  matvar_t *v = Mat_VarRead(f, var);
  assert_non_null(v);
  assert_int_equal(v->class_type, MAT_C_DOUBLE);
  assert_int_equal((int)v->dims[0], rows);
  assert_int_equal((int)v->dims[1], cols);
  const double *d = v->data;
  for (int i = 0; i < rows; i++)
    for (int j = 0; j < cols; j++) assert_true(d[(size_t)j * rows + i] == a[(size_t)i * cols + j]);
  Mat_VarFree(v);
}

static void test_mat_file(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  hd_linear *l = linearize_parked(NULL, NULL, 0, NULL, 0);
  char path[1024], err[1024];
  snprintf(path, sizeof path, "%s/test_linearize.mat", HD_BUILD_DIR);
  assert_int_equal(hd_linear_write_mat(l, path, err, sizeof err), 0);
  mat_t *f = Mat_Open(path, MAT_ACC_RDONLY);
  assert_non_null(f);
  expect_matrix(f, "A", l->A, l->nx, l->nx);
  expect_matrix(f, "B", l->B, l->nx, l->nu);
  expect_matrix(f, "C", l->C, l->ny, l->nx);
  expect_matrix(f, "D", l->D, l->ny, l->nu);
  expect_matrix(f, "x_op", l->x_op, l->nx, 1);
  expect_matrix(f, "u_op", l->u_op, l->nu, 1);
  expect_matrix(f, "y_op", l->y_op, l->ny, 1);
  expect_names(f, "x_names", l->x_name, HD_NAME_MAX, l->nx);
  expect_names(f, "u_names", l->u_name, HD_NAME_MAX, l->nu);
  expect_names(f, "y_names", l->y_name, HD_NAME_MAX, l->ny);
  expect_names(f, "x_units", (const char (*)[HD_NAME_MAX])(const void *)l->x_unit, 16, l->nx);
  Mat_Close(f);
  /* What the names hold: the platform's states first, 85+ radiation states,
   * the default inputs and outputs. */
  assert_string_equal(l->x_name[0], "barge.x");
  assert_string_equal(l->x_name[4], "barge.ry");
  assert_true(state_index(l, "rotor.spin_rate") >= 0);
  assert_string_equal(l->u_name[0], "WindDU");
  assert_string_equal(l->y_name[0], "PtfmSurge");
  printf("%s: %d states, %d inputs, %d outputs read back\n", path, l->nx, l->nu, l->ny);
  snprintf(path, sizeof path, "%s/no/such/dir/x.mat", HD_BUILD_DIR);
  assert_int_equal(hd_linear_write_mat(l, path, err, sizeof err), HD_EIO);
  assert_non_null(strstr(err, "no/such/dir/x.mat"));
  hd_linear_free(l);
}

/* The sim is untouched: its state is bit for bit what it was. */
static void test_sim_untouched(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  const char *sets[1] = {"bodies.barge.initial_displacement=[1,0,0.1,0,0.5,0]"};
  hd_model *m = load(sets, 1);
  hd_sim *s = tu_sim(m);
  for (int k = 0; k < 40; k++) assert_int_equal(hd_sim_step(s), 0);
  double *before = tu_state_of(s);
  char err[1024];
  hd_linear *l = hd_sim_linearize(s, NULL, err, sizeof err);
  assert_non_null(l);
  double *after = tu_state_of(s);
  assert_memory_equal(before, after, sizeof(double) * (size_t)hd_sim_state_size(s));
  /* Away from equilibrium the state derivative is not zero, and says so. */
  double top = 0;
  for (int i = 0; i < l->nx; i++) top = fmax(top, fabs(l->xdot_op[i]));
  assert_true(top > 1e-3);
  assert_true(fabs(l->t - hd_sim_time(s)) < 1e-12);
  hd_linear_free(l);
  free(before), free(after);
  hd_sim_destroy(s);
  hd_model_free(m);
}

/* On the operating scene (the default radiation fit, so that any radiation
 * model can be set). */
static void expect_refusal(const char *const *sets, int nset, const char *const *in, int nin, const char *words) {
  hd_model *m = load_scene(OPERATING, sets, nset);
  hd_sim *s = tu_sim(m);
  hd_lin_opts o = hd_lin_default();
  o.inputs = in, o.ninput = nin;
  char err[1024] = "";
  hd_linear *l = hd_sim_linearize(s, &o, err, sizeof err);
  if (l || !strstr(err, words)) fprintf(stderr, "expected '%s' in: %s\n", words, err);
  assert_null(l);
  assert_non_null(strstr(err, words));
  printf("refused: %s\n", err);
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_refusals(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  const char *conv[1] = {"bodies.barge.hydro.radiation=convolution"};
  expect_refusal(conv, 1, NULL, 0, "radiation: state-space");
  const char *lumped[1] = {"mooring.lines[2].model=lumped"};
  expect_refusal(lumped, 1, NULL, 0, "use model: catenary");
  const char *bad[1] = {"NoSuchInput"};
  expect_refusal(NULL, 0, bad, 1, "NoSuchInput");
}

/* `hydrode linearize`: the files, the modes table, the errors. */
static void test_cli(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  char dir[1024], args[4096], path[1200];
  snprintf(dir, sizeof dir, "%s/test_linearize_cli", HD_BUILD_DIR);
  mkdir(dir, 0755);
  snprintf(args, sizeof args, "linearize '%s' -o '%s/parked'", PARKED, dir);
  cli_result r = run_cli(dir, args);
  printf("%s", r.out);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "static equilibrium"));
  assert_non_null(strstr(r.out, "barge.ry"));
  assert_non_null(strstr(r.out, "finite-difference error"));
  result_free(&r);
  snprintf(path, sizeof path, "%s/parked.json", dir);
  char *json = slurp(path);
  assert_non_null(strstr(json, "\"x_names\": [\"barge.x\""));
  assert_non_null(strstr(json, "\"A\": ["));
  free(json);
  snprintf(path, sizeof path, "%s/parked.mat", dir);
  mat_t *f = Mat_Open(path, MAT_ACC_RDONLY);
  assert_non_null(f);
  Mat_Close(f);
  static const struct {
    const char *args, *words;
  } bad[] = {{"--at soon", "--at: expected equilibrium, trim or a time"},
             {"--azimuths 0", "--azimuths"},
             {"--inputs NoSuchInput", "no input named 'NoSuchInput'"},
             {"--outputs NoSuchChannel", "NoSuchChannel"},
             {"--set bodies.barge.hydro.radiation_fit_tolerance=2", "radiation_fit_tolerance"},
             {"--at trim", "no wind"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(args, sizeof args, "linearize '%s' %s -o '%s/bad'", PARKED, bad[i].args, dir);
    r = run_cli(dir, args);
    if (r.code != 1 || !strstr(r.err, bad[i].words)) fprintf(stderr, "%s: exit %d: %s\n", bad[i].args, r.code, r.err);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, bad[i].words));
    result_free(&r);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_modes_vs_decays), cmocka_unit_test(test_frf_vs_frequency_domain),
      cmocka_unit_test(test_mat_file),        cmocka_unit_test(test_sim_untouched),
      cmocka_unit_test(test_refusals),        cmocka_unit_test(test_cli),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
