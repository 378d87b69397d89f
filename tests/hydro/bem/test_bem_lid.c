/* Irregular-frequency removal by the interior lid (hydro/bem/bem_solver.c,
 * bem_lid.c), on a closed rectangular box built here.
 *
 * Independent answers:
 *  - the box's first irregular frequency is the first eigenvalue of the
 *    interior Dirichlet-free-surface problem: the mode
 *    cos(pi x / L) cos(pi y / B) sinh(k (z + d)) meets dphi/dz = K phi at
 *    z = 0 for K = k coth(k d), k = pi sqrt(1/L^2 + 1/B^2) (even in x and y,
 *    so it shows in heave and in the diffraction's even part);
 *  - energy: the heave damping from the hull pressure against the damping
 *    from the waves radiated to infinity, by Newman's deep-water relation
 *    B33 = (K w / (4 pi rho g^2)) int_0^{2 pi} |X3(beta)|^2 dbeta with the
 *    direct diffraction solution (a different solve, the diffraction RHS),
 *    and against the same relation with Haskind's X3 (radiation potentials);
 *    at 1/6 m panels that far-field estimate is itself about 2 % high at
 *    K_irr (61.60, 61.12, 60.65 N s/m at 1/6, 1/8, 1/12 m, where the
 *    pressure damping reads 60.53, 60.46, 60.38), so the comparison holds
 *    to 3 %, and the pressure damping at 1/6 m is checked against the same
 *    box at 1/12 m as well (convergence, 0.5 %);
 *  - the exact log integral over a panel against polar quadrature of a fan
 *    of triangles from the point; the lid's self and neighbour wave
 *    integrals (Gauss points with the log singularity subtracted) against
 *    the same polar quadrature of the wave Green function itself;
 *  - the lid changes nothing where there is no irregular frequency (up to
 *    the discretisation), its panels' orientation changes nothing at all. */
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

#include "hydro/bem/bem_solver.h"

static const double rho = 1025.0, g = 9.81;

/* Append an na x nb grid of quadrilaterals on the rectangle o + [0,1] a +
 * [0,1] b, normal along a x b. */
static int face(double *xyz, int *nv, int p, const double o[3], const double a[3],
                const double b[3], int na, int nb) {
  for (int i = 0; i < na; i++)
    for (int j = 0; j < nb; j++) {
      const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
      for (int k = 0; k < 4; k++)
        for (int c = 0; c < 3; c++)
          xyz[12 * p + 3 * k + c] = o[c] + a[c] * (i + di[k]) / na + b[c] * (j + dj[k]) / nb;
      nv[p++] = 4;
    }
  return p;
}

/* Box L x B x draft d, n panels per metre (rounded up per side); lid: 0 none,
 * 1 normals up, -1 normals down. */
static hd_mesh *box(double L, double B, double d, double h, int lid) {
  int nx = (int)ceil(L / h - 1e-9), ny = (int)ceil(B / h - 1e-9), nz = (int)ceil(d / h - 1e-9);
  int np = nx * ny * (lid ? 2 : 1) + 2 * nz * (nx + ny);
  double *xyz = malloc(sizeof *xyz * 12 * np);
  int *nv = malloc(sizeof *nv * np);
  assert_non_null(xyz);
  assert_non_null(nv);
  double x0 = -L / 2, y0 = -B / 2;
  int p = 0;
  p = face(xyz, nv, p, (double[3]){x0, y0, -d}, (double[3]){0, B, 0}, (double[3]){L, 0, 0}, ny, nx);
  p = face(xyz, nv, p, (double[3]){-x0, y0, -d}, (double[3]){0, B, 0}, (double[3]){0, 0, d}, ny, nz);
  p = face(xyz, nv, p, (double[3]){x0, y0, -d}, (double[3]){0, 0, d}, (double[3]){0, B, 0}, nz, ny);
  p = face(xyz, nv, p, (double[3]){x0, -y0, -d}, (double[3]){0, 0, d}, (double[3]){L, 0, 0}, nz, nx);
  p = face(xyz, nv, p, (double[3]){x0, y0, -d}, (double[3]){L, 0, 0}, (double[3]){0, 0, d}, nx, nz);
  if (lid > 0)
    p = face(xyz, nv, p, (double[3]){x0, y0, 0}, (double[3]){L, 0, 0}, (double[3]){0, B, 0}, nx, ny);
  else if (lid < 0)
    p = face(xyz, nv, p, (double[3]){x0, y0, 0}, (double[3]){0, B, 0}, (double[3]){L, 0, 0}, ny, nx);
  assert_int_equal(p, np);
  char err[256];
  hd_mesh *m = hd_mesh_from_panels(np, xyz, nv, 1e-9, 0, err, sizeof err);
  free(xyz);
  free(nv);
  assert_non_null(m);
  return m;
}

