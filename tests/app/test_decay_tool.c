/* tests/app/test_decay_tool.c — app/decay.c (free-decay analysis) against
 * analytic damped cosines, and `hydrode decay` end to end on .out files in
 * hydrode's tab-separated layout and OpenFAST's space-padded one. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "test_cli_util.h"

#include "app/decay.h"

#include <hydrode/hd_error.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifndef HD_BUILD_DIR
#define HD_BUILD_DIR "/tmp"
#endif

#define DT 0.05 /* s, sample interval of every synthetic record */

/* x(t) = offset + X exp(-zeta wn (t - t0)) cos(wd (t - t0)) for t >= t0, with
 * wd = 2 pi / Td and wn = wd / sqrt(1 - zeta^2); before t0 a "kick" that is
 * nothing like a free decay (only used with t0 > 0). */
typedef struct synth {
  double zeta, Td, X, offset, t0, duration; /* -, s, unit, unit, s, s */
} synth;

static int synth_make(const synth *s, double **t, double **x) {
  int n = (int)floor(s->duration / DT + 1e-9) + 1;
  *t = malloc((size_t)n * sizeof **t);
  *x = malloc((size_t)n * sizeof **x);
  assert_non_null(*t);
  assert_non_null(*x);
  double wd = 2.0 * M_PI / s->Td, wn = wd / sqrt(1.0 - s->zeta * s->zeta);
  for (int i = 0; i < n; i++) {
    double ti = i * DT, tau = ti - s->t0;
    (*t)[i] = ti;
    (*x)[i] = tau >= 0.0 ? s->offset + s->X * exp(-s->zeta * wn * tau) * cos(wd * tau)
                         : s->offset + 3.0 * s->X * sin(7.0 * ti); /* the kick */
  }
  return n;
}

/* Exact log decrement of the damped cosine: its peaks are Td apart and
 * shrink by exp(zeta wn Td) each cycle. */
static double exact_delta(double zeta) { return 2.0 * M_PI * zeta / sqrt(1.0 - zeta * zeta); }

/* ---- (a) Done-when 7: period within 0.1 %, zeta within 1 % ---- */

static void check_case(double zeta, double Td, double duration, int explicit_offset) {
  synth s = {zeta, Td, 1.5, 0.7, 0.0, duration};
  double *t, *x;
  int n = synth_make(&s, &t, &x);
  app_decay_opts o = app_decay_default();
  if (explicit_offset) {
    o.have_offset = 1;
    o.offset = s.offset;
  }
  app_decay_result r;
  char err[256];
  assert_int_equal(app_decay_analyse(t, x, n, &o, &r, err, sizeof err), 0);
  double e_T = fabs(r.period - Td) / Td;
  double e_z = fabs(r.zeta - zeta) / zeta;
  double e_d = fabs(r.delta - exact_delta(zeta)) / exact_delta(zeta);
  printf("  zeta %.2f Td %5.2f s offset %-9s: %2d cycles, T = %.9f s (err %.2e), delta err %.2e, "
         "zeta = %.9f (err %.2e), offset %.3e off\n",
         zeta, Td, explicit_offset ? "given" : "estimated", r.cycles, r.period, e_T, e_d, r.zeta,
         e_z, fabs(r.offset - s.offset));
  assert_true(e_T < 1e-3);
  assert_true(e_z < 1e-2);
  /* A damped cosine sampled at its peaks has an exact log decrement; the
   * parabolic refinement and the estimated offset leave far less than 1e-4. */
  assert_true(e_d < 1e-4);
  assert_true(r.cycles >= 10);
  assert_true(r.npeak == r.cycles + 1);
  free(t);
  free(x);
}

static void test_period_8s_zeta_005(void **state) {
  (void)state;
  check_case(0.05, 8.0, 400.0, 0);
  check_case(0.05, 8.0, 400.0, 1);
  check_case(0.05, 8.013, 400.0, 0); /* period not a multiple of the sample interval */
}

static void test_period_20s_zeta_002(void **state) {
  (void)state;
  check_case(0.02, 20.0, 2000.0, 0);
  check_case(0.02, 20.0, 2000.0, 1);
  check_case(0.02, 19.987, 2000.0, 0);
}

