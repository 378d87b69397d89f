/* Several bodies in the panel BEM solver (hd_bem_solver_create_bodies,
 * hd_bem_solver_solve_bodies, the WAMIT writer with modes 1 .. 6N).
 *
 * Independent answers:
 *  - split hull: one box hull cut into two bodies along x = 0 with the same
 *    reference point is the same discrete problem; moving both bodies
 *    together (the sum of the 2x2 blocks of A and B, the sum of the two
 *    bodies' X) must give the one-body solver's A, B, X to rounding, 1e-9;
 *  - reciprocity: for two different boxes the cross blocks satisfy
 *    A_(1,i),(2,j) = A_(2,j),(1,i) (and B) exactly in the continuous problem;
 *    the panel method keeps it to discretisation error (Green's identity on
 *    two different discrete potentials);
 *  - energy: B is positive semi-definite (radiated power of any motion);
 *    Haskind's relation, per body, from the radiation potentials of all
 *    bodies, agrees with the diffraction excitation;
 *  - wide spacing: two small boxes 40 widths apart: at omega = 0 and infinity
 *    (no waves: interaction decays as distance^-3) the diagonal blocks equal
 *    the isolated body's; at a finite frequency the cross heave damping is the
 *    far-field answer B_33 J0(k d) for two identical nearly isotropic
 *    radiators (the energy flux of the superposed ring waves), within the
 *    scattering correction O((k a)^2 / sqrt(k d));
 *  - symmetry: the parity systems against the full system (the same discrete
 *    problem solved a second way) to 1e-9, for two different boxes (y = 0
 *    only) and for a mirror pair (x = 0 maps one box onto the other, y = 0
 *    each onto itself), reference points off the planes;
 *  - writer: the .1/.3/.hst of two bodies read back by hydro/wamit.c as a
 *    two-body database;
 *  - OWC piston (hd_bem_owc_pistons): barge with its chamber's cap plate as a
 *    second body, both moving together = the capped barge as one body to
 *    1e-9; the piston's heave added mass exceeds the water column's mass
 *    rho S (draft - depth) at every frequency, its damping is positive (up to
 *    1.5 rad/s, where it is converged at these panels), and
 *    the piston resonance rho g S = w^2 A_pp (massless piston, its own
 *    waterplane restoring) is below the bare column's sqrt(g / (draft -
 *    depth)) and near Fukuda's moonpool estimate w^2 = g / (draft + 0.41
 *    sqrt(S)) (an empirical fit, so within 15 %);
 *  - CLI --pistons: the owc4 barge's 5 bodies against the library, the
 *    hull's restoring rho g 1500 m^2 (its waterplane without the chambers)
 *    and each piston's rho g S, rho g S b^2 / 12 (its chamber's waterplane);
 *  - CLI: `hydrode bem A.gdf B.gdf --ref .. --ref ..` against the library
 *    called directly (a second path through the same solver: argument
 *    handling, per-body reference points and hydrostatics, the writer). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>

#include "hydro/hydro_db.h"
#include "test_cli_util.h"

/* A box barge of width x length x draft (height 2 draft) with panel size h,
 * its lid merged in when lid, shifted by (dx, dy). */
static hd_mesh *box(double width, double length, double draft, double h, int lid, double dx,
                    double dy) {
  hd_barge_def d = hd_barge_default();
  d.width = width;
  d.length = length;
  d.draft = draft;
  d.height = 2 * draft;
  d.panel_size = h;
  d.nopen = 0;
  char err[256] = "";
  hd_mesh *m = hd_barge_mesh(&d, err, sizeof err);
  if (!m) printf("  %s\n", err);
  assert_non_null(m);
  if (lid) {
    hd_mesh *l = hd_barge_lid(&d, err, sizeof err), *b = hd_mesh_merge(m, l);
    assert_non_null(b);
    hd_mesh_free(l);
    hd_mesh_free(m);
    m = b;
  }
  for (int v = 0; v < m->nvert; v++) {
    m->x[v] += dx;
    m->y[v] += dy;
  }
  return m;
}

/* The panels of m whose centroid has sign(x) = side (lid panels: all to side > 0). */
static hd_mesh *half(const hd_mesh *m, int side) {
  double *xyz = calloc((size_t)m->npanel * 12, sizeof *xyz);
  int *nv = calloc((size_t)m->npanel, sizeof *nv), n = 0;
  assert_non_null(xyz);
  assert_non_null(nv);
  for (int p = 0; p < m->npanel; p++) {
    double nrm[3], a, c[3];
    hd_mesh_panel_geometry(m, p, nrm, &a, c);
    int lid = fabs(c[2]) < 1e-12 && fabs(nrm[2]) > 0.99;
    if (lid ? side < 0 : (c[0] > 0) != (side > 0)) continue;
    nv[n] = hd_mesh_panel_nv(m, p);
    for (int k = 0; k < nv[n]; k++) {
      int v = m->v[4 * p + k];
      xyz[12 * n + 3 * k] = m->x[v];
      xyz[12 * n + 3 * k + 1] = m->y[v];
      xyz[12 * n + 3 * k + 2] = m->z[v];
    }
    n++;
  }
  char err[256] = "";
  hd_mesh *h = hd_mesh_from_panels(n, xyz, nv, 1e-9, 0, err, sizeof err);
  if (!h) printf("  %s\n", err);
  assert_non_null(h);
  free(xyz);
  free(nv);
  return h;
}

