/* Radiation by the panel BEM (hydro/bem/bem_radiation.c): the floating
 * hemisphere in deep water, meshed here.
 *
 * Independent answers:
 *  - the rigid-sphere limits: at zero frequency (rigid lid, even image) a
 *    surging hemisphere and its image form a sphere moving in unbounded fluid,
 *    and at infinite frequency (phi = 0 on z = 0, odd image) a heaving one
 *    does, so A11(0) = A33(inf) = half the sphere's added mass 1/2 rho 4/3 pi a^3,
 *    i.e. 0.5 in units of rho 2/3 pi a^3, exact (1 % allowed: the flat
 *    panels' polyhedron is smaller than the sphere);
 *  - Hulme (1982), "The wave forces acting on a floating hemisphere undergoing
 *    forced periodic oscillations", J. Fluid Mech. 121, 443-463, whose
 *    multipole-series values are tabulated against K a = w^2 a / g as
 *    A / (rho 2/3 pi a^3) and B / (rho 2/3 pi a^3 w):
 *    Table 2 (surge): A11, B11 read from that table as transcribed in a public
 *    repository's validation script;
 *    Table 1 (heave): A33, B33 read from the transcription of Hulme's heave
 *    table in the LHEEA (Ecole Centrale de Nantes) repository
 *    github.com/LHEEA/Hulme_Heaving_Sphere, file comparison/HulmeResult.dat
 *    (headed "Hulme (1982) Heaving Hemisphere Radiation Force", columns kA,
 *    A, B; Y.-M. Choi's repository plots it as "Hulme (1982)" against his own
 *    reimplementation of the series, which is kept in another file),
 *    including its K a = 0 row A33(0) = 0.8310 (rigid lid). The citation is
 *    the paper. Consistency of that table with physics, checked when adopting
 *    it: A33 -> 0.5 (the rigid-sphere value) as K a -> inf (0.4771 at K a 10,
 *    rising), B33 -> 0 at both ends, and Kramers-Kronig at w = 0,
 *    A33(0) - A33(inf) = (1/pi) int_0^inf b33 / (K a) d(K a): 0.3315 by
 *    piecewise-quadratic quadrature of the table's 26 rows (b33 / K a -> 3 pi / 4
 *    at 0 from Haskind, a power-law tail beyond 10), against 0.8310 - 0.5 =
 *    0.331; and the Richardson extrapolation of this solver on 320 and 1280
 *    panels reproduces all twelve heave values below to 1e-4 (docs/theory/bem.md).
 *    All heave B33 at the six K a are 0.10 or more (the
 *    largest 0.34), so the 2 % is relative everywhere, no absolute floor;
 *  - energy conservation: the damping from the pressure on the hull equals
 *    the damping from the power the radiated waves carry to infinity,
 *    B = (w rho / (pi K)) int_0^{2 pi} |C(theta)|^2 dtheta with C the
 *    far-field (Kochin) amplitude computed here from the panel potentials by
 *    Green's representation (a different integral of the solution: it tests
 *    the wave part of G and the radiation condition);
 *  - excitation: the direct diffraction solution against Haskind's relation
 *    (radiation potentials only), and both against the damping by Newman's
 *    (1962) relation in deep water, B_jj = (K w / (4 pi rho g^2)) int |X_j(beta)|^2 dbeta,
 *    i.e. B33 = K w |X3|^2 / (2 rho g^2) and B11 = K w |X1(0)|^2 / (4 rho g^2)
 *    for the axisymmetric hull; the heading symmetry X2(90 deg) = X1(0 deg);
 *    the phase convention (e^{i w t}, crest at the origin at t = 0): the
 *    Froude-Krylov heave force is in phase with the crest (real, > 0) and the
 *    surge force 90 degrees ahead (a quarter period after the crest the higher
 *    pressure is on the +x side, pushing the hull to -x: X1 = +i |X1|);
 *  - symmetry of A and B, and B >= 0. */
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

/* Wetted hemisphere of radius a: nt rings of equal polar angle from the
 * bottom pole to the waterline, np panels round, vertices on the sphere,
 * triangles at the pole. */
