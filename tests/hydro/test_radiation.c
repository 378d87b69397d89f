/* Verification of the radiation impulse response, its state-space fit and
 * the two radiation force paths. Independent answers:
 *   K(t) = e^{-a t} cos(b t) + q e^{-c t}, whose damping is analytic,
 *   B(w) = a/2 [1/(a^2 + (w-b)^2) + 1/(a^2 + (w+b)^2)] + q c/(c^2 + w^2);
 *   the direct convolution (reference path) for the ITI barge in a JONSWAP sea. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "hydro/hydro_db.h"
#include "hydro/radiation.h"
#include "hydro/radiation_fit.h"
#include "hydro/radiation_irf.h"
#include "test_util.h"

#define KA 0.3
#define KB 1.2
#define KQ 0.5
#define KC 0.8

static double K_exact(double t) { return exp(-KA * t) * cos(KB * t) + KQ * exp(-KC * t); }
static double B_exact(double w) {
  return 0.5 * KA * (1 / (KA * KA + (w - KB) * (w - KB)) + 1 / (KA * KA + (w + KB) * (w + KB))) +
         KQ * KC / (KC * KC + w * w);
}

static void test_irf_of_analytic_damping(void **state) {
  int nw = 4000;
  double *w = malloc(sizeof(double) * nw), *B = malloc(sizeof(double) * nw);
  for (int k = 0; k < nw; k++) {
    w[k] = 0.02 * (k + 1); /* up to 80 rad/s */
    B[k] = B_exact(w[k]);
  }
  double worst = 0;
  for (double t = 0.5; t <= 20; t += 0.25) worst = fmax(worst, fabs(hd_irf_value(w, B, nw, 1, t) - K_exact(t)));
  /* The only error besides the linear interpolation is the cut tail:
   * |(2/pi) int_W^inf B cos| <= (2/pi) int_W^inf B dw ~ (2/pi) (a + q c) / W. */
  double W = w[nw - 1], bound = 2 / M_PI * (KA + KQ * KC) / W;
  printf("IRF of analytic B(w) (cut at %.0f rad/s): max |K - K_exact| over 0.5..20 s = %.2e, tail bound %.2e\n",
         W, worst, bound);
  assert_true(worst < bound);
  free(w);
  free(B);
}

/* Impulse response of a fitted realisation, c^T e^{At} b, by RK4 on
 * x' = A x from x(0) = b (independent of the modal bookkeeping). */
