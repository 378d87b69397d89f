/* The BEM solver in water of finite depth (hd_bem_def.depth; Green function
 * hydro/bem/green_finite.c, incident wave cosh k0(z+h)/cosh k0h).
 *
 * Independent answers:
 *  - deep limit: depth 1e4 m reproduces the infinite-depth A, B, X (the
 *    seabed's influence there is below 1e-6);
 *  - energy (Newman 1962's far-field relation, valid in any depth):
 *      B_jj = k0 / (8 pi rho g Cg) int_0^2pi |X_j(beta)|^2 dbeta,
 *      Cg = (w / 2k0) (1 + 2 k0 h / sinh 2 k0 h),
 *    the damping from the hull pressure against the excitation's heading
 *    integral (24 headings), ITI barge at 2 m panels, w = 0.7 rad/s, depth
 *    15 and 10 m (k0 h 0.99 and 0.77): within 1 % (deep water, the same
 *    mesh: surge -1.2 %, so the residual is the discretisation's);
 *  - Haskind: the excitation from the diffraction solution against the one
 *    from the radiation potentials and the finite-depth incident wave, 0.5 %;
 *  - physics: heave added mass of the flat barge grows as the gap under it
 *    narrows (h = 30, 15, 10 m at 4 m draft), and the deeper the water the
 *    closer to the deep value;
 *  - a published value: the heave A33, B33 of a stepped cylinder in depth
 *    1.001 m by the matched eigenfunction expansion (OpenFLASH), within 3 %
 *    at 576 panels (2.1 %, -1.4 %; the error halves per factor 3 in panels);
 *  - bad input: a negative depth, a hull reaching the seabed, omega = 0 or
 *    infinity in finite depth. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>

#include <string.h>
#include <sys/stat.h>

#include "hydro/bem/bem_solver.h"
#include "test_cli_util.h"

static hd_mesh *barge(double ps) {
  hd_barge_def d;
  assert_int_equal(hd_barge_preset("iti", &d), 0);
  d.panel_size = ps;
  char err[256] = "";
  hd_mesh *m = hd_barge_mesh(&d, err, sizeof err);
  if (!m) printf("  %s\n", err);
  assert_non_null(m);
  return m;
}

static hd_bem_solver *make(const hd_mesh *m, double depth) {
  hd_bem_def def = hd_bem_default();
  def.depth = depth;
  def.ref[2] = -1.0;
  hd_bem_solver *s = NULL;
  char err[256] = "";
  int rc = hd_bem_solver_create(m, &def, &s, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
  return s;
}

#define NH 24

static void solve(const hd_bem_solver *s, double w, double A[36], double B[36],
                  double complex X[6 * NH], double complex Xh[6 * NH]) {
  double head[NH];
  for (int k = 0; k < NH; k++) head[k] = 2 * M_PI * k / NH;
  char err[256] = "";
  int rc = hd_bem_solver_solve(s, w, NH, head, A, B, X, NULL, Xh, NULL, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
}

static double kwave(double K, double h) {
  if (isinf(h)) return K;
  double k = K > 1 / h ? K : sqrt(K / h);
  for (int i = 0; i < 100; i++) k -= (k * tanh(k * h) - K) / (tanh(k * h) + k * h / pow(cosh(k * h), 2));
  return k;
}

/* Solve s1 and s0 at w; the largest differences of A, B, X (s1 - s0)
 * relative to s0's largest entry of each. */
static void compare(const hd_bem_solver *s1, const hd_bem_solver *s0, double w, double e[3]) {
  double A[2][36], B[2][36];
  double complex X[2][6 * NH], Xh[2][6 * NH];
  solve(s0, w, A[0], B[0], X[0], Xh[0]);
  solve(s1, w, A[1], B[1], X[1], Xh[1]);
  double sa = 0, sb = 0, sx = 0;
  e[0] = e[1] = e[2] = 0;
  for (int i = 0; i < 36; i++) {
    sa = fmax(sa, fabs(A[0][i]));
    sb = fmax(sb, fabs(B[0][i]));
  }
  for (int i = 0; i < 6 * NH; i++) sx = fmax(sx, cabs(X[0][i]));
  for (int i = 0; i < 36; i++) {
    e[0] = fmax(e[0], fabs(A[1][i] - A[0][i]) / sa);
    e[1] = fmax(e[1], fabs(B[1][i] - B[0][i]) / sb);
  }
  for (int i = 0; i < 6 * NH; i++) e[2] = fmax(e[2], cabs(X[1][i] - X[0][i]) / sx);
}

