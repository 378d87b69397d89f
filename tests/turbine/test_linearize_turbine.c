/* Closed-loop linearisation of the NREL 5-MW on the moored ITI barge at
 * 16 m/s (tests/scenes/iti_barge_wamit_operating.yaml in steady wind and
 * still water; the blade-element rotor from OpenFAST's AeroDyn files, read
 * in place; baseline controller): trim (hd_sim_trim), linearise
 * (hd_sim_linearize), and compare with the nonlinear simulation, which runs
 * the discrete controller:
 *  - steps of the wind (WindDU 0.2 m/s) and of the collective pitch
 *    (BldPitchOffset 0.5 deg): the linear model's response against the
 *    nonlinear one over 60 s, and the order of what differs;
 *  - the detuning result: with the land-based gains the platform-pitch mode
 *    is less damped than with the ITI barge's, in the linear model and in
 *    nonlinear runs after a pitch-moment pulse. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <hydrode/hydrode.h>

#include "test_util.h"

#define REF HD_SOURCE_DIR "/../shared/reference/openfast-5mw-itibarge"
#define OPERATING HD_TEST_SCENES "/iti_barge_wamit_operating.yaml"
#define NOUT 8
#define STEPS_60S 4800 /* 60 s at the scene's 0.0125 s */

static const char *const outputs[NOUT] = {"PtfmSurge", "PtfmHeave", "PtfmPitch", "RotSpeed",
                                          "GenPwr",    "RotThrust", "BldPitch1", "GenTq"};

/* The operating point: trimmed with the controller, at 16 m/s. */
static hd_sim *trimmed_at(hd_model **mout, const char *gains, double wind, int bem, int closed, hd_trim_info *out);
static hd_sim *trimmed(hd_model **mout, const char *gains) { return trimmed_at(mout, gains, 16, 1, 1, NULL); }

static hd_sim *trimmed_at(hd_model **mout, const char *gains, double wind, int bem, int closed, hd_trim_info *out) {
  static char sets[8][512];
  int n = 0;
  snprintf(sets[n++], sizeof sets[0], "wind={type: steady, speed: %g, reference_height: 90}", wind);
  snprintf(sets[n++], sizeof sets[0], "waves={type: none}");
  if (closed) snprintf(sets[n++], sizeof sets[0], "turbine.controller.gains=%s", gains);
  else snprintf(sets[n++], sizeof sets[0], "turbine.controller={type: none}"); /* the trim's commands, held */
  if (bem) {
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.model=bem");
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.aerodyn=%s/aerodyn/NRELOffshrBsline5MW_ITIBarge4_AeroDyn.dat", REF);
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.airfoil_dir=%s/airfoils", REF);
    snprintf(sets[n++], sizeof sets[0], "turbine.aero.blade=%s/aerodyn/NRELOffshrBsline5MW_AeroDyn_blade.dat", REF);
  }
  const char *p[8];
  for (int i = 0; i < n; i++) p[i] = sets[i];
  char err[2048];
  hd_model *m = hd_model_load(OPERATING, p, n, err, sizeof err);
  if (!m) fprintf(stderr, "%s\n", err);
  assert_non_null(m);
  hd_sim *s = tu_sim(m);
  hd_equilibrium_info ei;
  assert_int_equal(hd_sim_equilibrium(s, &ei), 0);
  hd_trim_info ti;
  int rc = hd_sim_trim(s, closed, &ti);
  if (rc) fprintf(stderr, "%s\n", hd_sim_last_error(s));
  assert_int_equal(rc, 0);
  printf("trim at %g m/s (%s, %s rotor, %s): %d iterations, residual %.2g; %.4f rpm, pitch %.4f deg, torque "
         "%.1f N m\n",
         wind, closed ? "closed loop" : "open loop", bem ? "blade-element" : "seed Cp", closed ? gains : "no controller", ti.iterations,
         ti.residual, ti.rotor_speed * 30 / M_PI, ti.pitch * 180 / M_PI, ti.gen_torque);
  assert_true(ti.residual < 1e-8);
  assert_int_equal(ti.pitch_regulated, wind > 11.4);
  if (out) *out = ti;
  *mout = m;
  return s;
}

