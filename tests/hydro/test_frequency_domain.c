/* Verification of the frequency-domain model (hydro/frequency_domain.c):
 *   - hd_fd_system on an inline two-body scene without a database against
 *     matrices worked out by hand (rigid mass about the reference point,
 *     the weight's and a constant force's geometric stiffness, a second
 *     entry's stiffness transferred);
 *   - the ITI barge (WAMIT database, no mooring, mass rho V): frequency-
 *     domain RAOs against time-domain runs in regular waves (app/rao.c);
 *   - a body spinning freely on a hinge (a rotor) is in the cluster less its
 *     inertia about its own axis; other hinges are refused;
 *   - the barge with the 5-MW turbine (tests/scenes/iti_barge_wamit_turbine.yaml):
 *     heave and pitch free-decay periods (app/decay.c) against the
 *     natural periods of -w^2 (M + A(w)) + C = 0. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <complex.h>
#include <time.h>

#include "app/decay.h"
#include "app/rao.h"
#include "hydro/frequency_domain.h"
#include "hydro/radiation.h"

#include <lapacke.h>
#include "test_util.h"

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Two welded bodies; hydro entry 0 on "box" about p = (1, 0, 0), entry 1 on
 * "float" about q = (0, 2, 0) with only C33 = k2 and a constant force Fz2. */
#define G 9.81
#define M1 1000.0
#define M2 500.0
#define K2 3000.0
#define FZ2 2000.0
static const char *two_body_scene =
    "simulation: {dt: 0.01, duration: 1}\n"
    "environment: {rho: 1000, g: 9.81, water_depth: 50}\n"
    "bodies:\n"
    "  - name: box\n"
    "    mass: 1000\n"
    "    center_of_mass: [0.5, -0.3, -2]\n"
    "    inertia: [100, 200, 300]\n"
    "    hydro:\n"
    "      reference_point: [1, 0, 0]\n"
    "      stiffness: [10, 20, 30000, 40000, 50000, 60]\n"
    "      added_mass: [1, 2, 3, 4, 5, 6]\n"
    "      linear_damping: [7, 8, 9, 10, 11, 12]\n"
    "      constant_force: [0, 0, 9000, 0, 0, 0]\n"
    "  - name: float\n"
    "    mass: 500\n"
    "    center_of_mass: [0, 2, 1]\n"
    "    inertia: [10, 10, 10]\n"
    "    hydro:\n"
    "      reference_point: [0, 2, 0]\n"
    "      stiffness: [0, 0, 3000, 0, 0, 0]\n"
    "      constant_force: [0, 0, 2000, 0, 0, 0]\n"
    "joints:\n"
    "  - {name: weld, type: fixed, body1: box, body2: float}\n";