static hd_bem_solver *make(const hd_mesh *const *m, int nb, const double (*ref)[3], int sym,
                           hd_bem_info *info) {
  hd_bem_def def = hd_bem_default();
  def.symmetry = sym;
  hd_bem_solver *s = NULL;
  char err[256] = "";
  int rc = hd_bem_solver_create_bodies(m, nb, &def, ref, &s, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
  if (info) assert_int_equal(hd_bem_solver_info(s, 1, info), 0);
  assert_int_equal(hd_bem_solver_nbody(s), nb);
  return s;
}

static void solve(const hd_bem_solver *s, double w, int nh, const double *head, double *A,
                  double *B, double complex *X, double complex *Xh) {
  char err[256] = "";
  int rc = hd_bem_solver_solve_bodies(s, w, nh, head, A, B, X, NULL, Xh, NULL, err, sizeof err);
  if (rc) printf("  %s\n", err);
  assert_int_equal(rc, 0);
}

static double maxabs(const double *a, int n) {
  double s = 0;
  for (int k = 0; k < n; k++) s = fmax(s, fabs(a[k]));
  return s;
}

/* Split hull: the rigid sum of the two halves is the whole. */
static void test_split_hull(void **state) {
  (void)state;
  hd_mesh *whole = box(40, 40, 4, 4, 1, 0, 0);
  hd_mesh *h1 = half(whole, 1), *h2 = half(whole, -1);
  const hd_mesh *one[1] = {whole}, *two[2] = {h1, h2};
  const double ref[2][3] = {{1.5, -0.7, -1.0}, {1.5, -0.7, -1.0}};
  hd_bem_info i1, i2;
  hd_bem_solver *s1 = make(one, 1, ref, 1, &i1), *s2 = make(two, 2, ref, 1, &i2);
  printf("  box 40 m, 4 m panels + lid: %d + %d panels; whole: symmetry %d, %d systems; split: "
         "symmetry %d, %d systems of %d\n", i1.npanel, i1.nlid, i1.symmetry, i1.nsystem,
         i2.symmetry, i2.nsystem, i2.nunknown);
  assert_int_equal(i2.npanel, i1.npanel);
  assert_int_equal(i2.nlid, i1.nlid);
  assert_int_equal(i2.nbody, 2);
  assert_int_equal(i2.symmetry, HD_BEM_SYM_X | HD_BEM_SYM_Y); /* x = 0 maps half onto half */
  const double ws[3] = {0.0, INFINITY, 0.7}, head[2] = {0.3, 2.0};
  double worst = 0;
  for (int k = 0; k < 3; k++) {
    double w = ws[k], A1[36], B1[36], A2[144], B2[144], As[36] = {0}, Bs[36] = {0};
    double complex X1[12], X2[24], Xh1[12], Xh2[24];
    int nh = k == 2 ? 2 : 0;
    solve(s1, w, nh, head, A1, B1, nh ? X1 : NULL, nh ? Xh1 : NULL);
    solve(s2, w, nh, head, A2, B2, nh ? X2 : NULL, nh ? Xh2 : NULL);
    for (int i = 0; i < 12; i++)
      for (int j = 0; j < 12; j++) {
        As[6 * (i % 6) + j % 6] += A2[12 * i + j];
        Bs[6 * (i % 6) + j % 6] += B2[12 * i + j];
      }
    double dA[36], dB[36];
    for (int i = 0; i < 36; i++) dA[i] = As[i] - A1[i], dB[i] = Bs[i] - B1[i];
    double eA = maxabs(dA, 36) / maxabs(A1, 36), eB = nh ? maxabs(dB, 36) / maxabs(B1, 36) : 0;
    double eX = 0, sX = 0, eH = 0;
    for (int h = 0; h < nh; h++)
      for (int i = 0; i < 6; i++) {
        sX = fmax(sX, cabs(X1[6 * h + i]));
        eX = fmax(eX, cabs(X2[12 * h + i] + X2[12 * h + 6 + i] - X1[6 * h + i]));
        eH = fmax(eH, cabs(Xh2[12 * h + i] + Xh2[12 * h + 6 + i] - Xh1[6 * h + i]));
      }
    if (sX > 0) eX /= sX, eH /= sX;
    printf("    w %.2f: sum of the halves vs whole: A %.1e, B %.1e, X %.1e, Haskind X %.1e\n", w,
           eA, eB, eX, eH);
    worst = fmax(worst, fmax(fmax(eA, eB), fmax(eX, eH)));
    /* the two halves are really coupled: body 1's heave on body 2 */
    printf("      heave coupling A_3,9 %.4g of A_3,3 %.4g kg\n", A2[12 * 2 + 8], A2[12 * 2 + 2]);
    assert_true(fabs(A2[12 * 2 + 8]) > 1e-2 * fabs(A2[12 * 2 + 2]));
  }
  assert_true(worst < 1e-9);
  hd_bem_solver_free(s1);
  hd_bem_solver_free(s2);
  hd_mesh_free(whole);
  hd_mesh_free(h1);
  hd_mesh_free(h2);
}

/* Two different boxes side by side: symmetry (y = 0 only) against the full
 * solve, reciprocity, positive damping, Newman's far-field relation for the
 * whole 12 x 12 damping and Haskind's relation per body. */
enum { NHEAD = 16 };

static void test_two_boxes(void **state) {
  (void)state;
  hd_mesh *a = box(10, 10, 4, 2, 1, -9, 0), *b = box(6, 12, 3, 2, 1, 8, 0);
  const hd_mesh *m[2] = {a, b};
  const double ref[2][3] = {{-9, 0, -1}, {8, 0.5, 0}};
  hd_bem_info is, inos;
  hd_bem_solver *ss = make(m, 2, ref, 1, &is), *sf = make(m, 2, ref, 0, &inos);
  printf("  boxes 10x10x4 and 6x12x3 m, gap 9 m: %d + %d panels, symmetry %d (%d systems of %d), "
         "none: %d\n", is.npanel, is.nlid, is.symmetry, is.nsystem, is.nunknown, inos.nunknown);
  assert_int_equal(is.symmetry, HD_BEM_SYM_Y);
  assert_int_equal(inos.symmetry, 0);
  double head[NHEAD];
  for (int h = 0; h < NHEAD; h++) head[h] = 2 * M_PI * h / NHEAD;
  const double ws[3] = {0.5, 0.9, 1.4}, rho = 1025, g = 9.81;
  double wrec = 0, wsym = 0, wneg = 0, whask = 0, wnew = 0;
  for (int k = 0; k < 3; k++) {
    double A[144], B[144], Af[144], Bf[144];
    double complex X[12 * NHEAD], Xh[12 * NHEAD], Xf[12 * NHEAD], Xhf[12 * NHEAD];
    solve(ss, ws[k], NHEAD, head, A, B, X, Xh);
    solve(sf, ws[k], NHEAD, head, Af, Bf, Xf, Xhf);
    /* symmetry vs none */
    double esym = 0, sX = 0;
    for (int i = 0; i < 144; i++)
      esym = fmax(esym, fmax(fabs(A[i] - Af[i]) / maxabs(Af, 144), fabs(B[i] - Bf[i]) / maxabs(Bf, 144)));
    for (int i = 0; i < 12 * NHEAD; i++) sX = fmax(sX, cabs(Xf[i]));
    for (int i = 0; i < 12 * NHEAD; i++)
      esym = fmax(esym, fmax(cabs(X[i] - Xf[i]), cabs(Xh[i] - Xhf[i])) / sX);
    /* The translations (surge, sway, heave) of both bodies. */
    const int dof[6] = {0, 1, 2, 6, 7, 8};
    double erec = 0, enew = 0;
    int ri = 0, rj = 0, ni = 0, nj = 0;
    for (int u = 0; u < 6; u++)
      for (int v = 0; v < 6; v++) {
        int i = dof[u], j = dof[v];
        double sa = sqrt(fabs(A[13 * i] * A[13 * j])), sb = sqrt(fabs(B[13 * i] * B[13 * j]));
        double e = fmax(fabs(A[12 * i + j] - A[12 * j + i]) / sa, fabs(B[12 * i + j] - B[12 * j + i]) / sb);
        if (i / 6 != j / 6 && e > erec) erec = e, ri = i, rj = j;
        /* Newman: B_ij = K w / (4 pi rho g^2) Re int X_i conj(X_j) d beta */
        double complex in = 0;
        for (int h = 0; h < NHEAD; h++) in += X[12 * h + i] * conj(X[12 * h + j]) * 2 * M_PI / NHEAD;
        double K = ws[k] * ws[k] / g, bn = K * ws[k] / (4 * M_PI * rho * g * g) * creal(in);
        if (fabs(B[12 * i + j] - bn) / sb > enew) enew = fabs(B[12 * i + j] - bn) / sb, ni = i, nj = j;
      }
    /* damping positive semi-definite: eigenvalues of its symmetric part */
    double Bsym[144], ev[12];
    for (int i = 0; i < 12; i++)
      for (int j = 0; j < 12; j++) Bsym[12 * i + j] = 0.5 * (B[12 * i + j] + B[12 * j + i]);
    assert_int_equal(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 12, Bsym, 12, ev), 0);
    double neg = -ev[0] / ev[11];
    /* Haskind per body and translation DOF, relative to its largest |X| over the headings */
    double eh = 0;
    for (int u = 0; u < 6; u++) {
      double big = 0, e = 0;
      for (int h = 0; h < NHEAD; h++) {
        big = fmax(big, cabs(X[12 * h + dof[u]]));
        e = fmax(e, cabs(X[12 * h + dof[u]] - Xh[12 * h + dof[u]]));
      }
      eh = fmax(eh, e / big);
    }
    printf("    w %.2f: symmetry vs none %.1e; reciprocity %.2e (DOFs %d, %d); B eigenvalues %.3g "
           ".. %.3g; Newman %.2e (%d, %d); Haskind vs diffraction %.2e; A_3,9 %.5g vs A_9,3 %.5g kg\n",
           ws[k], esym, erec, ri + 1, rj + 1, ev[0], ev[11], enew, ni + 1, nj + 1, eh, A[12 * 2 + 8], A[12 * 8 + 2]);
    wsym = fmax(wsym, esym);
    wrec = fmax(wrec, erec);
    wneg = fmax(wneg, neg);
    whask = fmax(whask, eh);
    wnew = fmax(wnew, enew);
    assert_true(fabs(A[12 * 2 + 8]) > 1e-3 * sqrt(A[13 * 2] * A[13 * 8])); /* coupled */
  }
  printf("  worst: reciprocity %.2e, lowest/highest B eigenvalue %.1e, Newman %.2e, Haskind %.2e\n",
         wrec, -wneg, wnew, whask);
  assert_true(wsym < 1e-9);
  assert_true(wrec < 0.05);
  assert_true(wneg < 1e-3);
  assert_true(wnew < 0.05);
  assert_true(whask < 0.05);
  hd_bem_solver_free(ss);
  hd_bem_solver_free(sf);
  hd_mesh_free(a);
  hd_mesh_free(b);
}

