/* Sloped panels (issue 17): the tapered cylinder R 3.25 m to z = -4 m, a
 * cone out to R 4.7 m at z = -12 m, R 4.7 m to the keel at z = -40 m.
 *
 * Independent answers:
 *  - the same body whose coordinates a file kept to 6 significant digits
 *    (C's %g) is the same body to 1e-6: its A, B, X must be those of the
 *    exact mesh to about that, and its symmetry planes found. Before the fix
 *    in hydro/bem/bem_solver.c (flatten_panel) the rounded mesh gave A11(0)
 *    = 6951 x rho against 2258 x rho and no symmetry: the cone's rounded
 *    quadrilaterals are warped by ~1e-7, their centroids off their own
 *    plane, and their solid angle seen from it +-2 pi instead of 0;
 *  - strip theory: A11 is about rho times the displaced volume (2449 m^3)
 *    for this slender body (the ends take some away);
 *  - the parity decomposition against the full system (the same discrete
 *    problem: round-off);
 *  - convergence: three graded meshes (panel size 2, 1.5, 1 m, 24, 32, 48
 *    sectors) and their Richardson limit with the observed order, at five
 *    frequencies;
 *  - an independently meshed stepped approximation of the cone (2, 4, 8
 *    steps of the same volume per step, vertical and horizontal panels
 *    only): as the steps shrink its A tends to the tapered body's. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>

#include "hydro/bem/hull_util.h"

#define RHO 1025.0
#define G 9.81
#define TAPER "3.25,0/3.25,-4/4.7,-12/4.7,-40"


/* The largest difference of the 6 x 6 a and b, |a_ij - b_ij| / sqrt(d_i d_j)
 * with d_i = |b_ii| (surge's where b_ii is 0: yaw of a body of revolution). */
static double mat_diff(const double *a, const double *b) {
  double e = 0;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double di = fmax(fabs(b[7 * i]), fabs(b[0])), dj = fmax(fabs(b[7 * j]), fabs(b[0]));
      if (di * dj > 0) e = fmax(e, fabs(a[6 * i + j] - b[6 * i + j]) / sqrt(di * dj));
    }
  return e;
}

static double vec_diff(const double complex *a, const double complex *b, int n) {
  double e = 0, sc = 0;
  for (int k = 0; k < n; k++) sc = fmax(sc, cabs(b[k]));
  for (int k = 0; k < n; k++) e = fmax(e, cabs(a[k] - b[k]) / sc);
  return e;
}

/* The mesh written with %g and read back. */
static void six_digits(hd_mesh *m) {
  double *c[3] = {m->x, m->y, m->z};
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < m->nvert; i++) {
      char buf[64];
      snprintf(buf, sizeof buf, "%g", c[k][i]);
      c[k][i] = strtod(buf, NULL);
    }
}

static void test_six_digits(void **st) {
  (void)st;
  hd_mesh *exact = tu_revolve(TAPER, 2, 24, 1, 0, NULL), *file = tu_revolve(TAPER, 2, 24, 1, 0, NULL);
  six_digits(file);
  hd_bem_solver *se = tu_bem_solver(exact, RHO, G, INFINITY, 0, 1), *sf = tu_bem_solver(file, RHO, G, INFINITY, 0, 1);
  hd_bem_info ie, inf;
  hd_bem_solver_info(se, 0, &ie);
  hd_bem_solver_info(sf, 0, &inf);
  printf("tapered cylinder, %d panels: symmetry %d exact, %d from 6 digits\n", exact->npanel,
         ie.symmetry, inf.symmetry);
  assert_int_equal(ie.symmetry, HD_BEM_SYM_X | HD_BEM_SYM_Y);
  assert_int_equal(inf.symmetry, HD_BEM_SYM_X | HD_BEM_SYM_Y);
  char err[256];
  double w[3] = {0, 0.6, INFINITY}, head[2] = {0, 0.5};
  for (int k = 0; k < 3; k++) {
    double Ae[36], Be[36], Af[36], Bf[36];
    double complex Xe[12], Xf[12];
    int nh = isfinite(w[k]) && w[k] > 0 ? 2 : 0;
    assert_int_equal(hd_bem_solver_solve(se, w[k], nh, head, Ae, Be, nh ? Xe : NULL, NULL, NULL, NULL, err, sizeof err), 0);
    assert_int_equal(hd_bem_solver_solve(sf, w[k], nh, head, Af, Bf, nh ? Xf : NULL, NULL, NULL, NULL, err, sizeof err), 0);
    double eA = mat_diff(Af, Ae), eB = nh ? mat_diff(Bf, Be) : 0, eX = nh ? vec_diff(Xf, Xe, 12) : 0;
    printf("  w %4.2f: A11 %.1f x rho (6 digits %.1f), A difference %.1e, B %.1e, X %.1e\n", w[k],
           Ae[0] / RHO, Af[0] / RHO, eA, eB, eX);
    assert_true(eA < 1e-4 && eB < 1e-4 && eX < 1e-4);
    if (k == 0) { /* strip theory: rho V, the ends take some 8 % away */
      hd_mesh_hydrostatics hs;
      hd_mesh_hydrostatics_compute(exact, RHO, G, NULL, 0, NULL, &hs);
      printf("  A11(0) / (rho V) = %.3f (V %.1f m^3)\n", Ae[0] / (RHO * hs.volume), hs.volume);
      assert_true(fabs(Ae[0] / (RHO * hs.volume) - 1) < 0.12);
    }
  }
  hd_bem_solver_free(se);
  hd_bem_solver_free(sf);
  hd_mesh_free(exact);
  hd_mesh_free(file);
}