/* Solver-like noise on a long decayed tail must not count as cycles. */
static void test_noise_tail(void **state) {
  (void)state;
  synth s = {0.05, 8.0, 1.0, -0.2, 0.0, 600.0};
  double *t, *x;
  int n = synth_make(&s, &t, &x);
  uint32_t lcg = 12345u;
  for (int i = 0; i < n; i++) {
    lcg = lcg * 1664525u + 1013904223u;
    x[i] += 1e-6 * ((double)lcg / 4294967296.0 - 0.5);
  }
  app_decay_result r;
  assert_int_equal(app_decay_analyse(t, x, n, NULL, &r, NULL, 0), 0);
  printf("  noisy tail: %d cycles of %d peaks, T err %.2e, zeta err %.2e\n", r.cycles, r.npeak,
         fabs(r.period - 8.0) / 8.0, fabs(r.zeta - 0.05) / 0.05);
  assert_true(fabs(r.period - 8.0) / 8.0 < 1e-3);
  assert_true(fabs(r.zeta - 0.05) / 0.05 < 1e-2);
  assert_true(r.cycles < 40); /* stopped where the motion sank under the guard */
  free(t);
  free(x);
}

static void test_cycle_cap(void **state) {
  (void)state;
  synth s = {0.05, 8.0, 1.0, 0.0, 0.0, 400.0};
  double *t, *x;
  int n = synth_make(&s, &t, &x);
  app_decay_opts o = app_decay_default();
  o.max_cycles = 5;
  app_decay_result r;
  assert_int_equal(app_decay_analyse(t, x, n, &o, &r, NULL, 0), 0);
  assert_int_equal(r.cycles, 5);
  assert_true(r.npeak > 6);
  assert_true(fabs(r.t_last - r.t_first - 5.0 * r.period) < 1e-9);
  assert_true(fabs(r.period - 8.0) / 8.0 < 1e-3);
  assert_true(fabs(r.zeta - 0.05) / 0.05 < 1e-2);
  free(t);
  free(x);
}

/* ---- (b) c_eq = 2 zeta sqrt(k m) (eq. 37) ---- */

static void test_c_eq(void **state) {
  (void)state;
  synth s = {0.02, 20.0, 2.0, 0.0, 0.0, 2000.0};
  double *t, *x;
  int n = synth_make(&s, &t, &x);
  app_decay_opts o = app_decay_default();
  app_decay_result r;
  assert_int_equal(app_decay_analyse(t, x, n, &o, &r, NULL, 0), 0);
  assert_int_equal(r.has_c_eq, 0);
  o.k = 3.8e6; /* N/m */
  o.m = 1.2e7; /* kg */
  assert_int_equal(app_decay_analyse(t, x, n, &o, &r, NULL, 0), 0);
  assert_int_equal(r.has_c_eq, 1);
  double want = 2.0 * 0.02 * sqrt(o.k * o.m);
  printf("  c_eq = %.6e N s/m, analytic %.6e (err %.2e)\n", r.c_eq, want, fabs(r.c_eq - want) / want);
  assert_true(fabs(r.c_eq - 2.0 * r.zeta * sqrt(o.k * o.m)) <= 1e-12 * want);
  assert_true(fabs(r.c_eq - want) / want < 1e-2);
  free(t);
  free(x);
}

