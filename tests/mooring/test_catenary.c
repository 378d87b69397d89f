/* Verification of the quasi-static elastic catenary (mooring/catenary.c).
 * Independent answers: the textbook closed forms of the elastic catenary
 * (Jonkman 2007, in their plain V/H form, written out again here) are
 * evaluated forward at chosen (H, V) and the solver must recover (H, V) from
 * the fairlead position they give; vertical lines against their own closed
 * forms; the stiffness against central differences of the solver; the ITI
 * barge line against MAP's static solution (reference deck read in place). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hydrode/hd_error.h>

#include "mooring/catenary.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- independent forward closed forms ------------------------------------ */

/* Fully suspended: V_a = V - w L at the anchor. */
static void fwd_suspended(double L, double w, double EA, double H, double V, double *xf, double *zf) {
  double a = V / H, b = (V - w * L) / H;
  *xf = H / w * (asinh(a) - asinh(b)) + H * L / EA;
  *zf = H / w * (sqrt(1 + a * a) - sqrt(1 + b * b)) + (V * L - 0.5 * w * L * L) / EA;
}

/* Resting on the seabed over LB = L - V/w, Coulomb friction cb (Jonkman's
 * form, max() selecting whether the friction exhausts the tension). */
static void fwd_seabed(double L, double w, double EA, double cb, double H, double V, double *xf, double *zf) {
  double LB = L - V / w, a = V / H;
  double fr = 0;
  if (cb > 0) {
    double x0 = LB - H / (cb * w);
    fr = cb * w / (2 * EA) * (-LB * LB + x0 * fmax(x0, 0));
  }
  *xf = LB + H / w * asinh(a) + H * L / EA + fr;
  *zf = H / w * (sqrt(1 + a * a) - 1) + V * V / (2 * EA * w);
}

static double relerr_HV(double H, double V, double H0, double V0) {
  double s = hypot(H0, V0);
  return fmax(fabs(H - H0) / H0, fabs(V - V0) / s);
}

static hd_catenary_line mkline(double L, double w, double EA, double cb, int seabed) {
  hd_catenary_line l = {L, w, EA, cb, seabed};
  return l;
}

static int solve(const hd_catenary_line *l, double xf, double zf, double *H, double *V, hd_catenary_info *in) {
  char err[256] = "";
  int rc = hd_catenary_solve(l, xf, zf, H, V, in, err, sizeof err);
  if (rc) fprintf(stderr, "solve(%g, %g) failed: %s\n", xf, zf, err);
  return rc;
}

/* ---- (a) fully suspended lines ------------------------------------------- */

static void test_suspended_inverse(void **state) {
  const double lines[2][3] = {{500, 1000, 5e8}, {300, 50, 1e6}}; /* L, w, EA: stiff chain, soft rope */
  const double vr[] = {-0.8, -0.2, 0.3, 0.7, 1.01, 1.5, 3, 10};  /* V / wL */
  const double hr[] = {1e-4, 1e-3, 1e-2, 0.1, 1, 10, 100};       /* H / wL */
  double worst = 0, worst_warm = 0;
  int n = 0, maxit = 0;
  for (int li = 0; li < 2; li++) {
    double L = lines[li][0], w = lines[li][1], EA = lines[li][2], wL = w * L;
    for (size_t i = 0; i < sizeof vr / sizeof *vr; i++)
      for (size_t j = 0; j < sizeof hr / sizeof *hr; j++)
        for (int sb = 0; sb < 2; sb++) {
          double H0 = hr[j] * wL, V0 = vr[i] * wL;
          if (sb && V0 < wL) continue; /* would touch the seabed */
          if (hypot(H0, V0) > 0.5 * EA || hypot(H0, V0 - wL) > 0.5 * EA) continue;
          double xf, zf;
          fwd_suspended(L, w, EA, H0, V0, &xf, &zf);
          hd_catenary_line l = mkline(L, w, EA, 0.5, sb);
          double H = 0, V = 0;
          hd_catenary_info in;
          assert_int_equal(solve(&l, xf, zf, &H, &V, &in), 0);
          assert_int_equal(in.regime, HD_CATENARY_SUSPENDED);
          double e = relerr_HV(H, V, H0, V0);
          if (e > 1e-6)
            fprintf(stderr, "L %g H/wL %g V/wL %g seabed %d: H %.10g (%.10g) V %.10g (%.10g) err %.2e\n", L, hr[j],
                    vr[i], sb, H, H0, V, V0, e);
          assert_true(e <= 1e-6);
          assert_true(fabs(in.V_a - (V0 - wL)) <= 1e-6 * hypot(H0, V0));
          assert_true(fabs(in.H_a - H0) <= 1e-6 * H0);
          worst = fmax(worst, e);
          if (in.iterations > maxit) maxit = in.iterations;
          /* warm start from a nearby guess */
          H = 1.3 * H0;
          V = V0 - 0.1 * wL;
          assert_int_equal(solve(&l, xf, zf, &H, &V, &in), 0);
          worst_warm = fmax(worst_warm, relerr_HV(H, V, H0, V0));
          n++;
        }
  }
  printf("suspended: %d cases, worst relative error in (H, V) %.2e (cold) %.2e (warm), most iterations %d\n", n,
         worst, worst_warm, maxit);
  assert_true(worst_warm <= 1e-6);
}