static hd_linear *closed_loop(const hd_sim *s, const char *input) {
  hd_lin_opts o = hd_lin_default();
  o.closed_loop = 1;
  const char *in[1] = {input};
  o.inputs = in, o.ninput = 1, o.outputs = outputs, o.noutput = NOUT;
  char err[1024];
  hd_linear *l = hd_sim_linearize(s, &o, err, sizeof err);
  if (!l) fprintf(stderr, "%s\n", err);
  assert_non_null(l);
  return l;
}

/* y(t) of the linear model for a step of its one input, at the sim's
 * steps (RK4, 5 substeps a step): out[k * NOUT + j]. */
static void linear_step(const hd_linear *l, double amp, double dt, double *out) {
  int n = l->nx;
  double *x = calloc((size_t)n, sizeof(double)), *k[4], *xt = calloc((size_t)n, sizeof(double));
  for (int q = 0; q < 4; q++) k[q] = calloc((size_t)n, sizeof(double));
  const double h = dt / 5, w[4] = {0.5, 0.5, 1.0, 0.0};
  for (int st = 0; st < STEPS_60S; st++) {
    for (int sub = 0; sub < 5; sub++) {
      for (int q = 0; q < 4; q++) {
        const double *src = q == 0 ? x : xt;
        for (int i = 0; i < n; i++) {
          double v = l->B[i] * amp;
          for (int j = 0; j < n; j++) v += l->A[(size_t)i * n + j] * src[j];
          k[q][i] = v;
        }
        for (int i = 0; i < n; i++) xt[i] = x[i] + w[q] * h * k[q][i];
      }
      for (int i = 0; i < n; i++) x[i] += h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    }
    for (int j = 0; j < NOUT; j++) {
      double y = l->D[j] * amp;
      for (int i = 0; i < n; i++) y += l->C[(size_t)j * n + i] * x[i];
      out[st * NOUT + j] = y;
    }
  }
  free(x), free(xt);
  for (int q = 0; q < 4; q++) free(k[q]);
}

/* The nonlinear response to a step of `input` by amp: a copy of the trimmed
 * sim with the input changed, less a copy left alone. */
static void nonlinear_step(const hd_sim *s, const char *input, double amp, const double *base, double *out) {
  char err[512];
  hd_sim *c = hd_sim_copy(s, err, sizeof err);
  assert_non_null(c);
  int iu = hd_sim_input_index(c, input), ch[NOUT];
  double u0;
  assert_int_equal(hd_sim_get_input(c, iu, &u0), 0);
  assert_int_equal(hd_sim_set_input(c, iu, u0 + amp), 0);
  for (int j = 0; j < NOUT; j++) ch[j] = hd_sim_channel_index(c, outputs[j]);
  for (int st = 0; st < STEPS_60S; st++) {
    assert_int_equal(hd_sim_step(c), 0);
    for (int j = 0; j < NOUT; j++) out[st * NOUT + j] = hd_sim_channel_value(c, ch[j]) - base[st * NOUT + j];
  }
  hd_sim_destroy(c);
}

/* RMS of a - b over the RMS of b, channel j. */
static double rel_rms(const double *a, const double *b, int j) {
  double num = 0, den = 0;
  for (int st = 0; st < STEPS_60S; st++) {
    double d = a[st * NOUT + j] - b[st * NOUT + j];
    num += d * d, den += b[st * NOUT + j] * b[st * NOUT + j];
  }
  return sqrt(num / den);
}

/* Done when 3. Per channel: e1, the linear response against the nonlinear
 * one (RMS of the difference over the RMS of the nonlinear response, 60 s);
 * e_odd, against the odd part of the nonlinear response, (y(+a) - y(-a))/2,
 * from which the even (second-order) terms cancel; e_half, e1 at half the
 * step. The linear model must hold the odd part to 1 %; what remains of e1
 * must be second order (e_half about e1 / 2) and e1 under 5 %. */