static void test_system_by_hand(void **state) {
  hd_model *m = tu_model("%s", two_body_scene);
  double M[36], A[36], B[36], C[36];
  assert_int_equal(hd_fd_system(m, 0, 0.7, M, A, B, C), 0);
  /* Composite: mass 1500, CM = (1000 (0.5, -0.3, -2) + 500 (0, 2, 1)) / 1500. */
  double mt = M1 + M2, g[3] = {(M1 * 0.5) / mt, (M1 * -0.3 + M2 * 2) / mt, (M1 * -2 + M2 * 1) / mt};
  double x = g[0] - 1, y = g[1], z = g[2]; /* CM relative to p */
  /* Inertia about p: sum of (I_i + m_i (|r|^2 - r r^T)), r = com_i - p. */
  double r1[3] = {-0.5, -0.3, -2}, r2[3] = {-1, 2, 1}, Ip[9];
  double I1[3] = {100, 200, 300}, I2[3] = {10, 10, 10};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double a = M1 * ((i == j ? r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2] : 0) - r1[i] * r1[j]);
      double b = M2 * ((i == j ? r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2] : 0) - r2[i] * r2[j]);
      Ip[3 * i + j] = a + b + (i == j ? I1[i] + I2[i] : 0);
    }
  double Mx[36] = {0};
  for (int i = 0; i < 3; i++) Mx[7 * i] = mt;
  /* First moments, WAMIT's layout: M15 = m z, M16 = -m y, M24 = -m z,
   * M26 = m x, M34 = m y, M35 = -m x, and the transpose. */
  Mx[4] = Mx[24] = mt * z;
  Mx[5] = Mx[30] = -mt * y;
  Mx[9] = Mx[19] = -mt * z;
  Mx[11] = Mx[31] = mt * x;
  Mx[15] = Mx[20] = mt * y;
  Mx[16] = Mx[26] = -mt * x;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Mx[6 * (3 + i) + 3 + j] = Ip[3 * i + j];
  for (int k = 0; k < 36; k++) assert_true(fabs(M[k] - Mx[k]) <= 1e-9 * (1 + fabs(Mx[k])));

  /* Stiffness: entry 0's own C; entry 1's C33 = k at e = q - p = (-1, 2, 0):
   * its heave is z + e_y th_x - e_x th_y, so C33 = k, C34 = C43 = k e_y,
   * C35 = C53 = -k e_x, C44 = k e_y^2, C55 = k e_x^2, C45 = C54 = -k e_x e_y;
   * the weight W = -m g at the CM: C44 = C55 = -W_z... = -m g z, C46 = m g x,
   * C56 = m g y; entry 1's constant force Fz at e: C44 = C55 = Fz e_z = 0,
   * C46 = -Fz e_x, C56 = -Fz e_y; entry 0's force is at p: nothing. */
  double ex = -1, ey = 2, Cx[36] = {0};
  double diag[6] = {10, 20, 30000, 40000, 50000, 60};
  for (int i = 0; i < 6; i++) Cx[7 * i] = diag[i];
  Cx[14] += K2;
  Cx[15] += K2 * ey;
  Cx[20] += K2 * ey;
  Cx[16] += -K2 * ex;
  Cx[26] += -K2 * ex;
  Cx[21] += K2 * ey * ey;
  Cx[28] += K2 * ex * ex;
  Cx[22] += -K2 * ex * ey;
  Cx[27] += -K2 * ex * ey;
  Cx[21] += -mt * G * z;
  Cx[28] += -mt * G * z;
  Cx[23] += mt * G * x;
  Cx[29] += mt * G * y;
  Cx[23] += -FZ2 * ex;
  Cx[29] += -FZ2 * ey;
  for (int k = 0; k < 36; k++) {
    if (fabs(C[k] - Cx[k]) > 1e-9 * (1 + fabs(Cx[k]))) printf("C[%d][%d] = %.12g, by hand %.12g\n", k / 6, k % 6, C[k], Cx[k]);
    assert_true(fabs(C[k] - Cx[k]) <= 1e-9 * (1 + fabs(Cx[k])));
  }
  /* No database: A and B are the scene's, about p (entry 1 has none). */
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      assert_true(A[6 * i + j] == (i == j ? i + 1.0 : 0.0));
      assert_true(B[6 * i + j] == (i == j ? i + 7.0 : 0.0));
    }
  /* Diagonal natural periods: heave 2 pi sqrt((m + 3)/C33). */
  double T[6];
  assert_int_equal(hd_fd_natural_periods(m, 0, T), 0);
  assert_true(fabs(T[2] - 2 * M_PI * sqrt((mt + 3) / Cx[14])) < 1e-9 * T[2]);
  assert_true(T[0] > 0 && T[5] > 0);
  /* Without a database there is no excitation: no RAO. */
  double complex X[6];
  assert_int_equal(hd_fd_rao(m, 0, 1.0, 0.0, X), HD_EINVAL);
  hd_model_free(m);
}

/* A hull with a disc spinning on a tilted hinge through its CM: the same as
 * the disc welded on (a fixed joint), less J a a^T in the rotational block;
 * the hinge moved off the disc's CM is refused (the disc would not be a
 * spinner). */
static const char *spinner_scene =
    "simulation: {dt: 0.01, duration: 1}\n"
    "environment: {rho: 1000, g: 9.81, water_depth: 50}\n"
    "bodies:\n"
    "  - name: hull\n"
    "    mass: 1000\n"
    "    center_of_mass: [0, 0, -1]\n"
    "    inertia: [100, 200, 300]\n"
    "    hydro: {reference_point: [0, 0, 0], stiffness: [0, 0, 30000, 40000, 50000, 0]}\n"
    "  - name: disc\n"
    "    mass: 50\n"
    "    center_of_mass: [1, 0, 3]\n"
    "    inertia: [40, 20, 20]\n"
    "joints:\n"
    "  - {name: shaft, type: %s, body1: hull, body2: disc, anchor: [1, 0, %g], axis: [1, 0, 0]}\n";