static hd_mesh *hemisphere(double a, int nt, int np) {
  int npan = nt * np;
  double *xyz = calloc((size_t)npan * 12, sizeof *xyz);
  int *nv = calloc((size_t)npan, sizeof *nv);
  assert_non_null(xyz);
  int p = 0;
  for (int i = 0; i < nt; i++) {
    double t0 = 0.5 * M_PI * i / nt, t1 = 0.5 * M_PI * (i + 1) / nt;
    for (int j = 0; j < np; j++) {
      double f0 = 2 * M_PI * j / np, f1 = 2 * M_PI * (j + 1) / np;
      double pts[4][2] = {{t0, f0}, {t1, f0}, {t1, f1}, {t0, f1}};
      int k = 0;
      for (int c = 0; c < 4; c++) {
        if (i == 0 && c == 3) continue; /* the pole: one vertex */
        double t = pts[c][0], f = pts[c][1];
        double *q = xyz + 12 * p + 3 * k;
        q[0] = a * sin(t) * cos(f);
        q[1] = a * sin(t) * sin(f);
        q[2] = -a * cos(t);
        k++;
      }
      nv[p] = k;
      p++;
    }
  }
  hd_mesh *m = hd_mesh_from_panels(npan, xyz, nv, 1e-9 * a, 0, NULL, 0);
  free(xyz);
  free(nv);
  assert_non_null(m);
  assert_true(hd_mesh_orient(m) >= 0);
  /* normals out of the hull: along the position vector from the centre */
  for (int q = 0; q < m->npanel; q++) {
    double n[3], ar, c[3];
    hd_mesh_panel_geometry(m, q, n, &ar, c);
    assert_true(n[0] * c[0] + n[1] * c[1] + n[2] * c[2] > 0.9 * a);
  }
  return m;
}

static const double rho = 1025.0, g = 9.81, a = 1.0;

static void run(const hd_mesh *m, double ka, double *A, double *B) {
  hd_bem_def d = hd_bem_default();
  d.rho = rho;
  d.g = g;
  double w = isinf(ka) ? INFINITY : sqrt(ka * g / a);
  char err[256] = "";
  int rc = hd_bem_radiation(m, &d, w, A, B, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
}

static void test_limits(void **state) {
  (void)state;
  hd_mesh *m = hemisphere(a, 10, 32);
  double A[36], B[36];
  double m0 = rho * 2.0 / 3.0 * M_PI * a * a * a;
  run(m, 0.0, A, B);
  printf("  zero frequency:     A11 %.4f A33 %.4f (units rho 2/3 pi a^3); exact A11 0.5, "
         "Hulme A33 0.8310\n", A[0] / m0, A[14] / m0);
  assert_true(fabs(A[0] / m0 - 0.5) < 0.01);
  assert_true(fabs(A[7] - A[0]) < 1e-6 * A[0]);
  assert_true(B[0] == 0 && B[14] == 0);
  /* Hulme's heave table at K a = 0 (see the header) */
  assert_true(fabs(A[14] / m0 - 0.8310) < 0.02 * 0.8310);
  run(m, INFINITY, A, B);
  printf("  infinite frequency: A11 %.4f A33 %.4f; exact A33 0.5\n", A[0] / m0, A[14] / m0);
  assert_true(fabs(A[14] / m0 - 0.5) < 0.01);
  hd_mesh_free(m);
}

/* Hulme (1982) Table 2, surge, and Table 1, heave (sources in the header). */
static const double hulme_ka[] = {0.1, 0.3, 0.5, 0.8, 1.2, 2.0};
static const double hulme_A11[] = {0.5223, 0.5848, 0.6439, 0.6421, 0.4860, 0.2493};
static const double hulme_B11[] = {0.0010, 0.0255, 0.0987, 0.2653, 0.3978, NAN /* not transcribed */};
static const double hulme_A33[] = {0.8627, 0.7157, 0.5861, 0.4698, 0.4047, 0.3884};
static const double hulme_B33[] = {0.1816, 0.3254, 0.3391, 0.2899, 0.2096, 0.1031};

static void test_hulme(void **state) {
  (void)state;
  hd_mesh *m = hemisphere(a, 10, 32);
  double m0 = rho * 2.0 / 3.0 * M_PI * a * a * a;
  for (int k = 0; k < 6; k++) {
    double A[36], B[36];
    run(m, hulme_ka[k], A, B);
    double w = sqrt(hulme_ka[k] * g / a);
    double an = A[0] / m0, bn = B[0] / (m0 * w);
    double a3 = A[14] / m0, b3 = B[14] / (m0 * w);
    printf("  Ka %.1f: A11 %.4f (Hulme %.4f), B11 %.4f (Hulme %.4f); "
           "A33 %.4f (Hulme %.4f, %+.2f %%), B33 %.4f (Hulme %.4f, %+.2f %%)\n",
           hulme_ka[k], an, hulme_A11[k], bn, hulme_B11[k], a3, hulme_A33[k],
           100 * (a3 / hulme_A33[k] - 1), b3, hulme_B33[k], 100 * (b3 / hulme_B33[k] - 1));
    assert_true(fabs(an - hulme_A11[k]) < 0.02 * hulme_A11[k]);
    if (!isnan(hulme_B11[k])) assert_true(fabs(bn - hulme_B11[k]) < 0.02 * hulme_B11[k] + 2e-4);
    assert_true(fabs(a3 - hulme_A33[k]) < 0.02 * hulme_A33[k]);
    assert_true(fabs(b3 - hulme_B33[k]) < 0.02 * hulme_B33[k]);
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) {
        assert_true(fabs(A[6 * i + j] - A[6 * j + i]) <= 1e-3 * m0);
        assert_true(fabs(B[6 * i + j] - B[6 * j + i]) <= 1e-3 * m0 * w);
      }
    assert_true(B[0] >= 0 && B[14] >= 0);
  }
  /* Surge damping at Ka = 2.0 is missing from the transcription of Table 2
   * we could read; its Ka = 1.4 entry (A11 0.4038, B11 0.4060) gives the
   * sixth surge damping point. */
  double A[36], B[36], w = sqrt(1.4 * g / a);
  run(m, 1.4, A, B);
  printf("  Ka 1.4: A11 %.4f (Hulme 0.4038), B11 %.4f (Hulme 0.4060)\n", A[0] / m0, B[0] / (m0 * w));
  assert_true(fabs(A[0] / m0 - 0.4038) < 0.02 * 0.4038);
  assert_true(fabs(B[0] / (m0 * w) - 0.4060) < 0.02 * 0.4060);
  hd_mesh_free(m);
}

