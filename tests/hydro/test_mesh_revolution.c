/* Hulls of revolution (hydro/mesh_revolution.c) against exact polyhedral
 * formulas: every cross-section of an n-sector mesh is the regular n-gon
 * inscribed in the profile's circle, of area (n/2) r^2 sin(2 pi/n), and r is
 * linear in z along each segment, so the displaced volume is the frustum
 * formula pi h/3 (r0^2 + r0 r1 + r1^2) times the same factor
 * n sin(2 pi/n) / (2 pi), exactly. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define RHO 1025.0
#define G 9.80665

static double factor(int n) { return n * sin(2 * M_PI / n) / (2 * M_PI); }
static double frustum(double r0, double r1, double h) { return M_PI * h / 3 * (r0 * r0 + r0 * r1 + r1 * r1); }

static hd_mesh *make(const char *profile, double h, int ns, hd_revolution_def *d) {
  char err[256] = "";
  assert_int_equal(hd_revolution_parse(profile, d, err, sizeof err), 0);
  d->grading = 1; /* uniform rows, unless a test sets its own */
  d->panel_size = h;
  d->nsector = ns;
  hd_mesh *m = hd_revolution_mesh(d, err, sizeof err);
  if (!m) fprintf(stderr, "%s\n", err);
  assert_non_null(m);
  return m;
}

/* The tapered cylinder: volume, waterplane, check, symmetry. */
static void test_tapered(void **st) {
  (void)st;
  hd_revolution_def d;
  hd_mesh *m = make("3.25,0/3.25,-4/4.7,-12/4.7,-40", 2.0, 24, &d);
  char err[256] = "";
  assert_int_equal(hd_mesh_check(m, 1e-6, err, sizeof err), 0);
  hd_mesh_hydrostatics hs;
  assert_int_equal(hd_mesh_hydrostatics_compute(m, RHO, G, NULL, 0, NULL, &hs), 0);
  double V = factor(24) * (frustum(3.25, 3.25, 4) + frustum(3.25, 4.7, 8) + frustum(4.7, 4.7, 28));
  printf("tapered: %d panels, volume %.9f m^3 (exact %.9f), waterplane %.9f (exact %.9f)\n",
         m->npanel, hs.volume, V, hs.wp_area, factor(24) * M_PI * 3.25 * 3.25);
  assert_true(fabs(hs.volume - V) < 1e-9 * V);
  assert_true(fabs(hs.wp_area - factor(24) * M_PI * 3.25 * 3.25) < 1e-9 * hs.wp_area);
  /* Rows: 2 + 5 (8.13 m of cone) + 14 + 3 (the keel disc), 24 each. */
  assert_int_equal(m->npanel, 24 * (2 + 5 + 14 + 3));
  /* Every vertex has its mirror in x = 0 and in y = 0 to rounding. */
  for (int i = 0; i < m->nvert; i++) {
    int fx = 0, fy = 0;
    for (int j = 0; j < m->nvert && !(fx && fy); j++) {
      double dz = fabs(m->z[i] - m->z[j]);
      fx |= fabs(m->x[i] + m->x[j]) < 1e-12 && fabs(m->y[i] - m->y[j]) < 1e-12 && dz < 1e-12;
      fy |= fabs(m->x[i] - m->x[j]) < 1e-12 && fabs(m->y[i] + m->y[j]) < 1e-12 && dz < 1e-12;
    }
    assert_true(fx && fy);
  }
  /* Normals out of the hull: the keel's down, the wall's radially out. */
  for (int p = 0; p < m->npanel; p++) {
    double n[3], a, c[3];
    hd_mesh_panel_geometry(m, p, n, &a, c);
    double rr = hypot(c[0], c[1]);
    if (fabs(c[2] + 40) < 1e-9) assert_true(n[2] < -0.999999);
    else assert_true((n[0] * c[0] + n[1] * c[1]) / rr > 0.1);
  }
  hd_mesh_free(m);
}

/* Rows graded towards the keel edge (a 90 degree turn), on the wall and on
 * the keel disc: the first row 0.1 h to 0.12 h, each next at most 1.25 times the
 * previous, none above h; the waterline likewise; the cone's 10 degree turns
 * are not graded. */