/* Every bad input is refused with a message, never a crash. */
static void test_bad_input(void **state) {
  (void)state;
  double t[4] = {0, 1, 2, 3}, x[4] = {0, 1, 0, -1};
  app_decay_result r;
  char err[256];
  assert_int_equal(app_decay_analyse(NULL, x, 4, NULL, &r, err, sizeof err), HD_EINVAL);
  assert_int_equal(app_decay_analyse(t, NULL, 4, NULL, &r, err, sizeof err), HD_EINVAL);
  assert_int_equal(app_decay_analyse(t, x, 4, NULL, NULL, err, sizeof err), HD_EINVAL);
  assert_int_equal(app_decay_analyse(t, x, 2, NULL, &r, NULL, 0), HD_EINVAL);
  assert_int_equal(app_decay_analyse(t, x, 4, NULL, &r, err, sizeof err), HD_EINVAL);
  assert_non_null(strstr(err, "too few cycles"));
  double tb[4] = {0, 1, 1, 3};
  assert_int_equal(app_decay_analyse(tb, x, 4, NULL, &r, err, sizeof err), HD_EINVAL);
  assert_non_null(strstr(err, "increasing"));
  double xn[4] = {0, NAN, 0, 1};
  assert_int_equal(app_decay_analyse(t, xn, 4, NULL, &r, err, sizeof err), HD_EINVAL);
  app_decay_opts o = app_decay_default();
  o.min_height_ratio = 1.0;
  assert_int_equal(app_decay_analyse(t, x, 4, &o, &r, err, sizeof err), HD_EINVAL);
  o = app_decay_default();
  o.max_cycles = -1;
  assert_int_equal(app_decay_analyse(t, x, 4, &o, &r, err, sizeof err), HD_EINVAL);
  o = app_decay_default();
  o.k = -1.0;
  assert_int_equal(app_decay_analyse(t, x, 4, &o, &r, err, sizeof err), HD_EINVAL);
  o = app_decay_default();
  o.have_offset = 1;
  o.offset = INFINITY;
  assert_int_equal(app_decay_analyse(t, x, 4, &o, &r, err, sizeof err), HD_EINVAL);
}

/* ---- (c) and (d): the CLI ---- */


typedef struct scratch {
  char dir[1024];
} scratch;

static int setup_dir(void **state) {
  scratch *s = calloc(1, sizeof *s);
  if (!s)
    return -1;
  snprintf(s->dir, sizeof s->dir, "%s/test_decay_tool_XXXXXX", HD_BUILD_DIR);
  if (!mkdtemp(s->dir)) {
    free(s);
    return -1;
  }
  *state = s;
  return 0;
}

/* Runs after each CLI test, passed or failed; a failure prints the command
 * and its output before this removes the files. */
static int teardown_dir(void **state) {
  scratch *s = *state;
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", s->dir);
  int rc = system(cmd);
  free(s);
  return rc == 0 ? 0 : -1;
}

/* A three-channel .out: PtfmSurge (a slow drift, not a decay), PtfmPitch
 * (the synthetic decay, deg) and PtfmHeave (1.5 cycles only). `padded`
 * selects OpenFAST's fixed-width, space-separated layout. */
static void write_out(const char *path, const synth *s, int padded) {
  double *t, *x;
  int n = synth_make(s, &t, &x);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "\n");
  fprintf(f, padded ? " Predictions were generated on 14-Dec-2025 at 20:05:12 using OpenFAST\n"
                    : "Predictions were generated on 14-Dec-2025 at 20:05:12 using hydrode 0.1.0\n");
  fprintf(f, " linked with ODE, SUNDIALS CVODE\n\n");
  fprintf(f, "Description from the scene file: synthetic decay\n\n");
  const char *names[4] = {"Time", "PtfmSurge", "PtfmPitch", "PtfmHeave"};
  const char *units[4] = {"(s)", "(m)", "(deg)", "(m)"};
  for (int pass = 0; pass < 2; pass++) {
    const char **w = pass ? units : names;
    for (int c = 0; c < 4; c++) {
      if (padded)
        fprintf(f, "%-14s", w[c]);
      else
        fprintf(f, c ? "\t%s" : "%s", w[c]);
    }
    fprintf(f, "\n");
  }
  for (int i = 0; i < n; i++) {
    double heave = t[i] < 15.0 ? sin(2.0 * M_PI * t[i] / 10.0) : 0.0; /* 1.5 cycles */
    double v[4] = {t[i], 0.01 * t[i], x[i], heave};
    for (int c = 0; c < 4; c++) {
      if (padded)
        fprintf(f, c ? "%14.6E" : "%14.9E", v[c]);
      else
        fprintf(f, c ? "\t%.6E" : "%.9E", v[c]);
    }
    fprintf(f, "\n");
  }
  fclose(f);
  free(t);
  free(x);
}