/* Damping from the radiated energy (see the header comment). */
static double energy_damping(const hd_mesh *m, const double complex *phi, int dof, double w) {
  double K = w * w / g, sum = 0;
  const int nth = 64;
  for (int t = 0; t < nth; t++) {
    double th = 2 * M_PI * t / nth, ct = cos(th), st = sin(th);
    double complex C = 0;
    for (int p = 0; p < m->npanel; p++) {
      double n[3], ar, c[3];
      hd_mesh_panel_geometry(m, p, n, &ar, c);
      double nk[6] = {n[0], n[1], n[2], c[1] * n[2] - c[2] * n[1], c[2] * n[0] - c[0] * n[2],
                      c[0] * n[1] - c[1] * n[0]};
      double complex E = cexp(K * c[2] - I * K * (c[0] * ct + c[1] * st));
      double complex dE = E * K * (n[2] - I * (n[0] * ct + n[1] * st));
      C += ar * (phi[6 * p + dof] * dE - nk[dof] * E);
    }
    C *= 0.5 * I * K;
    sum += cabs(C) * cabs(C) * 2 * M_PI / nth;
  }
  return w * rho / (M_PI * K) * sum;
}

static void test_energy(void **state) {
  (void)state;
  hd_mesh *m = hemisphere(a, 10, 32);
  double complex *phi = malloc(sizeof *phi * 6 * (size_t)m->npanel);
  assert_non_null(phi);
  const double kas[] = {0.4, 1.0, 1.8};
  double m0 = rho * 2.0 / 3.0 * M_PI * a * a * a;
  for (int k = 0; k < 3; k++) {
    double w = sqrt(kas[k] * g / a), A[36], B[36];
    hd_bem_def d = hd_bem_default();
    d.rho = rho;
    d.g = g;
    assert_int_equal(hd_bem_radiation_potential(m, &d, w, phi, NULL, 0), 0);
    assert_int_equal(hd_bem_radiation(m, &d, w, A, B, NULL, 0), 0);
    const int dofs[2] = {0, 2};
    for (int q = 0; q < 2; q++) {
      int j = dofs[q];
      double be = energy_damping(m, phi, j, w);
      printf("  Ka %.1f dof %d: B from pressure %.5f, from radiated energy %.5f (rho 2/3 pi a^3 w)\n",
             kas[k], j + 1, B[7 * j] / (m0 * w), be / (m0 * w));
      assert_true(fabs(B[7 * j] - be) < 0.02 * be);
    }
  }
  free(phi);
  hd_mesh_free(m);
}