/* A mirror pair: x = 0 maps box 1 onto box 2. Parity systems against the full system. */
static void test_mirror_pair(void **state) {
  (void)state;
  hd_mesh *a = box(10, 8, 4, 2, 1, -9, 0), *b = box(10, 8, 4, 2, 1, 9, 0);
  const hd_mesh *m[2] = {a, b};
  const double ref[2][3] = {{-9, 0.3, -1}, {7, -0.2, 0}};
  hd_bem_info is, inos;
  hd_bem_solver *ss = make(m, 2, ref, 1, &is), *sf = make(m, 2, ref, 0, &inos);
  printf("  mirror pair of 10x8x4 m boxes, gap 8 m: symmetry %d (%d systems of %d), none: %d\n",
         is.symmetry, is.nsystem, is.nunknown, inos.nunknown);
  assert_int_equal(is.symmetry, HD_BEM_SYM_X | HD_BEM_SYM_Y);
  assert_int_equal(is.nsystem, 4);
  const double ws[3] = {0.0, INFINITY, 0.8}, head[2] = {0.3, 2.0};
  double worst = 0;
  for (int k = 0; k < 3; k++) {
    double A[144], B[144], Af[144], Bf[144];
    double complex X[24], Xh[24], Xf[24], Xhf[24];
    int nh = k == 2 ? 2 : 0;
    solve(ss, ws[k], nh, head, A, B, nh ? X : NULL, nh ? Xh : NULL);
    solve(sf, ws[k], nh, head, Af, Bf, nh ? Xf : NULL, nh ? Xhf : NULL);
    double e = 0, sX = 0;
    for (int i = 0; i < 144; i++) {
      e = fmax(e, fabs(A[i] - Af[i]) / maxabs(Af, 144));
      if (nh) e = fmax(e, fabs(B[i] - Bf[i]) / maxabs(Bf, 144));
    }
    for (int i = 0; nh && i < 24; i++) sX = fmax(sX, cabs(Xf[i]));
    for (int i = 0; nh && i < 24; i++) e = fmax(e, fmax(cabs(X[i] - Xf[i]), cabs(Xh[i] - Xhf[i])) / sX);
    printf("    w %.2f: symmetric vs full %.1e; heave coupling A_3,9 %.5g kg\n", ws[k], e, A[12 * 2 + 8]);
    worst = fmax(worst, e);
  }
  assert_true(worst < 1e-9);
  hd_bem_solver_free(ss);
  hd_bem_solver_free(sf);
  hd_mesh_free(a);
  hd_mesh_free(b);
}