/* Tiny parser for one flat JSON object of numbers: {"k": 1.5, ...}. Fails
 * the test on anything else, including text after the closing brace. */
#define JSON_MAX 16
typedef struct json_obj {
  int n;
  char key[JSON_MAX][32];
  double val[JSON_MAX];
} json_obj;

static const char *skip_ws(const char *p) {
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
    p++;
  return p;
}

static json_obj json_parse(const char *text) {
  json_obj o = {0};
  const char *p = skip_ws(text);
  assert_true(*p == '{');
  p = skip_ws(p + 1);
  if (*p == '}')
    p++;
  else
    for (;;) {
      assert_true(o.n < JSON_MAX);
      assert_true(*p == '"');
      const char *q = strchr(p + 1, '"');
      assert_non_null(q);
      assert_true(q - p - 1 < 32);
      memcpy(o.key[o.n], p + 1, (size_t)(q - p - 1));
      o.key[o.n][q - p - 1] = '\0';
      p = skip_ws(q + 1);
      assert_true(*p == ':');
      char *end;
      o.val[o.n] = strtod(skip_ws(p + 1), &end);
      assert_true(end != skip_ws(p + 1));
      o.n++;
      p = skip_ws(end);
      if (*p == ',') {
        p = skip_ws(p + 1);
        continue;
      }
      assert_true(*p == '}');
      p++;
      break;
    }
  assert_true(*skip_ws(p) == '\0');
  return o;
}

static int json_get(const json_obj *o, const char *key, double *v) {
  for (int i = 0; i < o->n; i++)
    if (strcmp(o->key[i], key) == 0) {
      *v = o->val[i];
      return 1;
    }
  return 0;
}

/* `hydrode decay ARGS`. */
static cli_result run_cli_decay(const char *dir, const char *args) {
  char full[8300];
  snprintf(full, sizeof full, "decay %s", args);
  return run_cli(dir, full);
}

static void check_cli_json(const char *dir, const char *file, const synth *s, const char *extra,
                           int want_ceq, double k, double m) {
  char args[4096];
  snprintf(args, sizeof args, "'%s' --channel ptfmpitch --json %s", file, extra);
  cli_result r = run_cli_decay(dir, args);
  if (r.code != 0)
    fprintf(stderr, "hydrode decay %s -> %d\n%s", args, r.code, r.err);
  assert_int_equal(r.code, 0);
  json_obj o = json_parse(r.out);
  double T = 0, delta = 0, zeta = 0, cycles = 0, ceq = 0;
  assert_true(json_get(&o, "period", &T));
  assert_true(json_get(&o, "delta", &delta));
  assert_true(json_get(&o, "zeta", &zeta));
  assert_true(json_get(&o, "cycles", &cycles));
  assert_int_equal(o.n, want_ceq ? 5 : 4);
  assert_int_equal(json_get(&o, "c_eq", &ceq), want_ceq);
  printf("  %s %s: T = %.9f s (err %.2e), zeta = %.9f (err %.2e), %g cycles\n",
         strrchr(file, '/') + 1, extra, T, fabs(T - s->Td) / s->Td, zeta,
         fabs(zeta - s->zeta) / s->zeta, cycles);
  assert_true(fabs(T - s->Td) / s->Td < 1e-3);
  assert_true(fabs(zeta - s->zeta) / s->zeta < 1e-2);
  assert_true(fabs(delta - exact_delta(s->zeta)) / exact_delta(s->zeta) < 1e-3);
  assert_true(cycles >= 5 && cycles == floor(cycles));
  if (want_ceq) {
    assert_true(fabs(ceq - 2.0 * zeta * sqrt(k * m)) <= 1e-9 * ceq);
    assert_true(fabs(ceq - 2.0 * s->zeta * sqrt(k * m)) / ceq < 1e-2);
  }
  result_free(&r);
}