/* ---- the log integral and the lid's wave integrals ----------------------- */

/* int f over the polygon v (z = 0) by a fan of triangles from p, each in
 * polar-like coordinates q = p + u (a - p + t (b - a)) (Jacobian u |...|),
 * u = r^2, n x n Gauss-Legendre points: r^3 ln r is what remains at the apex. Signed
 * triangle areas make it valid for p outside a convex panel too. */
typedef double complex (*cfn)(const double *p, const double *q, void *ctx);

static void gauss_legendre(int n, double *x, double *w) {
  for (int i = 0; i < n; i++) {
    double z = cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 0;
    for (int it = 0; it < 100; it++) {
      double p0 = 1, p1 = 0;
      for (int k = 0; k < n; k++) {
        double p2 = p1;
        p1 = p0;
        p0 = ((2 * k + 1) * z * p1 - k * p2) / (k + 1);
      }
      pp = n * (z * p0 - p1) / (z * z - 1);
      double dz = p0 / pp;
      z -= dz;
      if (fabs(dz) < 1e-15) break;
    }
    x[i] = 0.5 * (1 - z);
    w[i] = 1.0 / ((1 - z * z) * pp * pp);
  }
}

static double complex fan_quad(const double *v, int nv, const double *p, cfn f, void *ctx) {
  enum { NQ = 160 };
  double x[NQ], w[NQ];
  gauss_legendre(NQ, x, w);
  double complex sum = 0;
  for (int k = 0; k < nv; k++) {
    const double *a = v + 3 * k, *b = v + 3 * ((k + 1) % nv);
    double e[2] = {a[0] - p[0], a[1] - p[1]}, t[2] = {b[0] - a[0], b[1] - a[1]};
    double jac = e[0] * t[1] - e[1] * t[0]; /* signed: orientation of (p, a, b) */
    for (int i = 0; i < NQ; i++)
      for (int j = 0; j < NQ; j++) {
        /* u = r^2 softens the apex: u ln u du = 4 r^3 ln r dr */
        double u = x[i] * x[i], s = x[j];
        double q[3] = {p[0] + u * (e[0] + s * t[0]), p[1] + u * (e[1] + s * t[1]), 0.0};
        sum += w[i] * w[j] * 2 * x[i] * u * jac * f(p, q, ctx);
      }
  }
  /* the fan runs the polygon's way round: make the area positive */
  double area = 0;
  for (int k = 0; k < nv; k++) {
    const double *a = v + 3 * k, *b = v + 3 * ((k + 1) % nv);
    area += a[0] * b[1] - a[1] * b[0];
  }
  return area < 0 ? -sum : sum;
}

static double complex f_log(const double *p, const double *q, void *ctx) {
  (void)ctx;
  return log(hypot(q[0] - p[0], q[1] - p[1]));
}

static double complex f_r(const double *p, const double *q, void *ctx) {
  (void)ctx;
  return hypot(q[0] - p[0], q[1] - p[1]);
}

static double complex f_wave(const double *p, const double *q, void *ctx) {
  double K = *(const double *)ctx;
  double complex gw;
  hd_bem_green_wave(K, p, q, &gw, NULL);
  return gw;
}