/* Two identical small boxes 40 widths apart. */
static void test_wide_spacing(void **state) {
  (void)state;
  const double D = 10, dist = 400;
  hd_mesh *a = box(D, D, 4, 2.5, 1, -dist / 2, 0), *b = box(D, D, 4, 2.5, 1, dist / 2, 0);
  hd_mesh *iso = box(D, D, 4, 2.5, 1, -dist / 2, 0);
  const hd_mesh *m2[2] = {a, b}, *m1[1] = {iso};
  const double ref[2][3] = {{-dist / 2, 0, 0}, {dist / 2, 0, 0}};
  hd_bem_solver *s2 = make(m2, 2, ref, 1, NULL), *s1 = make(m1, 1, ref, 1, NULL);
  /* No waves. At omega = 0 (rigid lid) a heaving box is a source of strength
   * S (its waterplane area) with its image: phi = S / (2 pi R) at the other
   * box, A_3,9 = rho S^2 / (2 pi d) (corrections O((D / d)^2)); the diagonal
   * blocks are the isolated box's. At omega = infinity (phi = 0 on z = 0) the
   * images cancel the sources: the coupling is below 1e-4. */
  const double lim[2] = {0.0, INFINITY};
  for (int k = 0; k < 2; k++) {
    double A2[144], A1[36], e = 0, c = 0;
    solve(s2, lim[k], 0, NULL, A2, NULL, NULL, NULL);
    solve(s1, lim[k], 0, NULL, A1, NULL, NULL, NULL);
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) {
        e = fmax(e, fabs(A2[12 * i + j] - A1[6 * i + j]) / maxabs(A1, 36));
        e = fmax(e, fabs(A2[12 * (6 + i) + 6 + j] - A1[6 * i + j]) / maxabs(A1, 36));
        c = fmax(c, fabs(A2[12 * i + 6 + j]) / maxabs(A1, 36));
      }
    double src = 1025 * D * D * D * D / (2 * M_PI * dist);
    printf("  w %s: diagonal blocks vs isolated %.1e, largest coupling %.1e of the largest A; "
           "A_3,9 %.5g kg (source estimate rho S^2 / (2 pi d) at w = 0: %.5g kg)\n",
           k ? "inf" : "0", e, c, A2[12 * 2 + 8], src);
    assert_true(e < 1e-4);
    if (k == 0) assert_true(fabs(A2[12 * 2 + 8] - src) < 0.01 * src);
    else assert_true(c < 1e-4);
  }
  /* finite frequency: the cross heave damping in the far field */
  const double ws[3] = {0.5, 0.6, 0.7};
  for (int k = 0; k < 3; k++) {
    double A2[144], B2[144], A1[36], B1[36];
    solve(s2, ws[k], 0, NULL, A2, B2, NULL, NULL);
    solve(s1, ws[k], 0, NULL, A1, B1, NULL, NULL);
    double kw = ws[k] * ws[k] / 9.81, J0 = j0(kw * dist);
    double b33 = B1[14], b12 = B2[12 * 2 + 8], ediag = fabs(B2[12 * 2 + 2] - b33) / b33;
    printf("  w %.2f, k d %.1f: B33 isolated %.4g, in the pair %.4g (%.1e); cross %.4g, "
           "far field B33 J0(k d) %.4g (difference %.1e of B33)\n", ws[k], kw * dist, b33,
           B2[12 * 2 + 2], ediag, b12, b33 * J0, fabs(b12 - b33 * J0) / b33);
    assert_true(fabs(b12 - b33 * J0) < 0.03 * b33);
    assert_true(ediag < 0.03);
  }
  hd_bem_solver_free(s1);
  hd_bem_solver_free(s2);
  hd_mesh_free(a);
  hd_mesh_free(b);
  hd_mesh_free(iso);
}