static void test_grading(void **st) {
  (void)st;
  hd_revolution_def d;
  char err[256] = "";
  assert_int_equal(hd_revolution_parse("3.25,0/3.25,-4/4.7,-12/4.7,-40", &d, err, sizeof err), 0);
  assert_true(d.grading == 0.1);
  d.panel_size = 2;
  d.nsector = 24;
  hd_mesh *m = hd_revolution_mesh(&d, err, sizeof err);
  assert_non_null(m);
  assert_int_equal(hd_mesh_check(m, 1e-6, err, sizeof err), 0);
  /* The distinct heights of the wall's vertices (angle 0) below z = -12 and
   * the radii of the keel's, each run from the edge. */
  double zs[200], rs[200];
  int nz = 0, nr = 0;
  for (int i = 0; i < m->nvert; i++) {
    if (fabs(m->y[i]) > 1e-9 || m->x[i] < 0) continue;
    if (fabs(m->x[i] - 4.7) < 1e-9 && m->z[i] < -12 + 1e-9) zs[nz++] = m->z[i] + 40;
    if (fabs(m->z[i] + 40) < 1e-9) rs[nr++] = 4.7 - m->x[i];
  }
  for (int pass = 0; pass < 2; pass++) {
    double *v = pass ? rs : zs;
    int n = pass ? nr : nz;
    for (int i = 0; i < n; i++) /* sort ascending */
      for (int j = i + 1; j < n; j++)
        if (v[j] < v[i]) {
          double t = v[i];
          v[i] = v[j];
          v[j] = t;
        }
    printf("  %s rows from the keel edge: %.4f %.4f %.4f ... %.4f m (%d)\n", pass ? "keel" : "wall",
           v[1] - v[0], v[2] - v[1], v[3] - v[2], v[n - 1] - v[n - 2], n - 1);
    assert_true(fabs(v[0]) < 1e-9 && v[1] - v[0] >= 0.2 && v[1] - v[0] <= 0.24);
    for (int i = 1; i + 1 < n; i++) {
      double a = v[i] - v[i - 1], b = v[i + 1] - v[i];
      assert_true(b <= 2.0 + 1e-9);
      if (b > a) assert_true(b / a <= 1.25 + 1e-6);
    }
  }
  /* The waterline is graded as well (the waves' e^{Kz}): the first row below
   * z = 0 on the upper wall. */
  double ztop = -1e9;
  for (int i = 0; i < m->nvert; i++)
    if (fabs(m->y[i]) < 1e-9 && m->x[i] > 0 && m->z[i] < -1e-12) ztop = fmax(ztop, m->z[i]);
  printf("  first row below the waterline %.4f m\n", -ztop);
  assert_true(-ztop >= 0.2 && -ztop <= 0.24);
  /* The cone (z from -4 to -12) is cut into equal rows. */
  int n = 0;
  for (int i = 0; i < m->nvert; i++)
    n += fabs(m->y[i]) < 1e-9 && m->x[i] > 0 && m->z[i] < -4 + 1e-9 && m->z[i] > -12 - 1e-9;
  assert_int_equal(n, 6);
  hd_mesh_free(m);
}

/* Freeboard: the waterline becomes a row boundary; the deck closes the top;
 * the lid is a disc on the waterline vertices. */
static void test_freeboard_and_lid(void **st) {
  (void)st;
  hd_revolution_def d;
  hd_mesh *m = make("4,10/4,-3.5/6,-3.5/6,-5", 1.3, 0, &d);
  char err[256] = "";
  assert_int_equal(hd_mesh_check(m, 1e-6, err, sizeof err), 0);
  int ns = 4 * (int)ceil(2 * M_PI * 6 / 1.3 / 4);
  hd_mesh_hydrostatics hs;
  assert_int_equal(hd_mesh_hydrostatics_compute(m, RHO, G, NULL, 0, NULL, &hs), 0);
  double V = factor(ns) * (frustum(4, 4, 3.5) + frustum(6, 6, 1.5));
  printf("freeboard: %d sectors, volume %.9f (exact %.9f)\n", ns, hs.volume, V);
  assert_true(fabs(hs.volume - V) < 1e-9 * V);
  /* No panel crosses z = 0, and a ring of ns vertices lies on it. */
  int on0 = 0;
  for (int p = 0; p < m->npanel; p++) {
    double zmin = 1e9, zmax = -1e9;
    for (int k = 0; k < hd_mesh_panel_nv(m, p); k++) {
      zmin = fmin(zmin, m->z[m->v[4 * p + k]]);
      zmax = fmax(zmax, m->z[m->v[4 * p + k]]);
    }
    assert_false(zmin < -1e-12 && zmax > 1e-12);
  }
  for (int i = 0; i < m->nvert; i++) on0 += m->z[i] == 0.0;
  assert_int_equal(on0, ns);
  hd_mesh *lid = hd_revolution_lid(&d, err, sizeof err);
  assert_non_null(lid);
  double area = 0;
  for (int p = 0; p < lid->npanel; p++) {
    double n[3], a, c[3];
    hd_mesh_panel_geometry(lid, p, n, &a, c);
    assert_true(n[2] > 0.999999);
    area += a;
    for (int k = 0; k < hd_mesh_panel_nv(lid, p); k++) assert_true(lid->z[lid->v[4 * p + k]] == 0.0);
  }
  assert_true(fabs(area - factor(ns) * M_PI * 16) < 1e-9 * area);
  /* Each rim vertex of the lid is a waterline vertex of the hull. */
  for (int i = 0; i < lid->nvert; i++) {
    if (fabs(hypot(lid->x[i], lid->y[i]) - 4) > 1e-9) continue;
    int found = 0;
    for (int j = 0; j < m->nvert && !found; j++)
      found = m->z[j] == 0.0 && fabs(m->x[j] - lid->x[i]) < 1e-12 && fabs(m->y[j] - lid->y[i]) < 1e-12;
    assert_true(found);
  }
  hd_mesh_free(lid);
  hd_mesh_free(m);
}

