/* The reusable BEM solver (hydro/bem/bem_solver.c) and its symmetry planes
 * (hydro/bem/bem_symmetry.c).
 *
 * Independent answers:
 *  - symmetric against full solve: the parity systems must reproduce the
 *    solution of the whole mesh (a second formulation of the same discrete
 *    problem) to rounding, 1e-9 relative, for A, B, X at two headings and the
 *    potentials, with and without lid panels, with the moment reference point
 *    off the planes (so no DOF has a pure parity), and on a mesh with panels
 *    across the planes (the `iti` barge at 4 m panels: a moonpool edge at
 *    +-5 m puts a panel across x = 0);
 *  - detection: a mesh shifted off y = 0 keeps only the plane x = 0;
 *  - concurrency: solves on one solver from two threads give bit-identical
 *    results to the same solves in sequence;
 *  - bad input: every public function with NULL / bad arguments. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>

/* A barge preset at panel size h; with lid, the interior waterplane of the
 * closed box preset is covered by an n x n grid of panels in z = 0. */
static hd_mesh *barge(const char *preset, double h, int lid) {
  hd_barge_def d;
  assert_int_equal(hd_barge_preset(preset, &d), 0);
  d.panel_size = h;
  char err[256] = "";
  hd_mesh *m = hd_barge_mesh(&d, err, sizeof err);
  if (!m) printf("  %s\n", err);
  assert_non_null(m);
  if (!lid) return m;
  int n = (int)ceil(d.width / h - 1e-9), np = m->npanel + n * n;
  double *xyz = calloc((size_t)np * 12, sizeof *xyz);
  int *nv = calloc((size_t)np, sizeof *nv);
  assert_non_null(xyz);
  assert_non_null(nv);
  for (int p = 0; p < m->npanel; p++) {
    nv[p] = hd_mesh_panel_nv(m, p);
    for (int k = 0; k < nv[p]; k++) {
      int v = m->v[4 * p + k];
      xyz[12 * p + 3 * k] = m->x[v];
      xyz[12 * p + 3 * k + 1] = m->y[v];
      xyz[12 * p + 3 * k + 2] = m->z[v];
    }
  }
  double W = d.width, L = d.length;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      int p = m->npanel + i * n + j;
      const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
      for (int k = 0; k < 4; k++) {
        xyz[12 * p + 3 * k] = -W / 2 + W * (i + di[k]) / n;
        xyz[12 * p + 3 * k + 1] = -L / 2 + L * (j + dj[k]) / n;
      }
      nv[p] = 4;
    }
  hd_mesh *ml = hd_mesh_from_panels(np, xyz, nv, 1e-9, 0, err, sizeof err);
  if (!ml) printf("  %s\n", err);
  assert_non_null(ml);
  free(xyz);
  free(nv);
  hd_mesh_free(m);
  return ml;
}

static double maxabs(const double *a, int n) {
  double s = 0;
  for (int k = 0; k < n; k++) s = fmax(s, fabs(a[k]));
  return s;
}

typedef struct out {
  double A[36], B[36];
  double complex X[12], Xfk[12], Xh[12];
  double complex *phi;
} out;