/* The WAMIT files of two bodies read back as a two-body database. */
static void test_wamit_two_bodies(void **state) {
  (void)state;
  hd_mesh *a = box(10, 10, 4, 2.5, 1, -9, 0), *b = box(6, 12, 3, 3, 0, 8, 0);
  const hd_mesh *m[2] = {a, b};
  const double ref[2][3] = {{-9, 0, 0}, {8, 0, 0}};
  hd_bem_solver *s = make(m, 2, ref, 1, NULL);
  double w[2] = {0.6, 1.1}, head[1] = {0.5}, A[2 * 144], B[2 * 144], A0[144], Ainf[144];
  double complex X[2 * 12];
  for (int k = 0; k < 2; k++) solve(s, w[k], 1, head, A + 144 * k, B + 144 * k, X + 12 * k, NULL);
  solve(s, 0.0, 0, NULL, A0, NULL, NULL, NULL);
  solve(s, INFINITY, 0, NULL, Ainf, NULL, NULL, NULL);
  double C[144] = {0};
  for (int bd = 0; bd < 2; bd++) {
    hd_mesh_hydrostatics hs;
    assert_int_equal(hd_mesh_hydrostatics_compute(m[bd], 1025, 9.81, ref[bd], 0.0, NULL, &hs), 0);
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) C[12 * (6 * bd + i) + 6 * bd + j] = hs.C[6 * i + j];
  }
  hd_bem_table t = {1025, 9.81, 2, w, A, B, A0, Ainf, 1, head, X, C, 0, NULL, 2};
  char root[512], err[512] = "";
  snprintf(root, sizeof root, "%s/test_bem_multibody", HD_BUILD_DIR);
  assert_int_equal(hd_bem_write_wamit(root, &t, err, sizeof err), 0);
  hd_hydro_db *db = hd_wamit_read(root, 1025, 9.81, 1.0, err, sizeof err);
  if (!db) printf("  %s\n", err);
  assert_non_null(db);
  assert_int_equal(db->nbody, 2);
  assert_int_equal(db->ndof, 12);
  double e = 0;
  for (int i = 0; i < 288; i++) {
    double sa = sqrt(fabs(A[(i / 144) * 144 + 13 * (i % 144 / 12)] * A[(i / 144) * 144 + 13 * (i % 12)]));
    if (fabs(db->A[i] - A[i]) > 1e-12 * sa + 1e-10 * sa) e = fmax(e, fabs(db->A[i] - A[i]) / sa);
  }
  double ex = 0, sx = 0;
  for (int i = 0; i < 24; i++) {
    sx = fmax(sx, cabs(X[i]));
    ex = fmax(ex, cabs(db->X_re[i] + I * db->X_im[i] - X[i]));
  }
  printf("  read back: %d bodies, A relative %.1e, X %.1e, C_33 body 2 %.6g N/m (%.6g)\n",
         db->nbody, e, ex / sx, db->C[12 * 8 + 8], C[12 * 8 + 8]);
  assert_true(e < 1e-11);
  assert_true(ex / sx < 1e-11);
  assert_true(fabs(db->C[12 * 8 + 8] - C[12 * 8 + 8]) < 1e-9 * C[12 * 8 + 8]);
  assert_true(db->C[12 * 2 + 8] == 0);
  hd_hydro_db_free(db);
  hd_bem_solver_free(s);
  hd_mesh_free(a);
  hd_mesh_free(b);
}