static void step_case(const hd_sim *s, const hd_model *m, const char *input, double amp, double *worst_e1) {
  hd_linear *l = closed_loop(s, input);
  size_t n = (size_t)STEPS_60S * NOUT;
  double *base = malloc(sizeof(double) * n), *yl = malloc(sizeof(double) * n), *yp = malloc(sizeof(double) * n);
  double *ym = malloc(sizeof(double) * n), *yh = malloc(sizeof(double) * n), *yo = malloc(sizeof(double) * n);
  double *ylh = malloc(sizeof(double) * n);
  /* The base run: the trimmed sim left alone (it stays at the trim: the
   * base's drift is printed). */
  char err[512];
  hd_sim *b = hd_sim_copy(s, err, sizeof err);
  int ch[NOUT];
  for (int j = 0; j < NOUT; j++) ch[j] = hd_sim_channel_index(b, outputs[j]);
  double drift[NOUT] = {0};
  for (int st = 0; st < STEPS_60S; st++) {
    assert_int_equal(hd_sim_step(b), 0);
    for (int j = 0; j < NOUT; j++) {
      base[st * NOUT + j] = hd_sim_channel_value(b, ch[j]);
      drift[j] = fmax(drift[j], fabs(base[st * NOUT + j] - l->y_op[j]));
    }
  }
  hd_sim_destroy(b);
  linear_step(l, amp, m->dt, yl);
  linear_step(l, amp / 2, m->dt, ylh);
  nonlinear_step(s, input, amp, base, yp);
  nonlinear_step(s, input, -amp, base, ym);
  nonlinear_step(s, input, amp / 2, base, yh);
  for (size_t i = 0; i < n; i++) yo[i] = 0.5 * (yp[i] - ym[i]);
  printf("%s step %g (%s), 60 s; linearised in %.3f s (%d states, fd error %.2g):\n", input, amp,
         strcmp(input, "WindDU") ? "rad" : "m/s", l->seconds, l->nx, l->fd_error);
  printf("  %-10s %12s %8s %8s %8s %10s\n", "channel", "rms resp", "e1 %", "e_odd %", "e_half %", "base drift");
  for (int j = 0; j < NOUT; j++) {
    double rms = 0;
    for (int st = 0; st < STEPS_60S; st++) rms += yp[st * NOUT + j] * yp[st * NOUT + j];
    double e1 = rel_rms(yl, yp, j), eo = rel_rms(yl, yo, j), eh = rel_rms(ylh, yh, j);
    printf("  %-10s %12.5g %8.3f %8.3f %8.3f %10.3g\n", outputs[j], sqrt(rms / STEPS_60S), 100 * e1, 100 * eo,
           100 * eh, drift[j]);
    worst_e1[j] = fmax(worst_e1[j], e1);
    assert_true(eo < 0.01);
    assert_true(e1 < 0.05);
    assert_true(eh / e1 > 0.35 && eh / e1 < 0.65);
  }
  free(base), free(yl), free(yp), free(ym), free(yh), free(yo), free(ylh);
  hd_linear_free(l);
}

static void test_steps(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  hd_model *m;
  hd_sim *s = trimmed(&m, "iti");
  double worst[NOUT] = {0};
  step_case(s, m, "WindDU", 0.2, worst);
  step_case(s, m, "BldPitchOffset", 0.5 * M_PI / 180, worst);
  int within = 0;
  for (int j = 0; j < NOUT; j++) within += worst[j] <= 0.03;
  printf("channels with e1 <= 3 %% in both steps: %d of %d\n", within, NOUT);
  hd_sim_destroy(s);
  hd_model_free(m);
}

/* The decay rate of the nonlinear platform pitch after a 2 s pitch-moment
 * pulse (barge.My, 2e7 N m): the log decrement of the successive peaks of
 * PtfmPitch minus the unperturbed run, over the first `cycles` cycles after
 * the pulse, as a damping ratio. */