static void test_spinner(void **state) {
  (void)state;
  hd_model *spin = tu_model(spinner_scene, "hinge", 3.0), *weld = tu_model(spinner_scene, "fixed", 3.0);
  double Ms[36], Mw[36], Cs[36], Cw[36];
  assert_int_equal(hd_fd_system(spin, 0, 0.5, Ms, NULL, NULL, Cs), 0);
  assert_int_equal(hd_fd_system(weld, 0, 0.5, Mw, NULL, NULL, Cw), 0);
  for (int k = 0; k < 36; k++) {
    double want = Mw[k] - (k == 21 ? 40.0 : 0.0); /* roll: the disc's J about x */
    assert_true(fabs(Ms[k] - want) <= 1e-12 * (1 + fabs(want)));
    assert_true(Cs[k] == Cw[k]);
  }
  hd_model *off = tu_model(spinner_scene, "hinge", 3.5);
  assert_int_equal(hd_fd_system(off, 0, 0.5, Ms, NULL, NULL, NULL), HD_EINVAL);
  hd_model_free(spin), hd_model_free(weld), hd_model_free(off);
}

static void test_bad_input(void **state) {
  hd_model *m = tu_model("%s", two_body_scene);
  double M[36], T[6];
  double complex X[6];
  assert_int_equal(hd_fd_system(NULL, 0, 1, M, NULL, NULL, NULL), HD_EINVAL);
  assert_int_equal(hd_fd_system(m, 2, 1, M, NULL, NULL, NULL), HD_EINVAL);
  assert_int_equal(hd_fd_system(m, -1, 1, M, NULL, NULL, NULL), HD_EINVAL);
  assert_int_equal(hd_fd_system(m, 0, -1, M, NULL, NULL, NULL), HD_EINVAL);
  assert_int_equal(hd_fd_system(m, 0, NAN, M, NULL, NULL, NULL), HD_EINVAL);
  assert_int_equal(hd_fd_rao(m, 0, 0, 0, X), HD_EINVAL);
  assert_int_equal(hd_fd_rao(m, 0, 1, 0, NULL), HD_EINVAL);
  assert_int_equal(hd_fd_excitation(m, 0, 1, NAN, X), HD_EINVAL);
  assert_int_equal(hd_fd_natural_periods(m, 0, NULL), HD_EINVAL);
  assert_int_equal(hd_fd_natural_periods_coupled(NULL, 0, T), HD_EINVAL);
  hd_model_free(m);
  /* A grounded body has no free motion. */
  m = tu_model("simulation: {dt: 0.01, duration: 1}\nbodies:\n  - {name: b, mass: 1, inertia: [1, 1, 1], hydro: {stiffness: [1, 1, 1, 1, 1, 1]}}\n"
               "joints:\n  - {name: j, type: fixed, body1: world, body2: b}\n");
  assert_int_equal(hd_fd_system(m, 0, 1, M, NULL, NULL, NULL), HD_EINVAL);
  hd_model_free(m);
  double a, p;
  double t[4] = {0, 1, 2, 3};
  assert_int_equal(app_fit_sinusoid(t, t, 4, 1, 0, &a, &p, NULL, NULL, NULL), HD_EINVAL);
}

static char scene_path[1200];

static const char *barge_scene(void) {
  if (!tu_iti_wamit()) return NULL;
  snprintf(scene_path, sizeof scene_path, "%s/iti_barge_wamit.yaml", HD_TEST_SCENES);
  return scene_path;
}

static double angle_diff(double a, double b) {
  double d = a - b;
  while (d > M_PI) d -= 2 * M_PI;
  while (d <= -M_PI) d += 2 * M_PI;
  return d;
}

