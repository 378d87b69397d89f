/* The panel BEM on general hulls (issue 17's verification set), each meshed
 * here by the generator of hulls of revolution (no third-party data), each
 * against an independent answer:
 *  - a truncated vertical cylinder (radius a = 1 m, drafts 0.5 m and 2 m) in
 *    water 3 m deep against the eigenfunction-matching solution of Garrett
 *    (1971) and Yeung (1981) (cylinder_meem.c, our own implementation, no
 *    panels, no Green function): A11, B11, A33, B33 at six frequencies;
 *  - a sphere (a = 1 m) ten radii below the surface: A = rho V / 2 in surge,
 *    sway and heave at every frequency (the free surface's effect falls like
 *    (a / 2f)^3 = 1.25e-4 and e^{-2Kf}), and the damping vanishing with it;
 *  - a deep cylinder (R 1 m, draft 30 m) against the strip limit rho pi R^2 D
 *    in long waves (K R <= 0.4) and at w = 0;
 *  - a semi-submersible-like body (three columns with heave plates, 260 m
 *    apart) against the sum of its columns (about the origin: each column's
 *    6 x 6 moved to its place) at w = 0 and infinity, where columns this far
 *    apart interact only through their far fields: at w = infinity dipoles,
 *    (R/d)^3 ~ 1e-4; at w = 0 (rigid lid) the waterplane's source, a column
 *    heaving at velocity v drawing S v from the half-space, which adds
 *    rho S^2 / (2 pi d) per pair (leading order, Newman 1977, "Marine
 *    Hydrodynamics" sec. 4.13, as test_bem_multibody's two boxes), and at
 *    finite frequency against reciprocity, Haskind's relation and Newman's
 *    far-field damping. */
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

#include "hydro/bem/cylinder_meem.h"

#define RHO 1025.0
#define G 9.81

/* A hull of revolution (with its lid when it pierces the surface). */

static void test_truncated_cylinder(void **st) {
  (void)st;
  const double depth = 3.0, drafts[2] = {0.5, 2.0}, Ka[6] = {0.1, 0.3, 0.5, 0.7, 0.9, 1.2};
  char err[256];
  double worst = 0;
  for (int c = 0; c < 2; c++) {
    char prof[64];
    snprintf(prof, sizeof prof, "1,0/1,%g", -drafts[c]);
    hd_mesh *m = tu_revolve(prof, 0.15, 48, 0.1, 1, NULL);
    hd_bem_solver *s = tu_bem_solver(m, RHO, G, depth, 1, 1);
    printf("cylinder a 1 m, draft %.1f m, depth %.0f m (%d panels with the lid); BEM / MEEM - 1:\n",
           drafts[c], depth, m->npanel);
    printf("   K a    A11      B11      A33      B33      (MEEM A11 B11 A33 B33 / rho a^3, / rho w a^3)\n");
    for (int k = 0; k < 6; k++) {
      double w = sqrt(G * Ka[k]), A[36], B[36], a1, b1, a3, b3, a1h, b1h, a3h, b3h;
      assert_int_equal(hd_bem_solver_solve(s, w, 0, NULL, A, B, NULL, NULL, NULL, NULL, err, sizeof err), 0);
      assert_int_equal(meem_cylinder(1, drafts[c], depth, Ka[k], G, RHO, 400, &a1, &b1, &a3, &b3), 0);
      /* the truncation converged: 200 terms against 400 */
      assert_int_equal(meem_cylinder(1, drafts[c], depth, Ka[k], G, RHO, 200, &a1h, &b1h, &a3h, &b3h), 0);
      double tr = fmax(fmax(fabs(a1h / a1 - 1), fabs(b1h / b1 - 1)), fmax(fabs(a3h / a3 - 1), fabs(b3h / b3 - 1)));
      assert_true(tr < 5e-4);
      double e[4] = {A[0] / a1 - 1, B[0] / b1 - 1, A[14] / a3 - 1, B[14] / b3 - 1};
      printf("   %.1f  %+.2f %%  %+.2f %%  %+.2f %%  %+.2f %%   (%.4f %.4f %.4f %.4f; 200 terms %.0e)\n", Ka[k],
             100 * e[0], 100 * e[1], 100 * e[2], 100 * e[3], a1 / RHO, b1 / (RHO * w), a3 / RHO, b3 / (RHO * w), tr);
      for (int j = 0; j < 4; j++) {
        assert_true(fabs(e[j]) < 0.02);
        worst = fmax(worst, fabs(e[j]));
      }
    }
    hd_bem_solver_free(s);
    hd_mesh_free(m);
  }
  printf("  worst %.2f %%\n", 100 * worst);
}