static double nonlinear_pitch_zeta(const hd_sim *s, int cycles) {
  char err[512];
  hd_sim *a = hd_sim_copy(s, err, sizeof err), *b = hd_sim_copy(s, err, sizeof err);
  int iu = hd_sim_input_index(b, "barge.My"), ch = hd_sim_channel_index(b, "PtfmPitch");
  int n = STEPS_60S * 2;
  double *y = malloc(sizeof(double) * (size_t)n), *t = malloc(sizeof(double) * (size_t)n);
  for (int st = 0; st < n; st++) {
    assert_int_equal(hd_sim_set_input(b, iu, hd_sim_time(b) < 2.0 ? 2e7 : 0.0), 0);
    assert_int_equal(hd_sim_step(a), 0);
    assert_int_equal(hd_sim_step(b), 0);
    y[st] = hd_sim_channel_value(b, ch) - hd_sim_channel_value(a, ch);
    t[st] = hd_sim_time(b);
  }
  /* Peaks of |y| after the pulse (both signs: a lobe each half period). */
  double peak[64];
  int np = 0;
  for (int st = 1; st + 1 < n && np < 64; st++)
    if (t[st] > 4.0 && fabs(y[st]) >= fabs(y[st - 1]) && fabs(y[st]) > fabs(y[st + 1])) peak[np++] = fabs(y[st]);
  assert_true(np > 2 * cycles);
  double delta = log(peak[0] / peak[2 * cycles]) / cycles;
  free(y), free(t);
  hd_sim_destroy(a), hd_sim_destroy(b);
  return delta / sqrt(4 * M_PI * M_PI + delta * delta);
}

/* Done when 4. */
static void test_detuning(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  static const char *const gains[2] = {"iti", "land"};
  double zl[2], zn[2];
  for (int g = 0; g < 2; g++) {
    hd_model *m;
    hd_sim *s = trimmed(&m, gains[g]);
    hd_linear *l = closed_loop(s, "BldPitchOffset");
    hd_mode md = tu_mode_led_by(l, "barge.ry"); /* the platform-pitch mode */
    zl[g] = md.zeta;
    zn[g] = nonlinear_pitch_zeta(s, 3);
    printf("%-4s gains: platform-pitch mode %.5f Hz, T_d %.3f s, zeta %.4f (body share %.2f); nonlinear pulse "
           "response: zeta %.4f over 3 cycles\n",
           gains[g], md.freq, md.period, md.zeta, md.body_share, zn[g]);
    hd_linear_free(l);
    hd_sim_destroy(s);
    hd_model_free(m);
  }
  assert_true(zl[1] < zl[0]);
  assert_true(zn[1] < zn[0]);
}

/* The trim is the nonlinear model's steady state: a run from it stays there
 * (below rated open and closed loop, above rated open loop; the closed loop
 * above rated is test_steps' base run), and the drivetrain balances. */
static void test_trims(void **state) {
  (void)state;
  if (!tu_iti_wamit()) skip();
  static const struct {
    double wind;
    int closed;
  } c[3] = {{8, 0}, {8, 1}, {16, 0}};
  for (int k = 0; k < 3; k++) {
    hd_model *m;
    hd_trim_info ti;
    hd_sim *s = trimmed_at(&m, "iti", c[k].wind, 0, c[k].closed, &ti);
    int rs = hd_sim_channel_index(s, "RotSpeed"), pp = hd_sim_channel_index(s, "PtfmPitch");
    int gt = hd_sim_channel_index(s, "GenTq"), rt = hd_sim_channel_index(s, "RotTorq");
    double w0 = hd_sim_channel_value(s, rs), p0 = hd_sim_channel_value(s, pp), dw = 0, dp = 0;
    double balance = hd_sim_channel_value(s, gt) * m->turbine.gearbox_ratio / hd_sim_channel_value(s, rt) - 1;
    for (int st = 0; st < STEPS_60S; st++) {
      assert_int_equal(hd_sim_step(s), 0);
      dw = fmax(dw, fabs(hd_sim_channel_value(s, rs) - w0));
      dp = fmax(dp, fabs(hd_sim_channel_value(s, pp) - p0));
    }
    printf("  60 s from the trim: rotor speed within %.2g rpm, platform pitch within %.2g deg; 97 GenTq / RotTorq "
           "- 1 = %.2g\n",
           dw, dp, balance);
    assert_true(fabs(balance) < 1e-6);
    assert_true(dw < 1e-3);
    assert_true(dp < 1e-3);
    hd_sim_destroy(s);
    hd_model_free(m);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_trims), cmocka_unit_test(test_steps),
                                     cmocka_unit_test(test_detuning)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