static void test_cli_two_bodies(void **state) {
  (void)state;
  char dir[600], ga[800], gb[800], root[800], args[3000], err[512] = "";
  snprintf(dir, sizeof dir, "%s", HD_BUILD_DIR);
  snprintf(ga, sizeof ga, "%s/test_bem_mb_a.gdf", dir);
  snprintf(gb, sizeof gb, "%s/test_bem_mb_b.gdf", dir);
  snprintf(root, sizeof root, "%s/test_bem_mb_cli", dir);
  hd_mesh *a = box(10, 10, 4, 2.5, 1, -9, 0), *b = box(6, 12, 3, 3, 0, 8, 0);
  assert_int_equal(hd_mesh_write_gdf(a, ga, 9.81, err, sizeof err), 0);
  assert_int_equal(hd_mesh_write_gdf(b, gb, 9.81, err, sizeof err), 0);
  snprintf(args, sizeof args,
           "bem '%s' '%s' --ref -9,0,-1 --ref 8,0.5,0 --periods 9 --headings 0,60 --digits 15 "
           "--threads 1 -q -o '%s'", ga, gb, root);
  cli_result r = run_cli(dir, args);
  printf("%s%s", r.out, r.err);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "(2 bodies)"));
  result_free(&r);
  hd_hydro_db *db = hd_wamit_read(root, 1025, 9.81, 1.0, err, sizeof err);
  if (!db) printf("  %s\n", err);
  assert_non_null(db);
  assert_int_equal(db->nbody, 2);
  /* the library on the same meshes as the CLI reads them (the .gdf's lid split off and merged
   * back: same panels) */
  hd_mesh *ra = hd_mesh_read(ga, err, sizeof err), *rb = hd_mesh_read(gb, err, sizeof err);
  assert_non_null(ra);
  assert_non_null(rb);
  hd_mesh *ha = NULL, *la = NULL, *hb = NULL, *lb = NULL;
  assert_int_equal(hd_mesh_split_lid(ra, 1e-9, &ha, &la), 0);
  assert_int_equal(hd_mesh_split_lid(rb, 1e-9, &hb, &lb), 0);
  assert_non_null(la);
  assert_null(lb);
  hd_mesh_orient(ha);
  hd_mesh *ma = hd_mesh_merge(ha, la);
  const hd_mesh *m[2] = {ma, hb};
  const double ref[2][3] = {{-9, 0, -1}, {8, 0.5, 0}};
  hd_bem_solver *s = make(m, 2, ref, 1, NULL);
  double A[144], B[144], head[2] = {0, M_PI / 3};
  double complex X[24];
  solve(s, 2 * M_PI / 9, 2, head, A, B, X, NULL);
  double eA = 0, eX = 0, sX = 0;
  for (int i = 0; i < 144; i++) {
    double sc = sqrt(fabs(A[13 * (i / 12)] * A[13 * (i % 12)]));
    eA = fmax(eA, fabs(db->A[i] - A[i]) / sc);
    sc = sqrt(fabs(B[13 * (i / 12)] * B[13 * (i % 12)]));
    eA = fmax(eA, fabs(db->B[i] - B[i]) / sc);
  }
  for (int i = 0; i < 24; i++) {
    sX = fmax(sX, cabs(X[i]));
    eX = fmax(eX, cabs(db->X_re[i] + I * db->X_im[i] - X[i]));
  }
  /* hydrostatics of body 2 about its own point: C33 = rho g 72, C35 = -rho g int x dA */
  double c33 = 1025 * 9.81 * 72;
  printf("  CLI vs library: A, B %.1e (of sqrt(M_ii M_jj)), X %.1e; body 2 C33 %.6g N/m (rho g "
         "A_wp %.6g), C35 %.4g N (0: waterplane centred on its x)\n", eA, eX / sX,
         db->C[12 * 8 + 8], c33, db->C[12 * 8 + 10]);
  assert_true(eA < 1e-12);
  assert_true(eX / sX < 1e-12);
  assert_true(fabs(db->C[12 * 8 + 8] - c33) < 1e-9 * c33);
  assert_true(fabs(db->C[12 * 8 + 10]) < 1e-6 * c33);
  assert_true(db->C[12 * 2 + 8] == 0);
  hd_hydro_db_free(db);
  /* the Froude-Krylov and scattering parts carry the 12 modes too */
  char fk[900];
  snprintf(fk, sizeof fk, "%s.3sc", root);
  hd_hydro_db *sc = hd_wamit_read(root, 1025, 9.81, 1.0, err, sizeof err);
  assert_non_null(sc);
  hd_hydro_db_free(sc);
  char *txt = slurp(fk);
  assert_non_null(txt);
  assert_non_null(strstr(txt, "   12 "));
  free(txt);
  /* --ref neither once nor once per body */
  snprintf(args, sizeof args, "bem '%s' '%s' --ref 0,0,0 --ref 1,0,0 --ref 2,0,0 --periods 9 -o '%s'",
           ga, gb, root);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 1);
  printf("  %s", r.err);
  assert_non_null(strstr(r.err, "--ref"));
  result_free(&r);
  hd_bem_solver_free(s);
  hd_mesh_free(a);
  hd_mesh_free(b);
  hd_mesh_free(ra);
  hd_mesh_free(rb);
  hd_mesh_free(ha);
  hd_mesh_free(la);
  hd_mesh_free(hb);
  hd_mesh_free(ma);
}