static void test_submerged_sphere(void **st) {
  (void)st;
  char prof[8192] = "";
  int nt = 24;
  for (int i = 0, k = 0; i <= nt; i++) {
    double t = M_PI * i / nt;
    k += snprintf(prof + k, sizeof prof - k, "%s%.17g,%.17g", i ? "/" : "", sin(t), -10 + cos(t));
  }
  hd_mesh *m = tu_revolve(prof, 10, 48, 0.1, 0, NULL);
  hd_bem_solver *s = tu_bem_solver(m, RHO, G, INFINITY, 1, 1);
  double half = 0.5 * RHO * 4.0 / 3.0 * M_PI, w[7] = {0, 0.5, 1.0, 1.5, 2.0, 3.0, INFINITY};
  char err[256];
  printf("sphere a 1 m, centre 10 m deep, %d panels: A / (rho V / 2) - 1\n", m->npanel);
  for (int k = 0; k < 7; k++) {
    double A[36], B[36];
    assert_int_equal(hd_bem_solver_solve(s, w[k], 0, NULL, A, B, NULL, NULL, NULL, NULL, err, sizeof err), 0);
    double bmax = 0;
    for (int j = 0; j < 3; j++) bmax = fmax(bmax, fabs(B[7 * j]) / (w[k] > 0 && isfinite(w[k]) ? w[k] : 1));
    printf("   w %4.1f: surge %+.3f %%, sway %+.3f %%, heave %+.3f %%; B / (w rho V/2) %.1e\n", w[k],
           100 * (A[0] / half - 1), 100 * (A[7] / half - 1), 100 * (A[14] / half - 1), bmax / half);
    for (int j = 0; j < 3; j++) assert_true(fabs(A[7 * j] / half - 1) < 0.01);
    assert_true(bmax / half < 2e-3);
  }
  hd_bem_solver_free(s);
  hd_mesh_free(m);
}

static void test_deep_cylinder(void **st) {
  (void)st;
  hd_mesh *m = tu_revolve("1,0/1,-30", 1, 16, 0.1, 1, NULL);
  hd_bem_solver *s = tu_bem_solver(m, RHO, G, INFINITY, 1, 1);
  double strip = RHO * M_PI * 30, w[5] = {0, 0.5, 1.0, 1.5, 2.0};
  char err[256];
  printf("cylinder R 1 m, draft 30 m, %d panels: A11 / (rho pi R^2 D)\n", m->npanel);
  for (int k = 0; k < 5; k++) {
    double A[36];
    assert_int_equal(hd_bem_solver_solve(s, w[k], 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err, sizeof err), 0);
    printf("   w %.1f (K R %.2f): %.4f\n", w[k], w[k] * w[k] / G, A[0] / strip);
    assert_true(fabs(A[0] / strip - 1) < 0.03);
  }
  double A[36];
  assert_int_equal(hd_bem_solver_solve(s, INFINITY, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err, sizeof err), 0);
  printf("   w inf: %.4f (the free surface's phi = 0 takes the top strips away)\n", A[0] / strip);
  hd_bem_solver_free(s);
  hd_mesh_free(m);
}

/* 6 x 6 added mass about o of a body whose 6 x 6 about p is a: with
 * T = [I, -[r]x; 0, I] mapping o's velocities to p's (r = p - o), A_o = T^T
 * A_p T. */
static void move(const double a[36], const double r[3], double out[36]) {
  double T[36] = {0};
  for (int i = 0; i < 6; i++) T[7 * i] = 1;
  /* v_p = v_o + w x r = v_o - r x w: the block -[r]x */
  double X[9] = {0, r[2], -r[1], -r[2], 0, r[0], r[1], -r[0], 0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) T[6 * i + 3 + j] = X[3 * i + j];
  double tmp[36];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double s = 0;
      for (int k = 0; k < 6; k++) s += a[6 * i + k] * T[6 * k + j];
      tmp[6 * i + j] = s;
    }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double s = 0;
      for (int k = 0; k < 6; k++) s += T[6 * k + i] * tmp[6 * k + j];
      out[6 * i + j] += s;
    }
}

#define COLUMN "6,0/6,-14/12,-14/12,-20"
#define NH 120 /* headings: |X(beta)|^2 of columns k d = 21 apart oscillates fast in beta */