/* ---- (b) seabed contact, with and without friction ------------------------ */

static void test_seabed_inverse(void **state) {
  const double L = 500, w = 1000, EA = 5e8, wL = w * L;
  const double vr[] = {0.05, 0.2, 0.5, 0.9, 0.99};
  const double hr[] = {1e-3, 1e-2, 0.1, 0.5, 2, 20};
  const double cbs[] = {0, 0.3, 1, 5};
  double worst = 0;
  int n = 0, n_a = 0, n_b = 0, maxit = 0;
  for (size_t k = 0; k < sizeof cbs / sizeof *cbs; k++)
    for (size_t i = 0; i < sizeof vr / sizeof *vr; i++)
      for (size_t j = 0; j < sizeof hr / sizeof *hr; j++) {
        double cb = cbs[k], H0 = hr[j] * wL, V0 = vr[i] * wL, LB = L - V0 / w, xf, zf;
        fwd_seabed(L, w, EA, cb, H0, V0, &xf, &zf);
        hd_catenary_line l = mkline(L, w, EA, cb, 1);
        double H = 0, V = 0;
        hd_catenary_info in;
        assert_int_equal(solve(&l, xf, zf, &H, &V, &in), 0);
        assert_int_equal(in.regime, HD_CATENARY_SEABED);
        double e = relerr_HV(H, V, H0, V0);
        if (e > 1e-6) fprintf(stderr, "cb %g H/wL %g V/wL %g: err %.2e\n", cb, hr[j], vr[i], e);
        assert_true(e <= 1e-6);
        assert_true(fabs(in.Lb - LB) <= 1e-6 * L);
        double Ha = fmax(H0 - cb * w * LB, 0);
        assert_true(fabs(in.H_a - Ha) <= 1e-6 * H0);
        assert_true(in.V_a == 0);
        if (cb > 0 && Ha > 0) n_a++;
        if (cb > 0 && Ha == 0) {
          n_b++;
          assert_true(fabs(in.Lb_slack - (LB - H0 / (cb * w))) <= 1e-6 * L);
        }
        worst = fmax(worst, e);
        if (in.iterations > maxit) maxit = in.iterations;
        n++;
      }
  printf("seabed: %d cases (%d with anchor tension left, %d with a zero-tension stretch), worst relative error "
         "%.2e, most iterations %d\n",
         n, n_a, n_b, worst, maxit);
  assert_true(n_a > 10 && n_b > 10);
}

/* ---- (c) slack-to-taut sweep ----------------------------------------------- */

static void test_slack_to_taut_sweep(void **state) {
  hd_catenary_line l = mkline(473.312, 1227.15, 5.89e8, 1.0, 1);
  const double zf = 146;
  double H = 0, V = 0, Hprev = -1, Vprev = 0;
  int nslack = 0, nseabed = 0, nsusp = 0, maxit = 0;
  const int N = 1000;
  for (int k = 0; k <= N; k++) {
    double xf = 200 + 270.0 * k / N; /* to 470 m: ~4.6 % strain */
    hd_catenary_info in;
    assert_int_equal(solve(&l, xf, zf, &H, &V, &in), 0); /* warm-started from the previous point */
    double Hc = 0, Vc = 0;
    hd_catenary_info ic;
    assert_int_equal(solve(&l, xf, zf, &Hc, &Vc, &ic), 0);
    assert_true(fabs(Hc - H) <= 1e-8 * fmax(H, 1) && fabs(Vc - V) <= 1e-8 * V);
    assert_true(isfinite(H) && isfinite(V));
    if (Hprev > 0) assert_true(H > Hprev);
    else assert_true(H >= Hprev);
    assert_true(V >= Vprev - 1e-9 * V);
    nslack += in.regime == HD_CATENARY_SLACK;
    nseabed += in.regime == HD_CATENARY_SEABED;
    nsusp += in.regime == HD_CATENARY_SUSPENDED;
    if (ic.iterations > maxit) maxit = ic.iterations;
    Hprev = H;
    Vprev = V;
  }
  printf("sweep xf 200..470 m: %d slack, %d on the seabed, %d suspended; H at 470 m %.6g N; most cold iterations %d\n",
         nslack, nseabed, nsusp, H, maxit);
  assert_true(nslack > 0 && nseabed > 0 && nsusp > 0);
}