static void test_owc_piston(void **state) {
  (void)state;
  hd_barge_def d = hd_barge_default();
  d.width = d.length = 20;
  d.height = 8;
  d.draft = 4;
  d.panel_size = 2;
  d.nopen = 1;
  d.open[0] = (hd_barge_opening){{0, 0}, {6, 6}, 0};
  const double depth = 0.05, S = 36, rho = 1025, g = 9.81;
  char err[256] = "";
  hd_mesh *hull = NULL, *pist[1] = {NULL};
  int np = 0;
  assert_int_equal(hd_bem_owc_pistons(&d, depth, &hull, pist, &np, err, sizeof err), 0);
  assert_int_equal(np, 1);
  hd_mesh *lid = hd_barge_lid(&d, err, sizeof err), *hl = hd_mesh_merge(hull, lid);
  /* the same capped hull as one body */
  hd_barge_def c = d;
  c.open[0].cap_depth = depth;
  hd_mesh *capped = hd_barge_mesh(&c, err, sizeof err), *cl = hd_mesh_merge(capped, lid);
  assert_non_null(cl);
  const hd_mesh *two[2] = {hl, pist[0]}, *one[1] = {cl};
  const double ref[2][3] = {{0.5, -0.3, -1}, {0.5, -0.3, -1}};
  hd_bem_info i2;
  hd_bem_solver *s2 = make(two, 2, ref, 1, &i2), *s1 = make(one, 1, ref, 1, NULL);
  double pa = 0;
  for (int p = 0; p < pist[0]->npanel; p++) {
    double n[3], a, ctr[3];
    hd_mesh_panel_geometry(pist[0], p, n, &a, ctr);
    pa += a;
    assert_true(n[2] < -0.999 && fabs(ctr[2] + depth) < 1e-12);
  }
  printf("  barge 20 m, 6 x 6 m chamber, 2 m panels: %d wetted + %d lid panels, piston %d panels "
         "(%.6g m^2) at %.2f m, symmetry %d\n", i2.npanel, i2.nlid, pist[0]->npanel, pa, depth,
         i2.symmetry);
  assert_true(fabs(pa - S) < 1e-9);
  assert_int_equal(i2.symmetry, HD_BEM_SYM_X | HD_BEM_SYM_Y);
  const double head[1] = {0.4}, wsum[3] = {0.0, INFINITY, 0.8};
  double worst = 0;
  for (int k = 0; k < 3; k++) {
    double A2[144], B2[144], A1[36], B1[36], As[36] = {0}, Bs[36] = {0};
    double complex X2[12], X1[6];
    int nh = k == 2;
    solve(s2, wsum[k], nh, head, A2, B2, nh ? X2 : NULL, NULL);
    solve(s1, wsum[k], nh, head, A1, B1, nh ? X1 : NULL, NULL);
    for (int i = 0; i < 12; i++)
      for (int j = 0; j < 12; j++) {
        As[6 * (i % 6) + j % 6] += A2[12 * i + j];
        Bs[6 * (i % 6) + j % 6] += B2[12 * i + j];
      }
    double e = 0;
    for (int i = 0; i < 36; i++)
      e = fmax(e, fmax(fabs(As[i] - A1[i]) / maxabs(A1, 36), nh ? fabs(Bs[i] - B1[i]) / maxabs(B1, 36) : 0));
    for (int i = 0; nh && i < 6; i++) e = fmax(e, cabs(X2[i] + X2[6 + i] - X1[i]) / cabs(X1[2]));
    worst = fmax(worst, e);
  }
  printf("    barge + piston moving together vs the capped barge: %.1e\n", worst);
  assert_true(worst < 1e-9);
  /* the piston's heave over frequency */
  double col = rho * S * (d.draft - depth), wres = NAN, fprev = NAN, wprev = 0, bmax = 0, wbmax = 0;
  double amin = INFINITY;
  for (double w = 0.5; w <= 2.0 + 1e-9; w += 0.05) {
    double A2[144], B2[144];
    solve(s2, w, 0, NULL, A2, B2, NULL, NULL);
    double a = A2[12 * 8 + 8], b = B2[12 * 8 + 8], f = rho * g * S - w * w * a;
    amin = fmin(amin, a);
    /* positive where converged: above 1.5 rad/s B_pp is below a quarter of its peak and the
     * 2 m panels' error (about 600 N s/m, 1 m against 2 m) turns it negative from 1.67 rad/s */
    if (w < 1.5 + 1e-9) assert_true(b > 0);
    if (b > bmax) bmax = b, wbmax = w;
    if (isnan(wres) && !isnan(fprev) && fprev > 0 && f <= 0) wres = wprev + (w - wprev) * fprev / (fprev - f);
    fprev = f;
    wprev = w;
  }
  double wcol = sqrt(g / (d.draft - depth)), wfuk = sqrt(g / (d.draft + 0.41 * sqrt(S)));
  printf("    piston heave: A_pp min %.4g kg (column mass %.4g kg); resonance %.3f rad/s (bare "
         "column %.3f, Fukuda %.3f: %+.1f %%), B_pp peak %.4g N s/m at %.2f rad/s\n", amin, col,
         wres, wcol, wfuk, 100 * (wres / wfuk - 1), bmax, wbmax);
  assert_true(amin > col);
  assert_true(wres < wcol);
  assert_true(fabs(wres / wfuk - 1) < 0.15);
  hd_bem_solver_free(s1);
  hd_bem_solver_free(s2);
  hd_mesh_free(hull);
  hd_mesh_free(pist[0]);
  hd_mesh_free(lid);
  hd_mesh_free(hl);
  hd_mesh_free(capped);
  hd_mesh_free(cl);
  /* bad input */
  assert_int_equal(hd_bem_owc_pistons(&d, 5.0, &hull, pist, &np, err, sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  d.nopen = 0;
  assert_int_equal(hd_bem_owc_pistons(&d, depth, &hull, pist, &np, err, sizeof err), HD_EINVAL);
  printf("  %s\n", err);
}

/* `hydrode bem barge:owc4 --pistons 0.05`: hull and four chamber pistons. */
static void test_cli_pistons(void **state) {
  (void)state;
  char dir[600], root[800], args[2000], err[512] = "";
  snprintf(dir, sizeof dir, "%s", HD_BUILD_DIR);
  snprintf(root, sizeof root, "%s/test_bem_mb_pistons", dir);
  snprintf(args, sizeof args,
           "bem barge:owc4 --panel-size 4 --pistons 0.05 --periods 8 --digits 15 -q -o '%s'", root);
  cli_result r = run_cli(dir, args);
  printf("%s%s", r.out, r.err);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "(5 bodies: hull and chamber pistons)"));
  result_free(&r);
  const double rho = 1025, g = 9.81;
  hd_hydro_db *db = hd_wamit_read(root, rho, g, 1.0, err, sizeof err);
  if (!db) printf("  %s\n", err);
  assert_non_null(db);
  assert_int_equal(db->nbody, 5);
  /* the library on the same bodies */
  hd_barge_def d;
  assert_int_equal(hd_barge_preset("owc4", &d), 0);
  d.panel_size = 4;
  hd_mesh *hull = NULL, *pist[4] = {NULL}, *lid = hd_barge_lid(&d, err, sizeof err);
  int np = 0;
  assert_int_equal(hd_bem_owc_pistons(&d, 0.05, &hull, pist, &np, err, sizeof err), 0);
  assert_int_equal(np, 4);
  hd_mesh *hl = hd_mesh_merge(hull, lid);
  const hd_mesh *m[5] = {hl, pist[0], pist[1], pist[2], pist[3]};
  double ref[5][3] = {{0, 0, 0}};
  for (int k = 0; k < 4; k++) ref[1 + k][0] = d.open[k].center[0], ref[1 + k][1] = d.open[k].center[1];
  hd_bem_solver *s = make(m, 5, (const double(*)[3])ref, 1, NULL);
  static double A[900], B[900];
  solve(s, 2 * M_PI / 8, 0, NULL, A, B, NULL, NULL);
  double e = 0;
  for (int i = 0; i < 900; i++) {
    double sa = sqrt(fabs(A[31 * (i / 30)] * A[31 * (i % 30)]));
    if (sa > 0) e = fmax(e, fabs(db->A[i] - A[i]) / sa);
  }
  /* hydrostatics: the hull's waterplane without the chambers (1500 m^2, hd_mesh.h), each
   * piston its 5 x 5 m chamber */
  double c33 = db->C[30 * 2 + 2], p33 = db->C[30 * 8 + 8], p44 = db->C[30 * 9 + 9];
  printf("  CLI vs library A %.1e; C33 hull %.7g N/m (rho g 1500 %.7g), piston %.7g (rho g 25 "
         "%.7g), piston C44 %.7g (rho g 25^2/12 %.7g); piston A33 %.4g kg (column %.4g kg)\n", e,
         c33, rho * g * 1500, p33, rho * g * 25, p44, rho * g * 625 / 12, A[30 * 8 + 8],
         rho * 25 * 3.95);
  assert_true(e < 1e-12);
  assert_true(fabs(c33 - rho * g * 1500) < 1e-9 * c33);
  assert_true(fabs(p33 - rho * g * 25) < 1e-9 * p33);
  assert_true(fabs(p44 - rho * g * 625 / 12) < 1e-9 * p44);
  assert_true(A[30 * 8 + 8] > rho * 25 * 3.95);
  hd_hydro_db_free(db);
  hd_bem_solver_free(s);
  for (int k = 0; k < 4; k++) hd_mesh_free(pist[k]);
  hd_mesh_free(hull);
  hd_mesh_free(lid);
  hd_mesh_free(hl);
  r = run_cli(dir, "bem barge:box --pistons 0.05 --periods 8 -o x");
  assert_int_equal(r.code, 1);
  printf("  %s", r.err);
  assert_non_null(strstr(r.err, "no chamber"));
  result_free(&r);
  r = run_cli(dir, "bem barge:owc4 barge:box --pistons 0.05 --periods 8 -o x");
  assert_int_equal(r.code, 1);
  printf("  %s", r.err);
  assert_non_null(strstr(r.err, "--pistons"));
  result_free(&r);
}