static void test_semi(void **st) {
  (void)st;
  const double rc = 150; /* columns on a circle: 260 m apart, 22 plate radii */
  double c[3][2];
  hd_mesh *col[3], *semi = NULL;
  for (int k = 0; k < 3; k++) {
    c[k][0] = rc * cos(2 * M_PI * k / 3);
    c[k][1] = rc * sin(2 * M_PI * k / 3);
    col[k] = tu_revolve(COLUMN, 2, 20, 0.1, 1, c[k]);
    if (!semi) semi = col[k], col[k] = NULL;
    else {
      hd_mesh *b = hd_mesh_merge(semi, col[k]);
      hd_mesh_free(semi);
      semi = b;
    }
  }
  hd_mesh *one = tu_revolve(COLUMN, 2, 20, 0.1, 1, NULL);
  hd_bem_solver *ss = tu_bem_solver(semi, RHO, G, INFINITY, 1, 1), *s1 = tu_bem_solver(one, RHO, G, INFINITY, 1, 1);
  hd_bem_info info;
  hd_bem_solver_info(ss, NH, &info);
  printf("semi-submersible: 3 columns R 6 m, heave plates R 12 m to 20 m, %d wetted + %d lid panels, "
         "symmetry %d\n", info.npanel, info.nlid, info.symmetry);
  char err[256];
  double lim[2] = {0, INFINITY};
  for (int k = 0; k < 2; k++) {
    double As[36], A1[36], sum[36] = {0};
    assert_int_equal(hd_bem_solver_solve(ss, lim[k], 0, NULL, As, NULL, NULL, NULL, NULL, NULL, err, sizeof err), 0);
    assert_int_equal(hd_bem_solver_solve(s1, lim[k], 0, NULL, A1, NULL, NULL, NULL, NULL, NULL, err, sizeof err), 0);
    for (int j = 0; j < 3; j++) {
      double r[3] = {c[j][0], c[j][1], 0};
      move(A1, r, sum);
    }
    /* Rigid lid: the waterplanes' sources, the heave velocity at column i
     * per unit DOF being e_i = (0, 0, 1, y_i, -x_i, 0). */
    double S = 0.5 * 20 * 36 * sin(2 * M_PI / 20); /* the 20-gon's waterplane */
    for (int i = 0; i < 3 && k == 0; i++)
      for (int j = 0; j < 3; j++) {
        if (i == j) continue;
        double dij = hypot(c[i][0] - c[j][0], c[i][1] - c[j][1]), a = RHO * S * S / (2 * M_PI * dij);
        double ei[6] = {0, 0, 1, c[i][1], -c[i][0], 0}, ej[6] = {0, 0, 1, c[j][1], -c[j][0], 0};
        for (int p = 0; p < 6; p++)
          for (int q = 0; q < 6; q++) sum[6 * p + q] += a * ei[p] * ej[q];
      }
    double e = 0;
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) e = fmax(e, fabs(As[6 * i + j] - sum[6 * i + j]) / sqrt(sum[7 * i] * sum[7 * j]));
    printf("   w %s: against the sum of the columns%s %.1e of sqrt(A_ii A_jj) (A33 %.6e, sum %.6e; A44 "
           "%.6e, sum %.6e)\n", k ? "inf" : "0", k ? "" : " and their sources", e, As[14], sum[14], As[21], sum[21]);
    assert_true(e < 1e-3);
  }
  double head[NH];
  for (int k = 0; k < NH; k++) head[k] = 2 * M_PI * k / NH;
  const double ws[2] = {0.5, 0.9};
  double complex *X = malloc(sizeof *X * 6 * NH), *Xh = malloc(sizeof *Xh * 6 * NH);
  for (int k = 0; k < 2; k++) {
    double A[36], B[36], w = ws[k], K = w * w / G;
    assert_int_equal(hd_bem_solver_solve(ss, w, NH, head, A, B, X, NULL, Xh, NULL, err, sizeof err), 0);
    double er = 0, eh = 0, en = 0;
    for (int i = 0; i < 6; i++)
      for (int j = i + 1; j < 6; j++) {
        double sa = sqrt(A[7 * i] * A[7 * j]), sb = sqrt(B[7 * i] * B[7 * j]);
        if (sa > 0) er = fmax(er, fabs(A[6 * i + j] - A[6 * j + i]) / sa);
        if (sb > 0) er = fmax(er, fabs(B[6 * i + j] - B[6 * j + i]) / sb);
      }
    /* Haskind against the diffraction solution; Newman: B_jj = K w / (4 pi
     * rho g^2) int |X_j|^2 d beta (trapezoidal over the NH headings). */
    for (int j = 0; j < 6; j++) {
      double xm = 0, s2 = 0;
      for (int hh = 0; hh < NH; hh++) xm = fmax(xm, cabs(X[6 * hh + j]));
      if (xm == 0) continue;
      for (int hh = 0; hh < NH; hh++) {
        eh = fmax(eh, cabs(X[6 * hh + j] - Xh[6 * hh + j]) / xm);
        s2 += cabs(X[6 * hh + j]) * cabs(X[6 * hh + j]) * 2 * M_PI / NH;
      }
      double bn = K * w / (4 * M_PI * RHO * G * G) * s2;
      if (j != 5) en = fmax(en, fabs(bn / B[7 * j] - 1));
    }
    printf("   w %.1f: reciprocity %.1e, Haskind %.1e of |X|, Newman's damping %.1e (B11 %.4e, B33 %.4e)\n", w, er,
           eh, en, B[0], B[14]);
    assert_true(er < 0.02 && eh < 0.02 && en < 0.02);
  }
  free(X);
  free(Xh);
  hd_bem_solver_free(ss);
  hd_bem_solver_free(s1);
  hd_mesh_free(semi);
  hd_mesh_free(one);
  for (int k = 1; k < 3; k++) hd_mesh_free(col[k]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_truncated_cylinder),
      cmocka_unit_test(test_submerged_sphere),
      cmocka_unit_test(test_deep_cylinder),
      cmocka_unit_test(test_semi),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