static void test_deep_limit(void **st) {
  (void)st;
  hd_mesh *m = barge(4.0);
  hd_bem_solver *sd = make(m, 0.0), *sf = make(m, 1e4);
  const double ws[2] = {0.35, 0.6}; /* K h = 125, 367 */
  for (int k = 0; k < 2; k++) {
    double e[3];
    compare(sf, sd, ws[k], e);
    printf("  w %.1f: depth 1e4 m vs deep: A %.1e, B %.1e, X %.1e (of the largest entry)\n", ws[k],
           e[0], e[1], e[2]);
    assert_true(e[0] < 1e-6 && e[1] < 1e-6 && e[2] < 1e-6);
  }
  hd_bem_solver_free(sd);
  hd_bem_solver_free(sf);
  hd_mesh_free(m);
}

/* The per-frequency table (green_finite_table.c) against the direct
 * evaluation of every pair (green_finite.c: the integral form, the series
 * beyond R = h/2) in the whole solve: A, B, X. */
static void test_table_vs_direct(void **st) {
  (void)st;
  hd_mesh *m = barge(4.0);
  const double hs[2] = {15.0, 150.0}, ws[2] = {0.4, 0.9};
  for (int c = 0; c < 2; c++) {
    hd_bem_solver *st_ = make(m, hs[c]), *sd = make(m, hs[c]);
    sd->depth_direct = 1;
    for (int k = 0; k < 2; k++) {
      double e[3];
      compare(st_, sd, ws[k], e);
      printf("  depth %g m, w %.1f: table against direct: A %.1e, B %.1e, X %.1e (of the largest)\n", hs[c],
             ws[k], e[0], e[1], e[2]);
      assert_true(e[0] < 1e-6 && e[1] < 1e-6 && e[2] < 1e-6);
    }
    hd_bem_solver_free(st_);
    hd_bem_solver_free(sd);
  }
  hd_mesh_free(m);
}

static void test_energy_haskind(void **st) {
  (void)st;
  hd_mesh *m = barge(2.0);
  const double hs[3] = {INFINITY, 15.0, 10.0}, w = 0.7, g = 9.81, rho = 1025;
  for (int c = 0; c < 3; c++) {
    hd_bem_solver *s = make(m, hs[c]);
    double A[36], B[36];
    double complex X[6 * NH], Xh[6 * NH];
    solve(s, w, A, B, X, Xh);
    double K = w * w / g, k0 = kwave(K, hs[c]);
    double cg = isinf(hs[c]) ? w / (2 * K) : w / (2 * k0) * (1 + 2 * k0 * hs[c] / sinh(2 * k0 * hs[c]));
    const int dofs[3] = {0, 2, 4};
    for (int d = 0; d < 3; d++) {
      int j = dofs[d];
      double sum = 0, eh = 0, sx = 0;
      for (int k = 0; k < NH; k++) sum += pow(cabs(X[6 * k + j]), 2) * 2 * M_PI / NH;
      for (int k = 0; k < NH; k++) sx = fmax(sx, cabs(X[6 * k + j]));
      for (int k = 0; k < NH; k++) eh = fmax(eh, cabs(X[6 * k + j] - Xh[6 * k + j]) / sx);
      double Bff = k0 / (8 * M_PI * rho * g * cg) * sum;
      double e = Bff / B[7 * j] - 1;
      printf("  depth %g m (k0 h %.2f), DOF %d: B %.5g, far field %.5g (%+.2f %%); Haskind %.1e\n",
             hs[c], k0 * hs[c], j + 1, B[7 * j], Bff, 100 * e, eh);
      /* the mesh's own residual: 1.2 % in deep-water surge at 2 m panels */
      assert_true(fabs(e) < (isinf(hs[c]) ? 0.015 : 0.01));
      assert_true(eh < 0.005);
    }
    hd_bem_solver_free(s);
  }
  hd_mesh_free(m);
}

static void test_depth_trend(void **st) {
  (void)st;
  hd_mesh *m = barge(4.0);
  const double hs[4] = {INFINITY, 30.0, 15.0, 10.0}, w = 0.5;
  double a33[4];
  for (int c = 0; c < 4; c++) {
    hd_bem_solver *s = make(m, hs[c]);
    double A[36], B[36];
    char err[256] = "";
    assert_int_equal(hd_bem_solver_solve(s, w, 0, NULL, A, B, NULL, NULL, NULL, NULL, err, sizeof err), 0);
    a33[c] = A[14];
    printf("  depth %g m: A11 %.5g, A33 %.5g, B11 %.5g, B33 %.5g\n", hs[c], A[0], A[14], B[0], B[14]);
    hd_bem_solver_free(s);
  }
  /* the squeeze under the flat bottom: A33 grows as the gap (26, 11, 6 m)
   * closes (between deep water and 30 m it may dip: not asserted) */
  for (int c = 2; c < 4; c++) assert_true(a33[c] > a33[c - 1]);
  hd_mesh_free(m);
}