static void test_rao_time_vs_frequency(void **state) {
  const char *scene = barge_scene();
  if (!scene) return;
  /* The barge alone weighing its displacement (rho V = 6.15e6 kg), free. */
  const char *sets[] = {"bodies[0].mass=6.149e6"};
  char err[2048];
  hd_model *m = hd_model_load(scene, sets, 1, err, sizeof err);
  if (!m) fail_msg("%s", err);
  double Tn[6], Tc[6];
  assert_int_equal(hd_fd_natural_periods(m, 0, Tn), 0);
  assert_int_equal(hd_fd_natural_periods_coupled(m, 0, Tc), 0);
  printf("barge alone: natural periods heave %.3f s, pitch %.3f s (diagonal), %.3f s (coupled with surge)\n",
         Tn[2], Tn[4], Tc[4]);
  static const double periods[] = {5, 6, 7, 8, 9, 10, 12, 14, 17, 20, 25, 30};
  int np = (int)(sizeof periods / sizeof periods[0]);
  static const int dofs[3] = {0, 2, 4};
  double worst_amp = 0, worst_amp_res = 0, worst_ph = 0, t0 = wall();
  printf("   T(s)   surge FD/TD-1  ph diff   heave FD/TD-1  ph diff   pitch FD/TD-1  ph diff\n");
  for (int k = 0; k < np; k++) {
    double T = periods[k], w = 2 * M_PI / T;
    double complex X[6];
    assert_int_equal(hd_fd_rao(m, 0, w, 0.0, X), 0);
    app_rao_point p;
    int rc = app_rao_time_domain(scene, sets, 1, T, NULL, NULL, NULL, &p, err, sizeof err);
    if (rc) fail_msg("%s", err);
    printf("%7.2f", T);
    for (int q = 0; q < 3; q++) {
      int d = dofs[q];
      double rel = p.amp[d] / cabs(X[d]) - 1, dph = angle_diff(p.phase[d], carg(X[d])) * 180 / M_PI;
      /* Within 3 % of a resonance the response is steep in w: 5 %. */
      int near = 0;
      for (int r = 0; r < 6; r++)
        if ((Tn[r] > 0 && fabs(T / Tn[r] - 1) <= 0.03) || (Tc[r] > 0 && fabs(T / Tc[r] - 1) <= 0.03)) near = 1;
      printf("   %+12.2e %8.2f", rel, dph);
      if (near) worst_amp_res = fmax(worst_amp_res, fabs(rel));
      else worst_amp = fmax(worst_amp, fabs(rel));
      worst_ph = fmax(worst_ph, fabs(dph));
      assert_true(fabs(rel) < (near ? 0.05 : 0.02));
      assert_true(fabs(dph) < 5.0);
    }
    printf("\n");
  }
  printf("RAO agreement at %d periods: amplitude %.2e (bar 2 %%), near resonance %.2e (bar 5 %%), "
         "phase %.2f deg (bar 5); time-domain runs %.1f s wall\n",
         np, worst_amp, worst_amp_res, worst_ph, wall() - t0);
  hd_model_free(m);
}

/* Records one DOF of the platform's reference point during a free decay. */
static int decay_record(const char *scene, const char *init, double duration, int dof, double **t,
                        double **x) {
  const char *sets[2] = {init, NULL};
  char dur[64], err[2048];
  snprintf(dur, sizeof dur, "simulation.duration=%g", duration);
  sets[1] = dur;
  hd_model *m = hd_model_load(scene, sets, 2, err, sizeof err);
  if (!m) fail_msg("%s", err);
  hd_sim *s = tu_sim(m);
  int n = (int)lround(duration / m->dt);
  *t = malloc(sizeof(double) * n);
  *x = malloc(sizeof(double) * n);
  for (int i = 0; i < n; i++) {
    assert_int_equal(hd_sim_step(s), 0);
    double d[6];
    hd_sim_body_displacement(s, 0, d); /* the barge's frame origin is its reference point */
    (*t)[i] = hd_sim_time(s);
    (*x)[i] = d[dof];
  }
  hd_sim_destroy(s);
  hd_model_free(m);
  return n;
}

/* Damped period of DOF d alone in the time-domain model: the oscillatory
 * eigenvalue of x' = v, (M_dd + A_inf,dd) v' = -C_dd x - B_lin,dd v - c^T z,
 * z' = A_s z + b v, with (A_s, b, c) the fitted radiation state space of
 * the pair (d, d) -- the pole of -w^2 (M + A(w)) + i w B(w) + C with A and
 * B continued off the real axis as the fitted rational K(s) continues them. */