static void test_excitation(void **state) {
  (void)state;
  hd_mesh *m = hemisphere(a, 10, 32);
  hd_bem_def d = hd_bem_default();
  d.rho = rho;
  d.g = g;
  const double kas[] = {0.3, 1.0, 1.8};
  const double head[2] = {0.0, 0.5 * M_PI};
  for (int k = 0; k < 3; k++) {
    double w = sqrt(kas[k] * g / a), K = w * w / g, A[36], B[36];
    double complex X[12], Xfk[12], Xh[12];
    assert_int_equal(hd_bem_excitation(m, &d, w, 2, head, X, Xfk, Xh, NULL, 0), 0);
    assert_int_equal(hd_bem_radiation(m, &d, w, A, B, NULL, 0), 0);
    double b33 = K * w * cabs(X[2]) * cabs(X[2]) / (2 * rho * g * g);
    double b11 = K * w * cabs(X[0]) * cabs(X[0]) / (4 * rho * g * g);
    double s = rho * g * M_PI * a * a;
    printf("  Ka %.1f: |X1| %.4f (Haskind %.4f, FK %.4f), |X3| %.4f (Haskind %.4f, FK %.4f) "
           "[rho g pi a^2]\n", kas[k], cabs(X[0]) / s, cabs(Xh[0]) / s, cabs(Xfk[0]) / s,
           cabs(X[2]) / s, cabs(Xh[2]) / s, cabs(Xfk[2]) / s);
    printf("          B11 %.2f vs Newman %.2f, B33 %.2f vs Newman %.2f (N s/m)\n", B[0], b11, B[14],
           b33);
    for (int j = 0; j < 6; j++) assert_true(cabs(X[j] - Xh[j]) < 0.02 * (cabs(X[0]) + cabs(X[2])));
    assert_true(fabs(B[0] - b11) < 0.03 * B[0]);
    assert_true(fabs(B[14] - b33) < 0.03 * B[14]);
    assert_true(creal(Xfk[2]) > 0 && fabs(cimag(Xfk[2])) < 1e-6 * cabs(Xfk[2]));
    assert_true(cimag(Xfk[0]) > 0 && fabs(creal(Xfk[0])) < 1e-6 * cabs(Xfk[0]));
    assert_true(cabs(X[6 + 1] - X[0]) < 1e-3 * cabs(X[0]));
    assert_true(cabs(X[6 + 2] - X[2]) < 1e-3 * cabs(X[2]));
  }
  hd_mesh_free(m);
}

static void test_bad_input(void **state) {
  (void)state;
  double A[36], B[36];
  char err[256] = "";
  hd_bem_def d = hd_bem_default();
  assert_int_equal(hd_bem_radiation(NULL, &d, 1.0, A, B, err, sizeof err), HD_EINVAL);
  hd_mesh *m = hemisphere(a, 4, 8);
  assert_int_equal(hd_bem_radiation(m, NULL, 1.0, A, B, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_radiation(m, &d, 1.0, NULL, B, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_radiation(m, &d, -1.0, A, B, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_radiation(m, &d, NAN, A, B, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_radiation_potential(m, &d, 1.0, NULL, err, sizeof err), HD_EINVAL);
  /* a panel crossing the waterline is named */
  for (int v = 0; v < m->nvert; v++) m->z[v] += 0.3;
  assert_int_equal(hd_bem_radiation(m, &d, 1.0, A, B, err, sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  assert_non_null(strstr(err, "crosses the waterline"));
  /* nothing below water */
  for (int v = 0; v < m->nvert; v++) m->z[v] += 5.0;
  assert_int_equal(hd_bem_radiation(m, &d, 1.0, A, B, err, sizeof err), HD_EINVAL);
  assert_non_null(strstr(err, "no panel below"));
  hd_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_limits),
      cmocka_unit_test(test_hulme),
      cmocka_unit_test(test_energy),
      cmocka_unit_test(test_excitation),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