/* Symmetric = full, graded mesh with its lid, two headings. */
static void test_parity_vs_full(void **st) {
  (void)st;
  hd_mesh *m = tu_revolve(TAPER, 2, 24, 0.1, 1, NULL);
  hd_bem_solver *s4 = tu_bem_solver(m, RHO, G, INFINITY, 1, 1), *s1 = tu_bem_solver(m, RHO, G, INFINITY, 1, 0);
  hd_bem_info i4, i1;
  hd_bem_solver_info(s4, 2, &i4);
  hd_bem_solver_info(s1, 2, &i1);
  assert_int_equal(i4.nsystem, 4);
  assert_int_equal(i1.nsystem, 1);
  printf("tapered, graded, lid: %d wetted + %d lid panels; 4 systems of %d against 1 of %d\n", i4.npanel,
         i4.nlid, i4.nunknown, i1.nunknown);
  double w[3] = {0, 0.9, INFINITY}, head[2] = {0.3, 2.0};
  int np = m->npanel;
  double complex *p4 = malloc(sizeof *p4 * 6 * np), *p1 = malloc(sizeof *p1 * 6 * np);
  char err[256];
  for (int k = 0; k < 3; k++) {
    int nh = k == 1 ? 2 : 0;
    double A4[36], B4[36], A1[36], B1[36];
    double complex X4[3][12], X1[3][12];
    assert_int_equal(hd_bem_solver_solve(s4, w[k], nh, head, A4, B4, nh ? X4[0] : NULL, nh ? X4[1] : NULL,
                                         nh ? X4[2] : NULL, p4, err, sizeof err), 0);
    assert_int_equal(hd_bem_solver_solve(s1, w[k], nh, head, A1, B1, nh ? X1[0] : NULL, nh ? X1[1] : NULL,
                                         nh ? X1[2] : NULL, p1, err, sizeof err), 0);
    double e = fmax(mat_diff(A4, A1), nh ? mat_diff(B4, B1) : 0);
    for (int j = 0; j < 3 && nh; j++) e = fmax(e, vec_diff(X4[j], X1[j], 12));
    e = fmax(e, vec_diff(p4, p1, 6 * np));
    printf("  w %4.2f: parity against full %.1e\n", w[k], e);
    assert_true(e < 1e-12);
  }
  free(p4);
  free(p1);
  hd_bem_solver_free(s4);
  hd_bem_solver_free(s1);
  hd_mesh_free(m);
}

/* X(h) = X0 + C h^p through three (h, X): the observed p from the ratio of
 * the two differences (bisection in 0.2 .. 6; 0.2 when the differences change
 * sign, i.e. the values are converged to round-off of the discretisation),
 * and X0 from the two finest with p limited to 1 .. 4: the orders this solver
 * shows (1 at a sharp edge with uniform rows, 2 on smooth or graded hulls),
 * so that a smaller observed order, which a pair of nearly equal values
 * gives, makes the limit more conservative, not less. */
static void richardson(const double h[3], const double X[3], double *p, double *X0) {
  double d1 = X[0] - X[1], d2 = X[1] - X[2], lo = 0.2, hi = 6;
  if (d1 * d2 > 0) {
    double r = d1 / d2;
    for (int it = 0; it < 200; it++) {
      double q = 0.5 * (lo + hi);
      double f = (pow(h[0], q) - pow(h[1], q)) / (pow(h[1], q) - pow(h[2], q));
      if (f < r) lo = q;
      else hi = q;
    }
  } else {
    hi = lo;
  }
  *p = 0.5 * (lo + hi);
  double q = fmin(fmax(*p, 1), 4);
  *X0 = X[2] - d2 * pow(h[2], q) / (pow(h[1], q) - pow(h[2], q));
}