/* ---- (d) uphill, downhill, vertical and buoyant lines ---------------------- */

static void check_closure(double L, double w, double EA, double H, double V, double xf, double zf) {
  double x, z;
  fwd_suspended(L, w, EA, H, V, &x, &z);
  assert_true(fabs(x - xf) <= 1e-8 * L && fabs(z - zf) <= 1e-8 * L);
}

static void test_uphill_downhill_vertical(void **state) {
  const double L = 400, w = 800, EA = 1e9, wL = w * L;
  hd_catenary_line free = mkline(L, w, EA, 0, 0), bed = mkline(L, w, EA, 0.5, 1);
  const double pts[][2] = {{300, -150}, {300, 150}, {200, -300}, {10, -350}, {380, -50}, {390, 0}};
  for (size_t i = 0; i < sizeof pts / sizeof *pts; i++) {
    double H = 0, V = 0;
    hd_catenary_info in;
    assert_int_equal(solve(&free, pts[i][0], pts[i][1], &H, &V, &in), 0);
    check_closure(L, w, EA, H, V, pts[i][0], pts[i][1]);
    printf("free line to (%g, %g): H %.6g N, V %.6g N, V_a %.6g N\n", pts[i][0], pts[i][1], H, V, in.V_a);
  }
  /* buoyant (w < 0) line: the same closed form holds with negative w */
  hd_catenary_line buoy = mkline(L, -w, EA, 0, 1);
  for (size_t i = 0; i < sizeof pts / sizeof *pts; i++) {
    double H = 0, V = 0;
    assert_int_equal(solve(&buoy, pts[i][0], pts[i][1], &H, &V, NULL), 0);
    check_closure(L, -w, EA, H, V, pts[i][0], pts[i][1]);
  }

  /* vertical, tensioned its whole length: zf = L + (V L - w L^2/2)/EA */
  double H = 5, V = 0, zf = 400.2;
  hd_catenary_info in;
  assert_int_equal(solve(&free, 0, zf, &H, &V, &in), 0);
  double Vx = (zf - L) * EA / L + 0.5 * wL;
  assert_int_equal(in.regime, HD_CATENARY_VERTICAL);
  assert_true(H == 0 && fabs(V - Vx) <= 1e-12 * Vx);
  /* and it is the limit of nearly vertical lines */
  double Hn = 0, Vn = 0;
  assert_int_equal(solve(&free, 1e-6, zf, &Hn, &Vn, NULL), 0);
  printf("vertical: V %.10g N (closed form %.10g); xf = 1e-6 m: H %.4g N, V %.10g N\n", V, Vx, Hn, Vn);
  assert_true(fabs(Vn - Vx) <= 1e-6 * Vx && Hn > 0 && Hn < 1);
  /* vertical, doubled (the anchor not on a seabed, its end hangs below it):
   * zf = (2V - wL)/w + (V L - w L^2/2)/EA */
  zf = 100;
  assert_int_equal(solve(&free, 0, zf, &H, &V, &in), 0);
  Vx = (zf + L + 0.5 * wL * L / EA) / (2 / w + L / EA);
  assert_true(fabs(V - Vx) <= 1e-12 * Vx && V < wL && in.V_a < 0);
  assert_int_equal(solve(&free, 1e-7, zf, &Hn, &Vn, NULL), 0);
  assert_true(fabs(Vn - Vx) <= 1e-5 * Vx);
  /* uphill vertical */
  zf = -401;
  assert_int_equal(solve(&free, 0, zf, &H, &V, &in), 0);
  Vx = (zf + L) * EA / L + 0.5 * wL;
  assert_true(fabs(V - Vx) <= 1e-12 * fabs(Vx) && V < 0);
  /* vertical onto the seabed: hanging part Ls + w Ls^2/(2 EA) = zf, V = w Ls */
  zf = 150;
  assert_int_equal(solve(&bed, 0, zf, &H, &V, &in), 0);
  double Ls = V / w;
  assert_true(H == 0 && fabs(Ls + w * Ls * Ls / (2 * EA) - zf) <= 1e-12 * zf);
  assert_true(fabs(in.Lb - (L - Ls)) <= 1e-9 && in.regime == HD_CATENARY_VERTICAL);
  /* horizontal, taut, entirely on the seabed: xf = L + H L/EA - cb w L^2/(2 EA) */
  assert_int_equal(solve(&bed, 400.5, 0, &H, &V, &in), 0);
  double Hx = EA * 0.5 / L + 0.5 * 0.5 * wL;
  assert_true(V == 0 && fabs(H - Hx) <= 1e-12 * Hx && in.regime == HD_CATENARY_SEABED);
  /* weightless: a straight bar */
  hd_catenary_line bar = mkline(L, 0, EA, 0, 0);
  assert_int_equal(solve(&bar, 300, 300, &H, &V, &in), 0);
  double d = hypot(300, 300), T = EA * (d / L - 1);
  assert_true(fabs(H - T * 300 / d) <= 1e-12 * T && fabs(V - H) <= 1e-12 * T);
  assert_int_equal(solve(&bar, 200, 100, &H, &V, &in), 0);
  assert_true(H == 0 && V == 0 && in.regime == HD_CATENARY_STRAIGHT);
}