static void test_log_panel(void **state) {
  (void)state;
  const double sq[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const double skew[12] = {0, 0, 0, 1.3, 0.2, 0, 1.1, 0.9, 0, -0.1, 0.7, 0};
  const double tri[9] = {0, 0, 0, 1, 0.1, 0, 0.3, 0.8, 0};
  const double pts[5][3] = {{0.5, 0.5, 0}, {0.45, 0.4, 0}, {0.9, 0.05, 0}, {1.6, 0.3, 0},
                            {0.5, 0.0, 0}};
  const double *polys[3] = {sq, skew, tri};
  const int nvs[3] = {4, 4, 3};
  double worst = 0;
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 5; j++) {
      double ex, exr;
      hd_bem_lid_panel(polys[k], nvs[k], pts[j], &ex, &exr);
      double qd = creal(fan_quad(polys[k], nvs[k], pts[j], f_log, NULL));
      double qr = creal(fan_quad(polys[k], nvs[k], pts[j], f_r, NULL));
      printf("  polygon %d, point %d: int ln R %.12f (quadrature %.12f), int R %.12f (%.12f)\n",
             k, j, ex, qd, exr, qr);
      worst = fmax(worst, fmax(fabs(ex - qd), fabs(exr - qr)));
      /* the reversed polygon (normal down) gives the same */
      double rev[12];
      for (int i = 0; i < nvs[k]; i++)
        for (int c = 0; c < 3; c++) rev[3 * i + c] = polys[k][3 * (nvs[k] - 1 - i) + c];
      double rl, rr;
      hd_bem_lid_panel(rev, nvs[k], pts[j], &rl, &rr);
      assert_true(fabs(rl - ex) < 1e-13 && fabs(rr - exr) < 1e-13);
      assert_true(fabs(ex - qd) < 1e-11);
      assert_true(fabs(exr - qr) < 1e-11);
    }
  printf("  int ln R dS, int R dS: exact vs polar quadrature, worst difference %.1e (15 cases)\n", worst);
}

/* The lid's wave integrals as the solver does them (Gauss points, the log
 * subtracted and integrated exactly) against polar quadrature of Gw. */
static void test_lid_wave_integrals(void **state) {
  (void)state;
  hd_mesh *m = box(2, 2, 1, 0.25, 1);
  hd_bem_def def = hd_bem_default();
  def.symmetry = 0;
  hd_bem_solver *s = NULL;
  assert_int_equal(hd_bem_solver_create(m, &def, &s, NULL, 0), 0);
  assert_int_equal(s->nl, 64);
  const bem_panel *self = &s->P[s->nw + 27];
  double worst = 0;
  const double Ks[3] = {0.5, 2.0, 4.0}; /* K h = 0.125 .. 1 */
  for (int k = 0; k < 3; k++) {
    double K = Ks[k];
    for (int j = 0; j < s->nl; j++) {
      const bem_panel *p = &s->P[s->nw + j];
      double d = hypot(p->c[0] - self->c[0], p->c[1] - self->c[1]);
      if (d > 0.3) continue; /* the panel itself and its 4 edge neighbours */
      double complex sw;
      bem_wave_panel(s, K, self->c, 1, p, NULL, &sw, NULL);
      double complex ref = fan_quad(p->v, p->nv, self->c, f_wave, &K);
      double err = cabs(sw - ref) / cabs(ref);
      printf("  K %.1f, lid panel at distance %.2f m: %.8f%+.8fi vs quadrature %.8f%+.8fi "
             "(rel %.1e)\n", K, d, creal(sw), cimag(sw), creal(ref), cimag(ref), err);
      worst = fmax(worst, err);
      /* what remains is the 2x2 rule on the smooth remainder, ~ (K h)^2: 2e-5 at
       * K h = 1/8, 2e-3 at K h = 1 (without the subtraction 7e-4 already at 1/8) */
      assert_true(err < 3e-3 * fmax(K * 0.25, 0.1) * fmax(K * 0.25, 0.1) + 2e-5);
    }
  }
  printf("  worst relative error of the lid's near wave integrals %.1e\n", worst);
  hd_bem_solver_free(s);
  hd_mesh_free(m);
}

/* ---- the box at and near its first irregular frequency ------------------- */

enum { NHEAD = 16 };

typedef struct result {
  double b33;      /* pressure damping, N s/m */
  double b33_x;    /* Newman's relation with the diffraction X3 */
  double b33_xh;   /* ... with Haskind's X3 */
  double a33;
} result;