/* A submerged polyhedral sphere closes on the axis at both ends. */
static void test_sphere(void **st) {
  (void)st;
  char prof[4096] = "";
  int nt = 12;
  for (int i = 0; i <= nt; i++) {
    char pt[64];
    double t = M_PI * i / nt;
    snprintf(pt, sizeof pt, "%s%.17g,%.17g", i ? "/" : "", sin(t), -10 + cos(t));
    strcat(prof, pt);
  }
  hd_revolution_def d;
  hd_mesh *m = make(prof, 10, 24, &d); /* panel size above every segment: one row each */
  char err[256] = "";
  int rc = hd_mesh_check(m, 1e-6, err, sizeof err);
  if (rc) printf("%s\n", err);
  assert_int_equal(rc, 0);
  assert_int_equal(m->npanel, 24 * nt);
  hd_mesh_hydrostatics hs;
  assert_int_equal(hd_mesh_hydrostatics_compute(m, RHO, G, NULL, 0, NULL, &hs), 0);
  double V = 0;
  for (int i = 0; i < nt; i++)
    V += frustum(sin(M_PI * i / nt), sin(M_PI * (i + 1) / nt), cos(M_PI * i / nt) - cos(M_PI * (i + 1) / nt));
  V *= factor(24);
  assert_true(fabs(hs.volume - V) < 1e-9 * V);
  assert_true(fabs(hs.cob[2] + 10) < 1e-9);
  printf("sphere: waterplane %g m^2\n", hs.wp_area);
  assert_true(fabs(hs.wp_area) < 1e-12);
  assert_null(hd_revolution_lid(&d, err, sizeof err)); /* no waterplane */
  assert_non_null(strstr(err, "waterplane"));
  hd_mesh_free(m);
}

static void test_bad_input(void **st) {
  (void)st;
  hd_revolution_def d;
  char err[256];
  const char *bad[] = {"", "3", "3,0", "3,0/", "3,0/4", "a,0/3,-1", "3,0;4,-1"};
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    err[0] = '\0';
    assert_int_equal(hd_revolution_parse(bad[k], &d, err, sizeof err), HD_EINVAL);
    assert_true(strlen(err) > 0);
  }
  assert_int_equal(hd_revolution_parse(NULL, &d, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_revolution_parse("3,0/3,-2", &d, err, sizeof err), 0);
  assert_int_equal(d.npoint, 2);
  assert_true(d.panel_size == 1 && d.nsector == 0 && d.r[1] == 3 && d.z[1] == -2);
  struct {
    const char *profile, *msg;
  } cases[] = {{"3,-2/3,0", "goes up"}, {"3,0/3,0/3,-1", "zero length"}, {"-1,0/3,-1", "radius"}};
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    assert_int_equal(hd_revolution_parse(cases[k].profile, &d, err, sizeof err), 0);
    assert_null(hd_revolution_mesh(&d, err, sizeof err));
    printf("  %s: %s\n", cases[k].profile, err);
    assert_non_null(strstr(err, cases[k].msg));
  }
  assert_int_equal(hd_revolution_parse("3,0/3,-2", &d, err, sizeof err), 0);
  d.panel_size = 0;
  assert_null(hd_revolution_mesh(&d, err, sizeof err));
  assert_null(hd_revolution_mesh(NULL, err, sizeof err));
  assert_null(hd_revolution_lid(NULL, err, sizeof err));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tapered),
      cmocka_unit_test(test_grading),
      cmocka_unit_test(test_freeboard_and_lid),
      cmocka_unit_test(test_sphere),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