static void test_bad_input(void **state) {
  (void)state;
  hd_mesh *a = box(10, 10, 4, 5, 0, 0, 0);
  hd_bem_def def = hd_bem_default();
  hd_bem_solver *s = NULL;
  char err[256] = "";
  const hd_mesh *m[2] = {a, NULL};
  assert_int_equal(hd_bem_solver_create_bodies(m, 2, &def, NULL, &s, err, sizeof err), HD_EINVAL);
  assert_null(s);
  assert_int_equal(hd_bem_solver_create_bodies(m, 0, &def, NULL, &s, err, sizeof err), HD_EINVAL);
  /* a body entirely above water: named */
  hd_mesh *dry = box(10, 10, 4, 5, 0, 30, 0);
  for (int v = 0; v < dry->nvert; v++) dry->z[v] += 10;
  m[1] = dry;
  assert_int_equal(hd_bem_solver_create_bodies(m, 2, &def, NULL, &s, err, sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  assert_non_null(strstr(err, "body 2"));
  const double bad[2][3] = {{0, 0, 0}, {NAN, 0, 0}};
  m[1] = a;
  assert_int_equal(hd_bem_solver_create_bodies(m, 2, &def, bad, &s, err, sizeof err), HD_EINVAL);
  assert_non_null(strstr(err, "body 2"));
  /* the 6x6 solve refuses a two-body solver */
  assert_int_equal(hd_bem_solver_create_bodies(m, 2, &def, NULL, &s, err, sizeof err), 0);
  double A[36];
  assert_int_equal(hd_bem_solver_solve(s, 0.5, 0, NULL, A, NULL, NULL, NULL, NULL, NULL, err,
                                       sizeof err), HD_EINVAL);
  printf("  %s\n", err);
  hd_bem_solver_free(s);
  hd_mesh_free(a);
  hd_mesh_free(dry);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_split_hull),       cmocka_unit_test(test_two_boxes),
      cmocka_unit_test(test_mirror_pair),
      cmocka_unit_test(test_wide_spacing),     cmocka_unit_test(test_wamit_two_bodies),
      cmocka_unit_test(test_owc_piston),       cmocka_unit_test(test_cli_two_bodies),
      cmocka_unit_test(test_cli_pistons),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