static result solve_box(const hd_bem_solver *s, double K) {
  double w = sqrt(K * g), A[36], B[36], head[NHEAD];
  double complex X[6 * NHEAD], Xh[6 * NHEAD];
  for (int h = 0; h < NHEAD; h++) head[h] = 2 * M_PI * h / NHEAD;
  char err[256] = "";
  int rc = hd_bem_solver_solve(s, w, NHEAD, head, A, B, X, NULL, Xh, NULL, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
  double ix = 0, ih = 0;
  for (int h = 0; h < NHEAD; h++) {
    ix += cabs(X[6 * h + 2]) * cabs(X[6 * h + 2]) * 2 * M_PI / NHEAD;
    ih += cabs(Xh[6 * h + 2]) * cabs(Xh[6 * h + 2]) * 2 * M_PI / NHEAD;
  }
  double c = K * w / (4 * M_PI * rho * g * g);
  return (result){B[14], c * ix, c * ih, A[14]};
}

static hd_bem_solver *make(const hd_mesh *m, int lid) {
  hd_bem_def def = hd_bem_default();
  def.rho = rho;
  def.g = g;
  def.lid = lid;
  hd_bem_solver *s = NULL;
  char err[256] = "";
  int rc = hd_bem_solver_create(m, &def, &s, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
  return s;
}

static const double L = 2.0, Bw = 2.0, dr = 1.0, hpan = 1.0 / 6;

static double k_irregular(void) {
  double k = M_PI * sqrt(1 / (L * L) + 1 / (Bw * Bw));
  return k / tanh(k * dr);
}

static void test_irregular(void **state) {
  (void)state;
  hd_mesh *m = box(L, Bw, dr, hpan, 1);
  hd_bem_solver *sl = make(m, 1), *sn = make(m, 0);
  hd_bem_info il, in;
  assert_int_equal(hd_bem_solver_info(sl, NHEAD, &il), 0);
  assert_int_equal(hd_bem_solver_info(sn, NHEAD, &in), 0);
  printf("  box %g x %g x %g m: %d wetted + %d lid panels (symmetry %d, %d systems); "
         "K_irr = %.4f 1/m\n", L, Bw, dr, il.npanel, il.nlid, il.symmetry, il.nsystem,
         k_irregular());
  assert_int_equal(il.nlid, 144);
  assert_int_equal(in.nlid, 0);
  double Ki = k_irregular(), worst_lid = 0, worst_nolid = 0, k_worst = 0, worst_direct = 0;
  for (int k = -8; k <= 8; k++) {
    double K = Ki * (1 + 0.005 * k);
    result rl = solve_box(sl, K), rn = solve_box(sn, K);
    double el = fabs(rl.b33 - rl.b33_xh) / rl.b33_xh, en = fabs(rn.b33 - rn.b33_xh) / rn.b33_xh;
    double ed = fabs(rl.b33 - rl.b33_x) / rl.b33_x;
    printf("  K/K_irr %.3f: lid B33 %.5e (far field %.5e: %.2f %%; direct X %.5e: %.1f %%) "
           "A33 %.5e | no lid B33 %.5e (far field %.5e: %.1f %%; direct X %.5e) A33 %.5e\n",
           K / Ki, rl.b33, rl.b33_xh, 100 * el, rl.b33_x, 100 * ed, rl.a33, rn.b33, rn.b33_xh,
           100 * en, rn.b33_x, rn.a33);
    worst_lid = fmax(worst_lid, el);
    worst_direct = fmax(worst_direct, ed);
    if (en > worst_nolid) {
      worst_nolid = en;
      k_worst = K / Ki;
    }
  }
  printf("  worst energy mismatch: with the lid %.2f %% (with the direct X3 %.1f %%), without "
         "%.1f %% (at K/K_irr %.3f)\n", 100 * worst_lid, 100 * worst_direct, 100 * worst_nolid,
         k_worst);
  assert_true(worst_lid < 0.03);
  assert_true(worst_nolid > 0.1);
  /* Convergence at K_irr: the lid's pressure damping at 1/6 m against the
   * box at 1/12 m (a mesh that resolves the far field to 0.5 %, above). */
  hd_mesh *mf = box(L, Bw, dr, hpan / 2, 1);
  hd_bem_solver *sf = make(mf, 1);
  result r6 = solve_box(sl, Ki), r12 = solve_box(sf, Ki);
  printf("  at K_irr with the lid: B33 %.5e at %.4f m panels, %.5e at %.4f m (%.2f %%); far field "
         "%.5e, %.5e\n", r6.b33, hpan, r12.b33, hpan / 2, 100 * (r6.b33 / r12.b33 - 1), r6.b33_xh, r12.b33_xh);
  assert_true(fabs(r6.b33 / r12.b33 - 1) < 0.005);
  assert_true(fabs(r12.b33 / r12.b33_xh - 1) < 0.01);
  hd_bem_solver_free(sf);
  hd_mesh_free(mf);
  hd_bem_solver_free(sl);
  hd_bem_solver_free(sn);
  hd_mesh_free(m);
}

/* Away from irregular frequencies the lid changes only the discretisation
 * (2 % allowed: the no-lid box itself moves by about 1 % in A11, B11 from
 * h = 1/6 to 1/12 m, converging like h, and the lid's error is of the same
 * order); the lid's orientation changes nothing. */
static void test_regular(void **state) {
  (void)state;
  hd_mesh *mu = box(L, Bw, dr, hpan, 1), *md = box(L, Bw, dr, hpan, -1);
  hd_bem_solver *su = make(mu, 1), *sd = make(md, 1), *sn = make(mu, 0);
  const double fr[3] = {0.3, 0.45, 0.6}; /* below 0.7 the no-lid solution is still clean */
  for (int k = 0; k < 3; k++) {
    double K = fr[k] * k_irregular(), w = sqrt(K * g);
    double Au[36], Bu[36], Ad[36], Bd[36], An[36], Bn[36], head[1] = {0.3};
    double complex Xu[6], Xd[6], Xn[6];
    assert_int_equal(hd_bem_solver_solve(su, w, 1, head, Au, Bu, Xu, NULL, NULL, NULL, NULL, 0), 0);
    assert_int_equal(hd_bem_solver_solve(sd, w, 1, head, Ad, Bd, Xd, NULL, NULL, NULL, NULL, 0), 0);
    assert_int_equal(hd_bem_solver_solve(sn, w, 1, head, An, Bn, Xn, NULL, NULL, NULL, NULL, 0), 0);
    double worst_a = 0, worst_x = 0, worst_o = 0;
    const int dofs[4] = {0, 2, 4, 5};
    for (int q = 0; q < 4; q++) {
      int j = dofs[q];
      double sa = fabs(An[7 * j]) + fabs(Bn[7 * j]);
      worst_a = fmax(worst_a, fmax(fabs(Au[7 * j] - An[7 * j]), fabs(Bu[7 * j] - Bn[7 * j])) / sa);
      worst_x = fmax(worst_x, cabs(Xu[j] - Xn[j]) / cabs(Xn[j]));
      worst_o = fmax(worst_o, fmax(fabs(Au[7 * j] - Ad[7 * j]), fabs(Bu[7 * j] - Bd[7 * j])) / sa);
      worst_o = fmax(worst_o, cabs(Xu[j] - Xd[j]) / cabs(Xn[j]));
    }
    printf("  K/K_irr %.1f: lid vs no lid, A_jj B_jj within %.2f %%, X_j within %.2f %%; "
           "lid up vs down %.1e\n", fr[k], 100 * worst_a, 100 * worst_x, worst_o);
    assert_true(worst_a < 0.02);
    assert_true(worst_x < 0.02);
    assert_true(worst_o < 1e-10);
  }
  hd_bem_solver_free(su);
  hd_bem_solver_free(sd);
  hd_bem_solver_free(sn);
  hd_mesh_free(mu);
  hd_mesh_free(md);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_log_panel),
      cmocka_unit_test(test_lid_wave_integrals),
      cmocka_unit_test(test_irregular),
      cmocka_unit_test(test_regular),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