static void test_bad_input(void **st) {
  (void)st;
  hd_mesh *m = barge(4.0);
  hd_bem_def def = hd_bem_default();
  hd_bem_solver *s = NULL;
  char err[256] = "";
  def.depth = -5;
  assert_int_equal(hd_bem_solver_create(m, &def, &s, err, sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  def.depth = NAN;
  assert_int_equal(hd_bem_solver_create(m, &def, &s, err, sizeof err), HD_EINVAL);
  def.depth = 3.0; /* the barge's draft is 4 m */
  assert_int_equal(hd_bem_solver_create(m, &def, &s, err, sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  assert_null(s);
  s = make(m, 20.0);
  double A[36];
  assert_int_equal(hd_bem_solver_solve(s, 0.0, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err, sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  assert_int_equal(hd_bem_solver_solve(s, INFINITY, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err, sizeof err), HD_EINVAL);
  hd_bem_solver_free(s);
  hd_mesh_free(m);
}

/* A quadrilateral into the soup, ordered so its normal points along out. */
static void soup_quad(double *xyz, int *nv, int *np, double p[4][3], const double out[3]) {
  double a[3], b[3];
  for (int c = 0; c < 3; c++) {
    a[c] = p[2][c] - p[0][c];
    b[c] = p[3][c] - p[1][c];
  }
  double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  int flip = n[0] * out[0] + n[1] * out[1] + n[2] * out[2] < 0;
  for (int k = 0; k < 4; k++)
    for (int c = 0; c < 3; c++) xyz[12 * *np + 3 * k + c] = p[flip ? 3 - k : k][c];
  nv[(*np)++] = 4;
}

/* The surface of revolution of the segment (r0, z0)-(r1, z1): nt x n quads,
 * normals radial (radial) or down. */
static void soup_ring(double *xyz, int *nv, int *np, int nt, double r0, double z0, double r1,
                      double z1, int n, int radial) {
  for (int i = 0; i < nt; i++)
    for (int j = 0; j < n; j++) {
      double t0 = 2 * M_PI * i / nt, t1 = 2 * M_PI * (i + 1) / nt;
      double ra = r0 + (r1 - r0) * j / n, rb = r0 + (r1 - r0) * (j + 1) / n;
      double za = z0 + (z1 - z0) * j / n, zb = z0 + (z1 - z0) * (j + 1) / n;
      double p[4][3] = {{ra * cos(t0), ra * sin(t0), za}, {ra * cos(t1), ra * sin(t1), za},
                        {rb * cos(t1), rb * sin(t1), zb}, {rb * cos(t0), rb * sin(t0), zb}};
      double tm = 0.5 * (t0 + t1);
      double out[3] = {radial ? cos(tm) : 0, radial ? sin(tm) : 0, radial ? 0 : -1};
      soup_quad(xyz, nv, np, p, out);
    }
}

/* A published finite-depth value: the stepped cylinder of the OpenFLASH
 * project's comparison of its matched eigenfunction expansion (MEEM, 100
 * coefficients per region) with Capytaine (github.com/symbiotic-engineering/
 * OpenFLASH, "config0"): radius 1 m to draft 0.25 m with radius 0.5 m to
 * draft 0.5 m, depth h = 1.001 m, k0 = 1 1/m, rho 1023, g 9.81, heave:
 * MEEM A33 = 1600.79 kg, B33 = 3222.35 kg/s (Capytaine, 6750 panels:
 * 1586.35, 3188.92). 576 panels here; measured once with 1728 panels
 * (not a test, 12 s): 1615.89, 3201.78 (+0.94 %, -0.64 %), and the
 * extrapolation to zero panel size (second order) 1606.7, 3213.7 (+0.37 %,
 * -0.27 %). */
static void test_stepped_cylinder(void **st) {
  (void)st;
  int nt = 48, np = 0;
  double *xyz = calloc(12 * 600, sizeof *xyz);
  int *nv = calloc(600, sizeof *nv);
  assert_non_null(xyz);
  assert_non_null(nv);
  soup_ring(xyz, nv, &np, nt, 1.0, 0.0, 1.0, -0.25, 2, 1);
  soup_ring(xyz, nv, &np, nt, 1.0, -0.25, 0.5, -0.25, 4, 0);
  soup_ring(xyz, nv, &np, nt, 0.5, -0.25, 0.5, -0.5, 2, 1);
  soup_ring(xyz, nv, &np, nt, 0.5, -0.5, 0.0, -0.5, 4, 0);
  char err[256] = "";
  hd_mesh *m = hd_mesh_from_panels(np, xyz, nv, 1e-9, 0, err, sizeof err);
  if (!m) printf("  %s\n", err);
  assert_non_null(m);
  free(xyz);
  free(nv);
  hd_bem_def def = hd_bem_default();
  def.rho = 1023;
  def.g = 9.81;
  def.depth = 1.001;
  hd_bem_solver *s = NULL;
  assert_int_equal(hd_bem_solver_create(m, &def, &s, err, sizeof err), 0);
  double w = sqrt(9.81 * 1.0 * tanh(1.0 * 1.001)), A[36], B[36];
  assert_int_equal(hd_bem_solver_solve(s, w, 0, NULL, A, B, NULL, NULL, NULL, NULL, err, sizeof err), 0);
  double ea = A[14] / 1600.79 - 1, eb = B[14] / 3222.35 - 1;
  printf("  stepped cylinder, %d panels, k0 h = 1.001: A33 %.2f (MEEM 1600.79, %+.2f %%), B33 %.2f "
         "(3222.35, %+.2f %%)\n", np, A[14], 100 * ea, B[14], 100 * eb);
  /* 576 panels: about 2 % (the error halves per factor 3 in panels, above) */
  assert_true(fabs(ea) < 0.03 && fabs(eb) < 0.03);
  hd_bem_solver_free(s);
  hd_mesh_free(m);
}

/* hydrode bem --depth: the .1 file has the solver's A33, B33 (digits 7) and
 * no A(0), A(inf) lines; a negative depth is an input error. */
static void test_cli(void **st) {
  (void)st;
  char dir[4096], args[8192], path[4200];
  snprintf(dir, sizeof dir, "%s/test_bem_depth_cli", HD_BUILD_DIR);
  mkdir(dir, 0777);
  snprintf(args, sizeof args,
           "bem barge:iti --panel-size 4 --no-lid --periods 9 --depth 15 --threads 1 -q -o '%s/d15'",
           dir);
  cli_result r = run_cli(dir, args);
  if (r.code) printf("  %s\n", r.err);
  assert_int_equal(r.code, 0);
  result_free(&r);
  snprintf(path, sizeof path, "%s/d15.1", dir);
  char *txt = slurp(path);
  hd_mesh *m = barge(4.0);
  hd_bem_def def = hd_bem_default();
  def.depth = 15.0;
  hd_bem_solver *s = NULL;
  char err[256] = "";
  assert_int_equal(hd_bem_solver_create(m, &def, &s, err, sizeof err), 0);
  double A[36], B[36], w = 2 * M_PI / 9;
  assert_int_equal(hd_bem_solver_solve(s, w, 0, NULL, A, B, NULL, NULL, NULL, NULL, err, sizeof err), 0);
  int n = 0, found = 0;
  for (char *line = strtok(txt, "\n"); line; line = strtok(NULL, "\n")) {
    double per, a, b;
    int i, j;
    int k = sscanf(line, "%lf %d %d %lf %lf", &per, &i, &j, &a, &b);
    assert_true(k >= 4);
    assert_true(per > 0); /* no -1 (w = 0) or 0 (infinity) lines */
    n++;
    if (i == 3 && j == 3) {
      found = 1;
      printf("  CLI A33 %.7g B33 %.7g, solver %.7g %.7g\n", a * 1025, b * 1025 * w, A[14], B[14]);
      assert_true(fabs(a * 1025 / A[14] - 1) < 1e-6);
      assert_true(fabs(b * 1025 * w / B[14] - 1) < 1e-6);
    }
  }
  assert_true(found && n > 0);
  free(txt);
  hd_bem_solver_free(s);
  hd_mesh_free(m);
  snprintf(args, sizeof args, "bem barge:iti --panel-size 4 --periods 9 --depth -3 -q -o '%s/bad'", dir);
  r = run_cli(dir, args);
  printf("  --depth -3: exit %d, %s", r.code, r.err);
  assert_true(r.code != 0);
  assert_non_null(strstr(r.err, "depth"));
  result_free(&r);
}

int main(void) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_deep_limit),
      cmocka_unit_test(test_table_vs_direct),
      cmocka_unit_test(test_energy_haskind),
      cmocka_unit_test(test_depth_trend),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_cli),
      cmocka_unit_test(test_stepped_cylinder),
  };
  return cmocka_run_group_tests(t, NULL, NULL);
}