static double realised_K(const hd_ss_pair *p, double t) {
  int n = p->order;
  double x[64], k1[64], k2[64], k3[64], k4[64], xt[64];
  memcpy(x, p->b, sizeof(double) * n);
  int steps = (int)ceil(t / 1e-3);
  double h = steps ? t / steps : 0;
  for (int s = 0; s < steps; s++) {
    double *ks[4] = {k1, k2, k3, k4};
    for (int st = 0; st < 4; st++) {
      double c = st == 0 ? 0 : (st == 3 ? 1 : 0.5);
      for (int i = 0; i < n; i++) xt[i] = x[i] + (st ? c * h * ks[st - 1][i] : 0);
      for (int i = 0; i < n; i++) {
        double v = 0;
        for (int j = 0; j < n; j++) v += p->A[i * n + j] * xt[j];
        ks[st][i] = v;
      }
    }
    for (int i = 0; i < n; i++) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  double y = 0;
  for (int i = 0; i < n; i++) y += p->c[i] * x[i];
  return y;
}

static void test_fit_recovers_known_system(void **state) {
  hd_ss_opts o = hd_ss_opts_default();
  o.tol = 1e-6;
  int nt = (int)lround(o.tmax / o.dt) + 1, nw = 200;
  double *K = malloc(sizeof(double) * nt), w[200], B[200];
  for (int k = 0; k < nt; k++) K[k] = K_exact(k * o.dt);
  for (int k = 0; k < nw; k++) {
    w[k] = 0.025 * (k + 1);
    B[k] = B_exact(w[k]);
  }
  hd_ss_pair p;
  char err[200];
  assert_int_equal(hd_ss_fit(K, 1, nt, w, B, 1, nw, &o, &p, err, sizeof err), 0);
  printf("fit of a known 3-state K: order %d, err K %.2e, err B %.2e, max Re(pole) %.4f\n", p.order, p.err_K,
         p.err_B, p.max_re);
  assert_int_equal(p.order, 3);
  assert_true(p.err_K < 1e-6);
  assert_true(p.err_B < 1e-5);
  assert_true(fabs(p.max_re + KA) < 1e-6);
  /* The realisation itself, not only its bookkeeping, reproduces K and B. */
  for (double t = 0; t <= 20; t += 2.5) assert_true(fabs(realised_K(&p, t) - K_exact(t)) < 1e-6);
  for (int k = 0; k < nw; k += 20) {
    double Bf;
    hd_ss_pair_frequency(&p, w[k], &Bf, NULL);
    assert_true(fabs(Bf - B[k]) < 1e-5 * B_exact(KB));
  }
  hd_ss_pair_free(&p);
  free(K);
}

static void test_fit_enforces_stability(void **state) {
  hd_ss_opts o = hd_ss_opts_default();
  o.tmax = 30;
  int nt = (int)lround(o.tmax / o.dt) + 1;
  double *K = malloc(sizeof(double) * nt), w[1] = {1}, B[1] = {0};
  for (int k = 0; k < nt; k++) {
    double t = k * o.dt;
    K[k] = exp(0.02 * t) * cos(0.9 * t) + exp(-0.5 * t);
  }
  hd_ss_pair p;
  char err[200];
  assert_int_equal(hd_ss_fit(K, 1, nt, w, B, 1, 1, &o, &p, err, sizeof err), 0);
  printf("growing K fitted: order %d, reflected %d, max Re(pole) %.4f\n", p.order, p.nreflected, p.max_re);
  assert_true(p.max_re < 0);
  assert_true(p.nreflected >= 1);
  hd_ss_pair_free(&p);
  free(K);
}

static void test_iti_barge_fit(void **state) {
  const char *root = tu_iti_wamit();
  if (!root) skip();
  char err[512];
  hd_hydro_db *db = hd_wamit_read(root, 1025, 9.80665, 1, err, sizeof err);
  assert_non_null(db);
  hd_radiation *r = hd_radiation_build(db, 0, HD_RADIATION_STATE_SPACE, 60, 0.0125, NULL, err, sizeof err);
  assert_non_null(r);
  hd_radiation_report(r, stdout);
  assert_true(r->npair >= 6);
  for (int p = 0; p < r->npair; p++) {
    assert_true(r->pair[p].max_re < 0);
    assert_true(r->pair[p].err_K < r->opts.tol);
    assert_true(r->pair[p].err_B < 0.05);
  }
  hd_radiation_free(r);
  hd_hydro_db_free(db);
}

/* A_inf recovered from A(w) and B(w) alone (Ogilvie's relation) against the
 * infinite-frequency rows WAMIT computed directly. */
static void test_iti_ogilvie_ainf(void **state) {
  const char *root = tu_iti_wamit();
  if (!root) skip();
  char err[512];
  hd_hydro_db *db = hd_wamit_read(root, 1025, 9.80665, 1, err, sizeof err);
  assert_non_null(db);
  assert_true(db->has_Ainf);
  double A[36];
  hd_irf_ainf_ogilvie(db, 60, A);
  for (int i = 0; i < 6; i++) {
    double rel = A[7 * i] / db->Ainf[7 * i] - 1;
    printf("A_inf[%d][%d]: Ogilvie %.5e, WAMIT %.5e (%+.2e)\n", i + 1, i + 1, A[7 * i], db->Ainf[7 * i], rel);
    assert_true(fabs(rel) < 0.02);
  }
  hd_hydro_db_free(db);
}

/* Done-when 2: state-space and direct-convolution radiation forces of the ITI
 * barge (with the turbine's mass, free floating) in a 300 s JONSWAP sea. */
static void record_rad(const char *mode, double *out[3], int n) {
  char scene[1024], set[64];
  snprintf(scene, sizeof scene, "%s/iti_barge_wamit.yaml", HD_TEST_SCENES);
  snprintf(set, sizeof set, "bodies[0].hydro.radiation=%s", mode);
  const char *ov[] = {set, "bodies[0].mass=6.149e6", "outputs.channels=[PtfmRadFxi]"};
  char err[512];
  hd_model *m = hd_model_load(scene, ov, 3, err, sizeof err);
  if (!m) fail_msg("%s", err);
  hd_sim *s = tu_sim(m);
  int ch[3] = {hd_sim_channel_index(s, "PtfmRadFxi"), hd_sim_channel_index(s, "PtfmRadFzi"),
               hd_sim_channel_index(s, "PtfmRadMyi")};
  for (int k = 0; k < n; k++) {
    for (int c = 0; c < 3; c++) out[c][k] = hd_sim_channel_value(s, ch[c]);
    if (k + 1 < n) assert_int_equal(hd_sim_step(s), 0);
  }
  hd_sim_destroy(s);
  hd_model_free(m);
}

static void test_iti_state_space_vs_convolution(void **state) {
  if (!tu_iti_wamit()) skip();
  int n = (int)lround(300 / 0.0125) + 1;
  double *ss[3], *cv[3];
  for (int c = 0; c < 3; c++) {
    ss[c] = malloc(sizeof(double) * n);
    cv[c] = malloc(sizeof(double) * n);
  }
  record_rad("state-space", ss, n);
  record_rad("convolution", cv, n);
  const char *name[3] = {"surge force", "heave force", "pitch moment"};
  for (int c = 0; c < 3; c++) {
    double e = tu_rel_rms(ss[c], cv[c], n);
    printf("ITI barge, 300 s JONSWAP: radiation %s, state space vs convolution relative RMS %.2e\n", name[c], e);
    assert_true(e < 0.02);
    free(ss[c]);
    free(cv[c]);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_irf_of_analytic_damping),
      cmocka_unit_test(test_fit_recovers_known_system),
      cmocka_unit_test(test_fit_enforces_stability),
      cmocka_unit_test(test_iti_barge_fit),
      cmocka_unit_test(test_iti_ogilvie_ainf),
      cmocka_unit_test(test_iti_state_space_vs_convolution),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