/* ---- (e) errors ------------------------------------------------------------ */

static void expect_error(hd_catenary_line l, double xf, double zf, int code, const char *words) {
  char err[256] = "";
  double H = 123, V = 456;
  hd_catenary_info in = {0};
  int rc = hd_catenary_solve(&l, xf, zf, &H, &V, &in, err, sizeof err);
  printf("  (L %g, w %g, EA %g, cb %g, xf %g, zf %g) -> %d \"%s\"\n", l.L, l.w, l.EA, l.cb, xf, zf, rc, err);
  assert_int_equal(rc, code);
  assert_non_null(strstr(err, words));
  assert_true(H == 123 && V == 456);
}

static void test_errors(void **state) {
  hd_catenary_line ok = mkline(400, 800, 1e9, 0.5, 1);
  hd_catenary_line l;
  l = ok; l.L = 0;        expect_error(l, 300, 100, HD_EINVAL, "L must be > 0");
  l = ok; l.L = -5;       expect_error(l, 300, 100, HD_EINVAL, "L must be > 0");
  l = ok; l.EA = 0;       expect_error(l, 300, 100, HD_EINVAL, "EA must be > 0");
  l = ok; l.cb = -1;      expect_error(l, 300, 100, HD_EINVAL, "cb must be >= 0");
  l = ok; l.w = NAN;      expect_error(l, 300, 100, HD_EINVAL, "non-finite line property");
  l = ok; l.EA = INFINITY; expect_error(l, 300, 100, HD_EINVAL, "non-finite line property");
  expect_error(ok, NAN, 100, HD_EINVAL, "non-finite fairlead position");
  expect_error(ok, 300, INFINITY, HD_EINVAL, "non-finite fairlead position");
  expect_error(ok, -1, 100, HD_EINVAL, "xf must be >= 0");
  expect_error(ok, 300, -10, HD_EINVAL, "fairlead below the seabed");
  expect_error(ok, 900, 100, HD_EINVAL, "line too short to reach the anchor");
  /* within twice L, but the heavy line's top tension passes EA */
  l = ok; l.anchor_on_seabed = 0; l.w = 1e6; expect_error(l, 790, 60, HD_EINVAL, "line too short to reach the anchor");
  l = ok; l.w = 0;        expect_error(l, 801, 0, HD_EINVAL, "line too short to reach the anchor");
  char err[128];
  double H = 0, V = 0;
  assert_int_equal(hd_catenary_solve(NULL, 1, 1, &H, &V, NULL, err, sizeof err), HD_EINVAL);
  assert_non_null(strstr(err, "line is NULL"));
  assert_int_equal(hd_catenary_solve(&ok, 1, 1, NULL, &V, NULL, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_catenary_solve(&ok, 1, 1, &H, NULL, NULL, NULL, 0), HD_EINVAL);
  /* bad warm starts are ignored, never propagated */
  H = NAN;
  V = 1e300;
  assert_int_equal(hd_catenary_solve(&ok, 300, 100, &H, &V, NULL, err, sizeof err), 0);
  assert_true(isfinite(H) && isfinite(V));
  H = 1e-300;
  V = -1e10;
  assert_int_equal(hd_catenary_solve(&ok, 300, 100, &H, &V, NULL, err, sizeof err), 0);
  assert_true(isfinite(H) && isfinite(V));
  /* stiffness and nodes with bad input */
  double K[4] = {1, 1, 1, 1}, x[3] = {7, 7, 7}, z[3] = {7, 7, 7};
  assert_int_equal(hd_catenary_stiffness(NULL, 1, 1, K), HD_EINVAL);
  assert_true(K[0] == 0 && K[3] == 0);
  assert_int_equal(hd_catenary_stiffness(&ok, 1, 1, NULL), HD_EINVAL);
  assert_int_equal(hd_catenary_stiffness(&ok, -1, 1, K), HD_EINVAL);
  assert_int_equal(hd_catenary_stiffness(&ok, NAN, 1, K), HD_EINVAL);
  l = ok; l.EA = -1;
  assert_int_equal(hd_catenary_stiffness(&l, 1, 1, K), HD_EINVAL);
  hd_catenary_nodes(NULL, 1, 1, 1, 1, 3, x, z);
  hd_catenary_nodes(&ok, 1, 1, 1, 1, 3, NULL, z);
  hd_catenary_nodes(&ok, 1, 1, 1, 1, 0, x, z);
  assert_true(x[0] == 7 && z[2] == 7);
  hd_catenary_nodes(&l, 1, 1, 1, 1, 3, x, z);
  assert_true(x[0] == 0 && z[2] == 0);
  hd_catenary_nodes(&ok, NAN, 1, 1, 1, 3, x, z);
  assert_true(x[1] == 0 && z[1] == 0);
}

/* ---- nodes --------------------------------------------------------------- */

static void test_nodes(void **state) {
  /* the profile ends on the fairlead, starts at the anchor, lies on z = 0
   * over the seabed length and its stretched length is L(1 + mean strain) */
  const hd_catenary_line ls[] = {mkline(473.312, 1227.15, 5.89e8, 1.0, 1), mkline(473.312, 1227.15, 5.89e8, 0, 1),
                                 mkline(400, 800, 1e9, 0, 0), mkline(400, -800, 1e9, 0, 0),
                                 mkline(400, 0, 1e9, 0, 0)};
  const double pts[][2] = {{397.15, 146}, {300, 146}, {440, 146}, {300, -150}, {0, 146}, {0, -146}};
  enum { N = 201 };
  double x[N], z[N];
  for (size_t k = 0; k < sizeof ls / sizeof *ls; k++)
    for (size_t i = 0; i < sizeof pts / sizeof *pts; i++) {
      double H = 0, V = 0, xf = pts[i][0], zf = pts[i][1];
      hd_catenary_info in;
      if (hd_catenary_solve(&ls[k], xf, zf, &H, &V, &in, NULL, 0)) continue; /* below the seabed */
      hd_catenary_nodes(&ls[k], H, V, xf, zf, N, x, z);
      assert_true(x[0] == 0 && z[0] == 0);
      assert_true(fabs(x[N - 1] - xf) <= 1e-8 * ls[k].L && fabs(z[N - 1] - zf) <= 1e-8 * ls[k].L);
      for (int j = 0; j < N; j++) {
        double s = ls[k].L * j / (N - 1);
        assert_true(isfinite(x[j]) && isfinite(z[j]));
        if (s < in.Lb - 1e-9) assert_true(z[j] == 0);
        if (in.regime == HD_CATENARY_SUSPENDED || in.regime == HD_CATENARY_SEABED)
          if (j > 0) assert_true(x[j] > x[j - 1]);
      }
    }
  double H = 0, V = 0;
  assert_int_equal(hd_catenary_solve(&ls[0], 397.15, 146, &H, &V, NULL, NULL, 0), 0);
  hd_catenary_nodes(&ls[0], H, V, 397.15, 146, 1, x, z);
  assert_true(fabs(x[0] - 397.15) < 1e-6 && fabs(z[0] - 146) < 1e-6); /* n = 1: the fairlead */
}

/* ---- (f) the ITI barge line against MAP ----------------------------------- */

static FILE *ref_open(const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/../shared/reference/openfast-5mw-itibarge/mooring/%s", HD_SOURCE_DIR, name);
  FILE *f = fopen(path, "r");
  if (f) return f;
  if (getenv("CI")) {
    fprintf(stderr, "reference data missing: %s (required when CI is set)\n", path);
    abort();
  }
  fprintf(stderr, "SKIP: reference data not found at %s\n", path);
  return NULL;
}

typedef struct iti_deck {
  double diam, mass, EA;    /* line type */
  double px[20], py[20], pz[20];
  int fixed[20], npt;
  int a[8], b[8], nl;
  double len[8];
} iti_deck;

/* Read the MoorDyn deck's LINE TYPES, POINTS and LINES tables. */
static int read_moordyn(FILE *f, iti_deck *d) {
  char buf[512];
  int sec = 0;
  memset(d, 0, sizeof *d);
  while (fgets(buf, sizeof buf, f)) {
    if (strstr(buf, "LINE TYPES")) { sec = 1; continue; }
    if (strstr(buf, "POINTS")) { sec = 2; continue; }
    if (strstr(buf, "LINES")) { sec = 3; continue; }
    if (strstr(buf, "SOLVER OPTIONS")) { sec = 0; continue; }
    char name[64], att[64];
    int id, a, b;
    double v[5];
    if (sec == 1 && sscanf(buf, "%63s %lf %lf %lf", name, &v[0], &v[1], &v[2]) == 4) {
      d->diam = v[0];
      d->mass = v[1];
      d->EA = v[2];
    } else if (sec == 2 && sscanf(buf, "%d %63s %lf %lf %lf", &id, att, &v[0], &v[1], &v[2]) == 5 && id >= 1 &&
               id <= 20) {
      d->px[id - 1] = v[0];
      d->py[id - 1] = v[1];
      d->pz[id - 1] = v[2];
      d->fixed[id - 1] = strcmp(att, "fixed") == 0;
      if (id > d->npt) d->npt = id;
    } else if (sec == 3 && d->nl < 8 && sscanf(buf, "%d %63s %d %d %lf", &id, name, &a, &b, &v[0]) == 5) {
      d->a[d->nl] = a - 1;
      d->b[d->nl] = b - 1;
      d->len[d->nl++] = v[0];
    }
  }
  return d->nl == 8 && d->EA > 0 ? 0 : -1;
}

/* The MAP deck: CB of its line dictionary and its four nodes (x, y, z;
 * z "depth" is the 150 m water depth). */
static double read_map(FILE *f, double nd[4][3]) {
  char buf[512], name[64], att[64], zs[64];
  double v[5], cb = NAN;
  int sec = 0, id;
  while (fgets(buf, sizeof buf, f)) {
    if (strstr(buf, "LINE DICTIONARY")) { sec = 1; continue; }
    if (strstr(buf, "NODE PROPERTIES")) { sec = 2; continue; }
    if (strstr(buf, "LINE PROPERTIES")) { sec = 0; continue; }
    if (sec == 1 && sscanf(buf, "%63s %lf %lf %lf %lf", name, &v[0], &v[1], &v[2], &v[3]) == 5) cb = v[3];
    if (sec == 2 && sscanf(buf, "%d %63s %lf %lf %63s", &id, att, &v[0], &v[1], zs) == 5 && id >= 1 && id <= 4) {
      nd[id - 1][0] = v[0];
      nd[id - 1][1] = v[1];
      nd[id - 1][2] = strcmp(zs, "depth") == 0 ? -150 : atof(zs);
    }
  }
  return cb;
}

static void test_iti_barge_vs_map(void **state) {
  FILE *f = ref_open("NRELOffshrBsline5MW_ITIBarge4_MoorDyn.dat");
  if (!f) skip();
  iti_deck d;
  int rc = read_moordyn(f, &d);
  fclose(f);
  assert_int_equal(rc, 0);
  f = ref_open("NRELOffshrBsline5MW_ITIBarge4_MAP.dat");
  if (!f) skip();
  double nd[4][3] = {{0}};
  double cb = read_map(f, nd);
  fclose(f);
  assert_true(cb == 1.0);
  /* MAP's static solution at zero offset (FACTS "Moorings", RT-MAPsum): its
   * wet weight omega = 1227.15 N/m, and line 1's fairlead loads. */
  const double w = 1227.15, H_map = 95259, V_map = 257299, T_map = 274367, Lb_map = 263.64;
  printf("MoorDyn deck: diameter %g m, %g kg/m, EA %g N, cb (MAP deck) %g; omega %g N/m\n", d.diam, d.mass, d.EA, cb,
         w);
  printf("  (omega = (m - 1025 pi d^2/4) g is %.2f N/m with g = 9.80665, %.2f with 9.81)\n",
         (d.mass - 1025 * M_PI * d.diam * d.diam / 4) * 9.80665, (d.mass - 1025 * M_PI * d.diam * d.diam / 4) * 9.81);
  for (int i = 0; i < d.nl; i++) {
    int a = d.a[i], b = d.b[i];
    assert_true(d.fixed[a] && !d.fixed[b]);
    double xf = hypot(d.px[b] - d.px[a], d.py[b] - d.py[a]), zf = d.pz[b] - d.pz[a];
    hd_catenary_line l = mkline(d.len[i], w, d.EA, cb, 1);
    double H = 0, V = 0, K[4];
    hd_catenary_info in;
    assert_int_equal(solve(&l, xf, zf, &H, &V, &in), 0);
    assert_int_equal(hd_catenary_stiffness(&l, H, V, K), 0);
    double T = hypot(H, V);
    printf("line %d: span %.4f m, height %.1f m: H %.1f N (MAP %.0f, %+.3f %%), V %.1f N (MAP %.0f, %+.3f %%), "
           "T %.1f N (MAP %.0f, %+.3f %%), Lb %.3f m (MAP %.2f), H_a %.1f N, %d iterations; K %.1f %.1f %.1f %.1f N/m\n",
           i + 1, xf, zf, H, H_map, 100 * (H / H_map - 1), V, V_map, 100 * (V / V_map - 1), T, T_map,
           100 * (T / T_map - 1), in.Lb, Lb_map, in.H_a, in.iterations, K[0], K[1], K[2], K[3]);
    assert_true(fabs(H / H_map - 1) < 0.005);
    assert_true(fabs(V / V_map - 1) < 0.005);
    assert_true(fabs(T / T_map - 1) < 0.005);
    assert_true(fabs(in.Lb - Lb_map) < 0.005 * Lb_map);
    assert_int_equal(in.regime, HD_CATENARY_SEABED);
  }
  /* MAP's own two lines, with its deck's anchor coordinates (171.985, and
   * the 386.95 typo on line 2): MAP reports H, V = 95,259 / 257,299 N and
   * 95,363 / 257,371 N. */
  const double map_HV[2][2] = {{95259, 257299}, {95363, 257371}};
  for (int i = 0; i < 2; i++) {
    const double *A = nd[2 * i], *F = nd[2 * i + 1];
    double xf = hypot(F[0] - A[0], F[1] - A[1]), zf = F[2] - A[2], H = 0, V = 0;
    hd_catenary_line l = mkline(d.len[0], w, d.EA, cb, 1);
    assert_int_equal(solve(&l, xf, zf, &H, &V, NULL), 0);
    printf("MAP deck line %d: span %.4f m: H %.1f N (MAP %.0f, %+.4f %%), V %.1f N (MAP %.0f, %+.4f %%)\n", i + 1, xf,
           H, map_HV[i][0], 100 * (H / map_HV[i][0] - 1), V, map_HV[i][1], 100 * (V / map_HV[i][1] - 1));
    assert_true(fabs(H / map_HV[i][0] - 1) < 1e-4 && fabs(V / map_HV[i][1] - 1) < 1e-4);
  }
}

/* ---- (g) analytic stiffness vs central differences ------------------------- */

static void test_stiffness_fd(void **state) {
  struct {
    hd_catenary_line l;
    double xf, zf;
    const char *what;
  } cs[] = {
      {mkline(500, 1000, 5e8, 0, 0), 350, 200, "suspended"},
      {mkline(500, 1000, 5e8, 0, 0), 300, -150, "suspended uphill"},
      {mkline(500, 1000, 5e8, 0, 1), 420, 150, "seabed, cb = 0"},
      {mkline(473.312, 1227.15, 5.89e8, 1.0, 1), 397.15, 146, "ITI line, cb = 1, zero-tension stretch"},
      {mkline(473.312, 1227.15, 5.89e8, 0.05, 1), 420, 146, "seabed, cb = 0.05, anchor tension left"},
      {mkline(473.312, 1227.15, 5.89e8, 1.0, 1), 455, 146, "ITI line, taut"},
      {mkline(300, 50, 1e6, 0, 0), 250, 150, "soft rope"},
      {mkline(500, -1000, 5e8, 0, 0), 350, 200, "buoyant"},
      {mkline(500, 1000, 5e8, 0, 0), 2.0, 300, "nearly vertical, doubled"},
      {mkline(500, 0, 5e8, 0, 0), 400, 350, "weightless bar"},
  };
  double worst = 0;
  for (size_t c = 0; c < sizeof cs / sizeof *cs; c++) {
    const hd_catenary_line *l = &cs[c].l;
    double H = 0, V = 0, K[4], Kfd[4];
    assert_int_equal(solve(l, cs[c].xf, cs[c].zf, &H, &V, NULL), 0);
    assert_int_equal(hd_catenary_stiffness(l, H, V, K), 0);
    double h = 1e-3 * fmin(1, cs[c].xf);
    for (int j = 0; j < 2; j++) {
      double Hp = H, Vp = V, Hm = H, Vm = V;
      double dx = j == 0 ? h : 0, dz = j == 1 ? h : 0;
      assert_int_equal(solve(l, cs[c].xf + dx, cs[c].zf + dz, &Hp, &Vp, NULL), 0);
      assert_int_equal(solve(l, cs[c].xf - dx, cs[c].zf - dz, &Hm, &Vm, NULL), 0);
      Kfd[0 + j] = (Hp - Hm) / (2 * h);
      Kfd[2 + j] = (Vp - Vm) / (2 * h);
    }
    double kmax = 0, e = 0;
    for (int i = 0; i < 4; i++) kmax = fmax(kmax, fabs(K[i]));
    for (int i = 0; i < 4; i++) e = fmax(e, fabs(K[i] - Kfd[i]) / kmax);
    printf("%-40s K = [%.6g %.6g; %.6g %.6g] N/m, FD error %.2e of max |K|\n", cs[c].what, K[0], K[1], K[2], K[3], e);
    assert_true(e <= 1e-4);
    worst = fmax(worst, e);
  }
  printf("stiffness: worst |K - K_fd| / max |K| = %.2e\n", worst);
  /* H = 0 limits: a slack line's horizontal stiffness is zero, its vertical
   * one that of the hanging part; a taut vertical line's is EA/L */
  hd_catenary_line bed = mkline(400, 800, 1e9, 0.5, 1), fr = mkline(400, 800, 1e9, 0, 0);
  double H = 0, V = 0, K[4];
  assert_int_equal(solve(&bed, 100, 150, &H, &V, NULL), 0);
  assert_int_equal(hd_catenary_stiffness(&bed, H, V, K), 0);
  assert_true(H == 0 && K[0] == 0 && K[1] == 0 && K[2] == 0);
  assert_true(fabs(K[3] - 800 * 1e9 / (1e9 + V)) <= 1e-12 * K[3]);
  H = V = 0;
  assert_int_equal(solve(&fr, 0, 400.2, &H, &V, NULL), 0);
  assert_int_equal(hd_catenary_stiffness(&fr, H, V, K), 0);
  assert_true(fabs(K[3] - 1e9 / 400) <= 1e-9 * K[3] && K[0] > 0);
  double Hn = 0, Vn = 0, Kn[4];
  assert_int_equal(solve(&fr, 1e-4, 400.2, &Hn, &Vn, NULL), 0);
  assert_int_equal(hd_catenary_stiffness(&fr, Hn, Vn, Kn), 0);
  printf("vertical taut line: K_xx %.6g N/m (xf = 1e-4 m: %.6g), K_zz %.6g N/m (EA/L %.6g)\n", K[0], Kn[0], K[3],
         1e9 / 400);
  assert_true(fabs(Kn[0] - K[0]) <= 1e-3 * K[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_suspended_inverse),   cmocka_unit_test(test_seabed_inverse),
      cmocka_unit_test(test_slack_to_taut_sweep), cmocka_unit_test(test_uphill_downhill_vertical),
      cmocka_unit_test(test_errors),              cmocka_unit_test(test_nodes),
      cmocka_unit_test(test_iti_barge_vs_map),    cmocka_unit_test(test_stiffness_fd),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