static double damped_period(const hd_model *m, int d, double T0) {
  const hd_linear_hydro *hy = &m->hydro[0];
  const hd_ss_pair *p = NULL;
  for (int k = 0; hy->rad && k < hy->rad->npair; k++)
    if (hy->rad->pair[k].i == d && hy->rad->pair[k].j == d) p = &hy->rad->pair[k];
  assert_non_null(p);
  double M[36], A[36], B[36], C[36];
  assert_int_equal(hd_fd_system(m, 0, INFINITY, M, A, B, C), 0);
  int n = p->order + 2;
  double *J = calloc((size_t)n * n, sizeof(double)), *wr = malloc(sizeof(double) * n), *wi = malloc(sizeof(double) * n);
  double mi = M[7 * d] + A[7 * d];
  J[1] = 1;
  J[n + 0] = -C[7 * d] / mi;
  J[n + 1] = -B[7 * d] / mi;
  for (int k = 0; k < p->order; k++) {
    J[n + 2 + k] = -p->c[k] / mi;
    J[(2 + k) * n + 1] = p->b[k];
    for (int l = 0; l < p->order; l++) J[(2 + k) * n + 2 + l] = p->A[k * p->order + l];
  }
  assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, J, n, wr, wi, NULL, n, NULL, n), 0);
  double w0 = 2 * M_PI / T0, best = INFINITY, wd = 0;
  for (int k = 0; k < n; k++)
    if (wi[k] > 0 && hypot(wr[k], wi[k] - w0) < best) {
      best = hypot(wr[k], wi[k] - w0);
      wd = wi[k];
    }
  free(J);
  free(wr);
  free(wi);
  return 2 * M_PI / wd;
}

static void test_decay_periods(void **state) {
  if (!tu_iti_wamit()) return;
  char scene[1200], err[512];
  snprintf(scene, sizeof scene, "%s/iti_barge_wamit_turbine.yaml", HD_TEST_SCENES);
  hd_model *m = hd_model_load(scene, NULL, 0, err, sizeof err);
  if (!m) fail_msg("%s", err);
  double Tn[6], Tc[6];
  assert_int_equal(hd_fd_natural_periods(m, 0, Tn), 0);
  assert_int_equal(hd_fd_natural_periods_coupled(m, 0, Tc), 0);
  static const struct {
    int dof;
    const char *init;
    double duration;
  } cases[2] = {{2, "bodies[0].initial_displacement=[0, 0, 0.5, 0, 0, 0]", 120},
                {4, "bodies[0].initial_displacement=[0, 0, 0, 0, 2, 0]", 300}};
  double t0 = wall();
  for (int c = 0; c < 2; c++) {
    int d = cases[c].dof;
    double *t, *x;
    int n = decay_record(scene, cases[c].init, cases[c].duration, d, &t, &x);
    app_decay_result r;
    app_decay_opts o = app_decay_default();
    o.have_offset = 1;
    o.offset = 0;
    if (app_decay_analyse(t, x, n, &o, &r, err, sizeof err)) fail_msg("%s", err);
    /* Damped estimate: zeta = B_ii / (2 w_n (M_ii + A_ii)) at w_n. */
    double M[36], A[36], B[36], wn = 2 * M_PI / Tc[d];
    assert_int_equal(hd_fd_system(m, 0, wn, M, A, B, NULL), 0);
    double zeta = B[7 * d] / (2 * wn * (M[7 * d] + A[7 * d])), Td = Tc[d] / sqrt(1 - zeta * zeta);
    printf("%s decay: measured %.4f s (%d cycles, zeta %.4f); natural period %.4f s diagonal, %.4f s "
           "coupled (decay %+.3f %%); constant-coefficient damped estimate %.4f s (zeta %.4f at w_n)\n",
           d == 2 ? "heave" : "pitch", r.period, r.cycles, r.zeta, Tn[d], Tc[d], 100 * (r.period / Tc[d] - 1), Td,
           zeta);
    /* The decay tool measures the damped period. Pitch (zeta ~ 0.01) is
     * within 0.01 % of its undamped coupled period. Heave is damped
     * strongly (zeta ~ 0.2) by frequency-dependent radiation: its period is
     * set by the complex pole, 1.2 % below the undamped root of
     * -w^2 (M + A(w)) + C = 0 (and 2.5 % below the constant-coefficient
     * estimate Td above, which ignores dA/dw and dB/dw). */
    if (d == 2) {
      double Tp = damped_period(m, d, Tc[d]);
      printf("  pole of the time-domain heave model (fitted radiation state space): damped period %.4f s "
             "(decay %+.3f %%)\n", Tp, 100 * (r.period / Tp - 1));
      /* Against the damped pole only: the undamped root is 1.16 % away,
       * which is physics (zeta 0.2), reported, not asserted. */
      assert_true(fabs(r.period / Tp - 1) < 0.01);
    } else {
      assert_true(fabs(r.period / Tc[d] - 1) < 0.01);
    }
    free(t);
    free(x);
  }
  printf("decay runs %.1f s wall\n", wall() - t0);
  hd_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_system_by_hand),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_spinner),
      cmocka_unit_test(test_rao_time_vs_frequency),
      cmocka_unit_test(test_decay_periods),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