static void test_convergence(void **st) {
  (void)st;
  const double h[3] = {2, 1.5, 1}, w[5] = {0.3, 0.6, 0.9, 1.2, 1.5};
  const int ns[3] = {24, 32, 48}, dof[3] = {0, 2, 4};
  double A[3][5][3], B[3][5][3];
  char err[256];
  for (int m = 0; m < 3; m++) {
    hd_mesh *mesh = tu_revolve(TAPER, h[m], ns[m], 0.1, 0, NULL);
    hd_bem_solver *s = tu_bem_solver(mesh, RHO, G, INFINITY, 0, 1);
    printf("tapered, graded, panel size %.1f m: %d panels\n", h[m], mesh->npanel);
    for (int k = 0; k < 5; k++) {
      double a[36], b[36];
      assert_int_equal(hd_bem_solver_solve(s, w[k], 0, NULL, a, b, NULL, NULL, NULL, NULL, err, sizeof err), 0);
      for (int j = 0; j < 3; j++) {
        A[m][k][j] = a[7 * dof[j]];
        B[m][k][j] = b[7 * dof[j]];
      }
    }
    hd_bem_solver_free(s);
    hd_mesh_free(mesh);
  }
  static const char *name[3] = {"A11", "A33", "A55"};
  printf("  w     coefficient   h = 2        1.5          1            limit        order  1 m vs limit  (B at 1 m vs 1.5 m)\n");
  double worst = 0;
  for (int k = 0; k < 5; k++)
    for (int j = 0; j < 3; j++) {
      double X[3] = {A[0][k][j], A[1][k][j], A[2][k][j]}, p, X0;
      richardson(h, X, &p, &X0);
      double e = X[2] / X0 - 1;
      printf("  %.1f   %s  %12.6e %12.6e %12.6e %12.6e  %5.2f  %+.3f %%  (B %+.2f %%)\n", w[k], name[j], X[0],
             X[1], X[2], X0, p, 100 * e, 100 * (B[2][k][j] / B[1][k][j] - 1));
      assert_true(fabs(e) < 0.01);
      worst = fmax(worst, fabs(e));
    }
  printf("  worst distance of the 1 m mesh to the Richardson limit: %.3f %%\n", 100 * worst);
}

/* A staircase of n steps in place of the cone, each step of the cone's
 * volume over its height (its radius the cone's mid-height radius there). */
static void stepped(int n, char *out, size_t len) {
  int k = snprintf(out, len, "3.25,0/3.25,-4");
  for (int i = 0; i < n; i++) {
    double r = 3.25 + 1.45 * (i + 0.5) / n, z0 = -4 - 8.0 * i / n, z1 = -4 - 8.0 * (i + 1) / n;
    k += snprintf(out + k, len - k, "/%.17g,%.17g/%.17g,%.17g", r, z0, r, z1);
  }
  snprintf(out + k, len - k, "/4.7,-12/4.7,-40");
}

static void test_stepped_trend(void **st) {
  (void)st;
  const double w[2] = {0.6, INFINITY};
  const int steps[4] = {0, 2, 4, 8}, dof[3] = {0, 2, 4};
  static const char *name[3] = {"A11", "A33", "A55"};
  double A[4][2][3];
  char err[256], prof[4096];
  for (int m = 0; m < 4; m++) {
    if (steps[m]) stepped(steps[m], prof, sizeof prof);
    else snprintf(prof, sizeof prof, TAPER);
    /* Uniform 1 m rows for all: the same panel size, different meshes. */
    hd_mesh *mesh = tu_revolve(prof, 1, 48, 1, 0, NULL);
    hd_bem_solver *s = tu_bem_solver(mesh, RHO, G, INFINITY, 0, 1);
    for (int k = 0; k < 2; k++) {
      double a[36];
      assert_int_equal(hd_bem_solver_solve(s, w[k], 0, NULL, a, NULL, NULL, NULL, NULL, NULL, err, sizeof err), 0);
      for (int j = 0; j < 3; j++) A[m][k][j] = a[7 * dof[j]];
    }
    printf("  %s: %d panels\n", steps[m] ? prof : "tapered", mesh->npanel);
    hd_bem_solver_free(s);
    hd_mesh_free(mesh);
  }
  for (int k = 0; k < 2; k++)
    for (int j = 0; j < 3; j++) {
      double t = A[0][k][j], d[3];
      for (int m = 1; m < 4; m++) d[m - 1] = A[m][k][j] / t - 1;
      /* The step error shrinks like the step: extrapolate 4 and 8 steps. */
      double lim = 2 * A[3][k][j] - A[2][k][j];
      printf("  w %4.2f %s: stepped - tapered %+.3f %% (2 steps) %+.3f %% (4) %+.3f %% (8), "
             "extrapolated %+.3f %%\n", w[k], name[j], 100 * d[0], 100 * d[1], 100 * d[2], 100 * (lim / t - 1));
      /* Never growing by more than 0.05 % (A11, A55 are within 0.1 % at 2 steps). */
      assert_true(fabs(d[2]) <= fabs(d[1]) + 5e-4 && fabs(d[1]) <= fabs(d[0]) + 5e-4);
      assert_true(fabs(lim / t - 1) < 0.01);
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_six_digits),
      cmocka_unit_test(test_parity_vs_full),
      cmocka_unit_test(test_convergence),
      cmocka_unit_test(test_stepped_trend),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