static void test_cli_formats(void **state) {
  scratch *sc = *state;
  synth s = {0.05, 8.0, 4.0, 1.25, 10.0, 350.0}; /* decay released at t = 10 s after a kick */
  const char *kinds[2] = {"tab.out", "padded.out"};
  for (int padded = 0; padded < 2; padded++) {
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", sc->dir, kinds[padded]);
    write_out(path, &s, padded);
    check_cli_json(sc->dir, path, &s, "--start 10", 0, 0, 0);
    check_cli_json(sc->dir, path, &s, "--start=10 --k 2.5e8 --m=8e9", 1, 2.5e8, 8e9);
    check_cli_json(sc->dir, path, &s, "--start 10 --cycles 6 --offset 1.25", 0, 0, 0);

    /* the human table names the channel, its unit and the numbers */
    char args[1400];
    snprintf(args, sizeof args, "'%s' --channel PTFMPITCH --start 10 --k 1 --m 1", path);
    cli_result r = run_cli_decay(sc->dir, args);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "PtfmPitch (deg)")); /* as the file spells it */
    assert_non_null(strstr(r.out, "natural period"));
    assert_non_null(strstr(r.out, "damping ratio"));
    assert_non_null(strstr(r.out, "c_eq"));
    assert_string_equal(r.err, "");
    result_free(&r);

    /* without --start the kick is analysed too and the period is wrong */
    snprintf(args, sizeof args, "'%s' --channel PtfmPitch --json", path);
    r = run_cli_decay(sc->dir, args);
    assert_int_equal(r.code, 0);
    json_obj o = json_parse(r.out);
    double T = 0;
    assert_true(json_get(&o, "period", &T));
    assert_true(fabs(T - s.Td) / s.Td > 0.05);
    result_free(&r);
  }
}

static void expect_error(const char *dir, const char *args, const char *file, const char *what) {
  cli_result r = run_cli_decay(dir, args);
  if (r.code != 1 || !strstr(r.err, file) || !strstr(r.err, what))
    fprintf(stderr, "hydrode decay %s -> %d\nstdout: %s\nstderr: %s", args, r.code, r.out, r.err);
  assert_int_equal(r.code, 1);
  assert_non_null(strstr(r.err, "hydrode: "));
  assert_non_null(strstr(r.err, file));
  assert_non_null(strstr(r.err, what));
  assert_string_equal(r.out, "");
  result_free(&r);
}

static void test_cli_errors(void **state) {
  scratch *sc = *state;
  synth s = {0.05, 8.0, 1.0, 0.0, 0.0, 200.0};
  char path[1200], args[4096];
  snprintf(path, sizeof path, "%s/errors.out", sc->dir);
  write_out(path, &s, 0);

  snprintf(args, sizeof args, "'%s' --channel PtfmRoll", path);
  expect_error(sc->dir, args, path, "unknown channel 'PtfmRoll'");
  expect_error(sc->dir, args, path, "PtfmPitch"); /* the available ones are listed */

  snprintf(args, sizeof args, "'%s' --channel PtfmHeave", path);
  expect_error(sc->dir, args, path, "too few cycles");

  char missing[1300];
  snprintf(missing, sizeof missing, "%s/no_such_file.out", sc->dir);
  snprintf(args, sizeof args, "'%s' --channel PtfmPitch", missing);
  expect_error(sc->dir, args, missing, "cannot open");

  snprintf(args, sizeof args, "'%s' --channel PtfmPitch --k abc --m 1", path);
  expect_error(sc->dir, args, path, "bad number 'abc'");
  snprintf(args, sizeof args, "'%s' --channel PtfmPitch --cycles 2.5", path);
  expect_error(sc->dir, args, path, "--cycles");
  snprintf(args, sizeof args, "'%s' --channel PtfmPitch --k 5", path);
  expect_error(sc->dir, args, path, "--m");
  snprintf(args, sizeof args, "'%s'", path);
  expect_error(sc->dir, args, path, "--channel");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_period_8s_zeta_005),
      cmocka_unit_test(test_period_20s_zeta_002),
      cmocka_unit_test(test_noise_tail),
      cmocka_unit_test(test_cycle_cap),
      cmocka_unit_test(test_c_eq),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test_setup_teardown(test_cli_formats, setup_dir, teardown_dir),
      cmocka_unit_test_setup_teardown(test_cli_errors, setup_dir, teardown_dir),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