static void solve(const hd_bem_solver *s, int npanel, double w, out *o) {
  const double head[2] = {0.3, 2.0};
  o->phi = malloc(sizeof *o->phi * 6 * (size_t)npanel);
  assert_non_null(o->phi);
  char err[256] = "";
  int rc = hd_bem_solver_solve(s, w, 2, head, o->A, o->B, o->X, o->Xfk, o->Xh, o->phi, err,
                               sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
}

static hd_bem_solver *make(const hd_mesh *m, int sym, hd_bem_info *info) {
  hd_bem_def def = hd_bem_default();
  def.ref[0] = 1.5;
  def.ref[1] = -0.7;
  def.ref[2] = -1.0;
  def.symmetry = sym;
  hd_bem_solver *s = NULL;
  char err[256] = "";
  int rc = hd_bem_solver_create(m, &def, &s, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
  assert_int_equal(hd_bem_solver_info(s, 2, info), 0);
  return s;
}

static void compare(const char *preset, double h, int lid) {
  hd_mesh *m = barge(preset, h, lid);
  hd_bem_info is, ifull;
  hd_bem_solver *ss = make(m, 1, &is), *sf = make(m, 0, &ifull);
  printf("  %s, %.0f m panels%s: %d wetted + %d lid panels; symmetric: %d systems of %d "
         "unknowns, full: 1 of %d\n", preset, h, lid ? ", lid" : "", is.npanel, is.nlid,
         is.nsystem, is.nunknown, ifull.nunknown);
  assert_int_equal(is.symmetry, HD_BEM_SYM_X | HD_BEM_SYM_Y);
  assert_int_equal(is.nsystem, 4);
  assert_int_equal(ifull.symmetry, 0);
  assert_int_equal(ifull.nunknown, is.npanel + is.nlid);
  assert_true(is.bytes_shared < ifull.bytes_shared);
  assert_true(is.bytes_per_solve < ifull.bytes_per_solve / 2);
  if (lid) assert_true(is.nlid > 0);
  const double ws[4] = {0.0, INFINITY, 0.55, 0.9};
  double worst = 0;
  for (int k = 0; k < 4; k++) {
    out a, b;
    double w = ws[k];
    if (w == 0 || isinf(w)) { /* the limits: radiation only */
      char err[256] = "";
      a.phi = malloc(sizeof *a.phi * 6 * (size_t)m->npanel);
      b.phi = malloc(sizeof *b.phi * 6 * (size_t)m->npanel);
      assert_int_equal(hd_bem_solver_solve(ss, w, 0, NULL, a.A, a.B, NULL, NULL, NULL, a.phi, err,
                                           sizeof err), 0);
      assert_int_equal(hd_bem_solver_solve(sf, w, 0, NULL, b.A, b.B, NULL, NULL, NULL, b.phi, err,
                                           sizeof err), 0);
      memset(a.X, 0, sizeof a.X);
      memcpy(b.X, a.X, sizeof a.X);
      memcpy(a.Xfk, a.X, sizeof a.X);
      memcpy(b.Xfk, a.X, sizeof a.X);
      memcpy(a.Xh, a.X, sizeof a.X);
      memcpy(b.Xh, a.X, sizeof a.X);
    } else {
      solve(ss, m->npanel, w, &a);
      solve(sf, m->npanel, w, &b);
    }
    double dA[36], dB[36];
    for (int i = 0; i < 36; i++) {
      dA[i] = a.A[i] - b.A[i];
      dB[i] = a.B[i] - b.B[i];
    }
    double eA = maxabs(dA, 36) / maxabs(b.A, 36);
    double eB = w > 0 && !isinf(w) ? maxabs(dB, 36) / maxabs(b.B, 36) : maxabs(dB, 36);
    double eX = 0, sX = 0, eP = 0, sP = 0;
    for (int i = 0; i < 12; i++) {
      sX = fmax(sX, cabs(b.X[i]));
      eX = fmax(eX, fmax(cabs(a.X[i] - b.X[i]), fmax(cabs(a.Xfk[i] - b.Xfk[i]), cabs(a.Xh[i] - b.Xh[i]))));
    }
    if (sX > 0) eX /= sX;
    for (size_t i = 0; i < 6 * (size_t)m->npanel; i++) {
      sP = fmax(sP, cabs(b.phi[i]));
      eP = fmax(eP, cabs(a.phi[i] - b.phi[i]));
    }
    eP /= sP;
    printf("    w %.2f: symmetric vs full, max relative difference A %.1e, B %.1e, X %.1e, phi "
           "%.1e\n", w, eA, eB, eX, eP);
    worst = fmax(worst, fmax(fmax(eA, eB), fmax(eX, eP)));
    /* the reference point off the planes couples every DOF: all of A is alive */
    assert_true(fabs(b.A[6 * 0 + 4]) > 1e-3 * maxabs(b.A, 36));
    free(a.phi);
    free(b.phi);
  }
  assert_true(worst < 1e-9);
  hd_bem_solver_free(ss);
  hd_bem_solver_free(sf);
  hd_mesh_free(m);
}

static void test_symmetric_box(void **state) {
  (void)state;
  compare("box", 4.0, 0);
  compare("box", 4.0, 1);
}

static void test_symmetric_iti(void **state) {
  (void)state;
  compare("iti", 4.0, 0);
}

static void test_one_plane(void **state) {
  (void)state;
  hd_mesh *m = barge("box", 5.0, 0);
  for (int v = 0; v < m->nvert; v++) m->y[v] += 1.0;
  hd_bem_info info;
  hd_bem_solver *s = make(m, 1, &info);
  printf("  box shifted 1 m along y: symmetry %d, %d systems of %d\n", info.symmetry, info.nsystem,
         info.nunknown);
  assert_int_equal(info.symmetry, HD_BEM_SYM_X);
  assert_int_equal(info.nsystem, 2);
  hd_bem_solver_free(s);
  hd_mesh_free(m);
}

typedef struct job {
  const hd_bem_solver *s;
  int npanel;
  double w;
  out o;
} job;

static void *run_job(void *arg) {
  job *j = arg;
  const double head[2] = {0.3, 2.0};
  j->o.phi = malloc(sizeof *j->o.phi * 6 * (size_t)j->npanel);
  if (!j->o.phi) return NULL;
  if (hd_bem_solver_solve(j->s, j->w, 2, head, j->o.A, j->o.B, j->o.X, j->o.Xfk, j->o.Xh,
                          j->o.phi, NULL, 0)) {
    free(j->o.phi);
    j->o.phi = NULL;
  }
  return NULL;
}

static void test_threads(void **state) {
  (void)state;
  hd_mesh *m = barge("box", 4.0, 1);
  hd_bem_info info;
  hd_bem_solver *s = make(m, 1, &info);
  job j[2] = {{.s = s, .npanel = m->npanel, .w = 0.5}, {.s = s, .npanel = m->npanel, .w = 0.8}};
  pthread_t t[2];
  for (int k = 0; k < 2; k++) assert_int_equal(pthread_create(&t[k], NULL, run_job, &j[k]), 0);
  for (int k = 0; k < 2; k++) assert_int_equal(pthread_join(t[k], NULL), 0);
  for (int k = 0; k < 2; k++) {
    assert_non_null(j[k].o.phi);
    out ref;
    solve(s, m->npanel, j[k].w, &ref);
    assert_memory_equal(ref.A, j[k].o.A, sizeof ref.A);
    assert_memory_equal(ref.B, j[k].o.B, sizeof ref.B);
    assert_memory_equal(ref.X, j[k].o.X, sizeof ref.X);
    assert_memory_equal(ref.phi, j[k].o.phi, sizeof *ref.phi * 6 * (size_t)m->npanel);
    free(ref.phi);
    free(j[k].o.phi);
  }
  printf("  two threads on one solver: results identical to the sequential solves\n");
  hd_bem_solver_free(s);
  hd_mesh_free(m);
}

static void test_bad_input(void **state) {
  (void)state;
  char err[256] = "";
  hd_bem_def def = hd_bem_default();
  hd_bem_solver *s = NULL;
  assert_int_equal(hd_bem_solver_create(NULL, &def, &s, err, sizeof err), HD_EINVAL);
  assert_null(s);
  hd_mesh *m = barge("box", 8.0, 0);
  assert_int_equal(hd_bem_solver_create(m, NULL, &s, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_solver_create(m, &def, NULL, err, sizeof err), HD_EINVAL);
  def.rho = -1;
  assert_int_equal(hd_bem_solver_create(m, &def, &s, err, sizeof err), HD_EINVAL);
  def = hd_bem_default();
  assert_int_equal(hd_bem_solver_create(m, &def, &s, err, sizeof err), 0);
  double A[36], head[1] = {0};
  double complex X[6];
  assert_int_equal(hd_bem_solver_solve(NULL, 1.0, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_solver_solve(s, -1.0, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_solver_solve(s, NAN, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_solver_solve(s, 0.0, 1, head, A, NULL, X, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  assert_non_null(strstr(err, "excitation needs"));
  assert_int_equal(hd_bem_solver_solve(s, INFINITY, 1, head, A, NULL, X, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_solver_solve(s, 1.0, 1, NULL, A, NULL, X, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  head[0] = NAN;
  assert_int_equal(hd_bem_solver_solve(s, 1.0, 1, head, A, NULL, X, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  /* everything NULL is allowed (nothing to do but the solve) */
  assert_int_equal(hd_bem_solver_solve(s, 1.0, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, err,
                                       sizeof err), 0);
  hd_bem_info info;
  assert_int_equal(hd_bem_solver_info(NULL, 0, &info), HD_EINVAL);
  assert_int_equal(hd_bem_solver_info(s, 0, NULL), HD_EINVAL);
  assert_int_equal(hd_bem_solver_info(s, -1, &info), HD_EINVAL);
  hd_bem_solver_free(s);
  hd_bem_solver_free(NULL);
  hd_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_symmetric_box),
      cmocka_unit_test(test_symmetric_iti),
      cmocka_unit_test(test_one_plane),
      cmocka_unit_test(test_threads),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
