/* Panel meshes: the barge generator, the checks, orientation and the mean-
 * surface hydrostatics, against hand-computed box formulas and the ITI
 * barge's WAMIT .hst (read in place from ../shared/reference). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>

#include "hydro/mesh_internal.h"
#include "test_util.h"

#define RHO 1025.0
#define G 9.80665

static hd_mesh *preset(const char *name, double h) {
  hd_barge_def d;
  assert_int_equal(hd_barge_preset(name, &d), 0);
  d.panel_size = h;
  char err[256] = "";
  hd_mesh *m = hd_barge_mesh(&d, err, sizeof err);
  if (!m) fprintf(stderr, "%s\n", err);
  assert_non_null(m);
  return m;
}

static void rel(double got, double want, double tol, const char *what) {
  double e = fabs(got - want) / fabs(want);
  printf("  %-28s %.6g (expected %.6g, rel. error %.2e)\n", what, got, want, e);
  assert_true(e <= tol);
}

/* Seed Table 2: four 5 x 5 m chambers in the 40 x 40 m barge at 4 m draft. */
static void test_owc4_hydrostatics(void **st) {
  (void)st;
  hd_mesh *m = preset("owc4", 1.0);
  char err[256] = "";
  assert_int_equal(hd_mesh_check(m, 1e-6, err, sizeof err), 0);
  double cog[3] = {0, 0, -0.281768}, mass = 5.452e6; /* FACTS.md A1 */
  hd_mesh_hydrostatics h;
  assert_int_equal(hd_mesh_hydrostatics_compute(m, RHO, G, NULL, mass, cog, &h), 0);
  printf("owc4: %d panels\n", m->npanel);
  rel(h.volume, 6000.0, 0.002, "volume m^3");
  rel(h.wp_area, 1500.0, 0.002, "waterplane m^2");
  printf("  CB z %.6f m\n", h.cob[2]);
  assert_true(fabs(h.cob[2] + 2.0) <= 0.01);
  assert_true(fabs(h.cob[0]) < 1e-9 && fabs(h.cob[1]) < 1e-9);
  /* By hand: the box's waterplane inertia less each chamber's own plus its
   * parallel-axis term (chambers centred 2.75 m off each axis: 5 m chamber +
   * 0.5 m wall); z_B = -2 m (prismatic hull), V = 6000 m^3. */
  double Iwp = pow(40.0, 4) / 12 - 4 * (pow(5.0, 4) / 12 + 25 * 2.75 * 2.75);
  double C44 = RHO * G * (Iwp + 6000.0 * -2.0) - mass * G * cog[2];
  rel(h.C[6 * 3 + 3], C44, 0.005, "C44 N m/rad");
  rel(h.C[6 * 4 + 4], C44, 0.005, "C55 N m/rad");
  rel(h.C[6 * 2 + 2], RHO * G * 1500.0, 0.002, "C33 N/m");
  assert_true(fabs(h.C[6 * 2 + 3]) < 1e-6 * h.C[6 * 2 + 2] && fabs(h.C[6 * 3 + 4]) < 1e-6 * C44);
  hd_mesh_free(m);
}

/* The ITI barge's WAMIT .hst (nondimensional, ULEN 1, VCG 0). */
static void test_iti_hst(void **st) {
  (void)st;
  const char *root = tu_iti_wamit();
  if (!root) skip();
  char path[1100];
  snprintf(path, sizeof path, "%s.hst", root);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  double ref[36] = {0};
  int i, j;
  double v;
  while (fscanf(f, "%d %d %lf", &i, &j, &v) == 3)
    if (i >= 1 && i <= 6 && j >= 1 && j <= 6) ref[6 * (i - 1) + j - 1] = v;
  fclose(f);
  hd_mesh *m = preset("iti", 1.0);
  hd_mesh_hydrostatics h;
  assert_int_equal(hd_mesh_hydrostatics_compute(m, RHO, G, NULL, 0, NULL, &h), 0);
  printf("iti: %d panels, volume %.3f m^3, CB z %.4f m\n", m->npanel, h.volume, h.cob[2]);
  for (int k = 0; k < 36; k++) {
    double c = h.C[k] / (RHO * G);
    if (ref[k] != 0) {
      char what[32];
      snprintf(what, sizeof what, "C%d%d / rho g", k / 6 + 1, k % 6 + 1);
      rel(c, ref[k], 0.005, what);
    } else {
      assert_true(fabs(c) < 1e-6 * ref[6 * 3 + 3]);
    }
  }
  hd_mesh_free(m);
}

/* A closed box about a reference point off the centre: the hand formulas. */
static void test_box_reference_point(void **st) {
  (void)st;
  hd_barge_def d = hd_barge_default();
  d.width = 12;
  d.length = 8;
  d.height = 5;
  d.draft = 2;
  d.panel_size = 0.7;
  hd_mesh *m = hd_barge_mesh(&d, NULL, 0);
  assert_non_null(m);
  double ref[3] = {1.5, -0.5, -1.0}, cog[3] = {0.2, 0.1, -0.5}, mass = RHO * 12 * 8 * 2;
  hd_mesh_hydrostatics h;
  assert_int_equal(hd_mesh_hydrostatics_compute(m, RHO, G, ref, mass, cog, &h), 0);
  double V = 192, rg = RHO * G, zb = -1.0 - ref[2];
  rel(h.volume, V, 1e-12, "box volume");
  rel(h.wetted_area, 12 * 8 + 2 * (12 + 8) * 2, 1e-12, "wetted area");
  /* Waterplane moments about ref: x' = x - 1.5, y' = y + 0.5. */
  double Ixx = 8 * (pow(12, 3) / 12 + 12 * 1.5 * 1.5), Iyy = 12 * (pow(8, 3) / 12 + 8 * 0.25);
  double Ixy = 96 * (-1.5) * 0.5;
  rel(h.C[6 * 3 + 3], rg * (Iyy + V * zb) - mass * G * (cog[2] - ref[2]), 1e-12, "C44 off-centre");
  rel(h.C[6 * 4 + 4], rg * (Ixx + V * zb) - mass * G * (cog[2] - ref[2]), 1e-12, "C55 off-centre");
  rel(h.C[6 * 3 + 4], -rg * Ixy, 1e-12, "C45");
  rel(h.C[6 * 2 + 4], -rg * 96 * -1.5, 1e-12, "C35");
  rel(h.C[6 * 2 + 3], rg * 96 * 0.5, 1e-12, "C34");
  rel(h.C[6 * 3 + 5], -rg * V * (0 - 1.5) + mass * G * (0.2 - 1.5), 1e-12, "C46");
  rel(h.C[6 * 4 + 5], -rg * V * (0 + 0.5) + mass * G * (0.1 + 0.5), 1e-12, "C56");
  hd_mesh_free(m);
}

static void test_symmetry(void **st) {
  (void)st;
  hd_mesh *m = preset("owc4", 1.3);
  /* Every vertex has its mirror images about x = 0 and y = 0. */
  int missing = 0;
  for (int i = 0; i < m->nvert; i++) {
    int fx = 0, fy = 0;
    for (int j = 0; j < m->nvert && !(fx && fy); j++) {
      if (fabs(m->z[j] - m->z[i]) > 1e-9) continue;
      fx |= fabs(m->x[j] + m->x[i]) < 1e-9 && fabs(m->y[j] - m->y[i]) < 1e-9;
      fy |= fabs(m->x[j] - m->x[i]) < 1e-9 && fabs(m->y[j] + m->y[i]) < 1e-9;
    }
    missing += !fx + !fy;
  }
  assert_int_equal(missing, 0);
  double side = 0;
  for (int p = 0; p < m->npanel; p++) {
    int nv = hd_mesh_panel_nv(m, p);
    for (int j = 0; j < nv; j++) {
      int a = m->v[4 * p + j], b = m->v[4 * p + (j + 1) % nv];
      side = fmax(side, sqrt(pow(m->x[a] - m->x[b], 2) + pow(m->y[a] - m->y[b], 2) +
                             pow(m->z[a] - m->z[b], 2)));
    }
  }
  assert_true(side <= 1.3 + 1e-9);
  hd_mesh_free(m);
}

static hd_mesh *copy(const hd_mesh *m) {
  hd_mesh *c = hd_mesh_alloc(m->nvert, m->npanel);
  memcpy(c->x, m->x, sizeof(double) * m->nvert);
  memcpy(c->y, m->y, sizeof(double) * m->nvert);
  memcpy(c->z, m->z, sizeof(double) * m->nvert);
  memcpy(c->v, m->v, sizeof(int) * 4 * m->npanel);
  return c;
}

static void test_checks(void **st) {
  (void)st;
  hd_mesh *m = preset("box", 4.0);
  char err[512] = "";
  assert_int_equal(hd_mesh_check(m, 1e-6, err, sizeof err), 0);
  /* One inverted panel. */
  hd_mesh *c = copy(m);
  int *v = c->v + 4 * 7, t = v[1];
  v[1] = v[3];
  v[3] = t;
  assert_int_equal(hd_mesh_check(c, 1e-6, err, sizeof err), HD_EINVAL);
  printf("inverted: %s\n", err);
  assert_non_null(strstr(err, "inverted"));
  assert_non_null(strstr(err, "panel 8 "));
  assert_int_equal(hd_mesh_orient(c), 1);
  assert_int_equal(hd_mesh_check(c, 1e-6, err, sizeof err), 0);
  hd_mesh_free(c);
  /* Every panel inverted: fixed by hd_mesh_orient. */
  c = copy(m);
  for (int p = 0; p < c->npanel; p++) {
    v = c->v + 4 * p;
    t = v[1];
    v[1] = v[3];
    v[3] = t;
  }
  assert_int_equal(hd_mesh_check(c, 1e-6, err, sizeof err), HD_EINVAL);
  printf("all inverted: %s\n", err);
  assert_non_null(strstr(err, "into the hull"));
  assert_int_equal(hd_mesh_orient(c), c->npanel);
  assert_int_equal(hd_mesh_check(c, 1e-6, err, sizeof err), 0);
  hd_mesh_free(c);
  /* A hole in the keel: drop the first panel (a keel panel). */
  c = copy(m);
  memmove(c->v, c->v + 4, sizeof(int) * 4 * (c->npanel - 1));
  c->npanel--;
  assert_int_equal(hd_mesh_check(c, 1e-6, err, sizeof err), HD_EINVAL);
  printf("open: %s\n", err);
  assert_non_null(strstr(err, "open edge"));
  assert_non_null(strstr(err, "below the waterline"));
  hd_mesh_free(c);
  /* Degenerate: collapse one panel onto a line. */
  c = copy(m);
  c->v[4 * 3 + 2] = c->v[4 * 3 + 1];
  c->v[4 * 3 + 3] = c->v[4 * 3 + 0];
  assert_int_equal(hd_mesh_check(c, 1e-6, err, sizeof err), HD_EINVAL);
  printf("degenerate: %s\n", err);
  assert_non_null(strstr(err, "panel 4 is degenerate"));
  hd_mesh_free(c);
  /* A wetted-surface mesh open only at the waterline passes. */
  hd_mesh_free(m);
}

static void test_bad_barge(void **st) {
  (void)st;
  char err[256];
  hd_barge_def d = hd_barge_default();
  d.draft = 12;
  assert_null(hd_barge_mesh(&d, err, sizeof err));
  assert_non_null(strstr(err, "draft"));
  d = hd_barge_default();
  assert_int_equal(hd_barge_add_chamber_grid(&d, 2, 1, 30, 5, 1), 0);
  assert_null(hd_barge_mesh(&d, err, sizeof err));
  assert_non_null(strstr(err, "inside the hull"));
  d = hd_barge_default();
  d.nopen = 2;
  d.open[0].size[0] = d.open[0].size[1] = 4;
  d.open[1] = d.open[0];
  d.open[1].center[0] = 4;
  assert_null(hd_barge_mesh(&d, err, sizeof err));
  assert_non_null(strstr(err, "overlap or touch"));
  assert_int_equal(hd_barge_preset("nope", &d), HD_EINVAL);
  assert_null(hd_barge_mesh(NULL, err, sizeof err));
  assert_int_equal(hd_mesh_hydrostatics_compute(NULL, RHO, G, NULL, 0, NULL, NULL), HD_EINVAL);
  assert_int_equal(hd_mesh_check(NULL, 0, err, sizeof err), HD_EINVAL);
  hd_mesh_free(NULL);
  hd_mesh_set_free(NULL);
  assert_int_equal(hd_mesh_orient(NULL), HD_EINVAL);
  assert_int_equal(hd_mesh_panel_nv(NULL, 0), 0);
  double n[3], a, c[3];
  hd_mesh_panel_geometry(NULL, 0, n, &a, c);
  assert_true(a == 0);
  assert_null(hd_mesh_read_gdf(NULL, err, sizeof err));
  assert_null(hd_mesh_read_stl(NULL, err, sizeof err));
  assert_null(hd_mesh_read(NULL, err, sizeof err));
  assert_null(hd_mesh_from_panels(0, NULL, NULL, 1e-6, 0, err, sizeof err));
  assert_int_equal(hd_barge_add_chamber_grid(NULL, 1, 1, 1, 1, 1), HD_EINVAL);
  assert_int_equal(hd_barge_preset(NULL, NULL), HD_EINVAL);
  assert_null(hd_mesh_alloc(-1, 0));
}

/* The fast cosine of the nonlinear Froude-Krylov loop against libm. */
/* The BEM lid of the 4-chamber barge covers exactly its waterplane (the box
 * minus the four 5 x 5 m chambers: 1500 m^2), lies at z = 0 with normals up,
 * and each of its vertices on the hull's outline or an opening's edge is a
 * vertex of the hull's waterline (so lid and hull meet without gaps). */
static void test_lid(void **st) {
  (void)st;
  char err[256];
  hd_barge_def d;
  assert_int_equal(hd_barge_preset("owc4", &d), 0);
  d.panel_size = 1.5;
  hd_mesh *hull = hd_barge_mesh(&d, err, sizeof err), *lid = hd_barge_lid(&d, err, sizeof err);
  assert_non_null(hull);
  assert_non_null(lid);
  double area = 0;
  for (int p = 0; p < lid->npanel; p++) {
    double n[3], a, c[3];
    hd_mesh_panel_geometry(lid, p, n, &a, c);
    area += a;
    assert_true(fabs(c[2]) < 1e-12 && n[2] > 1 - 1e-12);
  }
  rel(area, 1500.0, 1e-12, "lid area");
  int edge = 0;
  for (int i = 0; i < lid->nvert; i++) {
    double x = lid->x[i], y = lid->y[i];
    int on_edge = fabs(fabs(x) - 20) < 1e-9 || fabs(fabs(y) - 20) < 1e-9;
    for (int o = 0; o < d.nopen; o++)
      on_edge |= fabs(fabs(x - d.open[o].center[0]) - 2.5) < 1e-9 && fabs(y - d.open[o].center[1]) <= 2.5 + 1e-9;
    if (!on_edge) continue;
    edge++;
    int found = 0;
    for (int k = 0; k < hull->nvert && !found; k++)
      found = fabs(hull->x[k] - x) + fabs(hull->y[k] - y) + fabs(hull->z[k]) < 1e-9;
    assert_true(found);
  }
  assert_true(edge > 100);
  hd_mesh *both = hd_mesh_merge(hull, lid);
  assert_non_null(both);
  assert_int_equal(both->npanel, hull->npanel + lid->npanel);
  assert_int_equal(both->nvert, hull->nvert + lid->nvert);
  hd_mesh_free(both);
  hd_mesh_free(hull);
  hd_mesh_free(lid);
  /* The ITI preset's capped moonpool is left out: 1600 - 100 m^2. */
  assert_int_equal(hd_barge_preset("iti", &d), 0);
  d.panel_size = 2;
  lid = hd_barge_lid(&d, err, sizeof err);
  area = 0;
  for (int p = 0; p < lid->npanel; p++) {
    double n[3], a, c[3];
    hd_mesh_panel_geometry(lid, p, n, &a, c);
    area += a;
  }
  rel(area, 1500.0, 1e-12, "iti lid area");
  hd_mesh_free(lid);
}

static void test_fast_cos(void **st) {
  (void)st;
  double worst = 0;
  for (int i = -2000000; i <= 2000000; i++) {
    double x = i * 1.0e-3 + 1e-7 * (i % 7);
    worst = fmax(worst, fabs(hd_mesh_cos(x) - cos(x)));
  }
  static const double special[] = {0, M_PI / 4, M_PI / 2, M_PI, -M_PI / 2, 1e5 + 0.3, -7.5e5};
  for (size_t k = 0; k < sizeof special / sizeof special[0]; k++)
    worst = fmax(worst, fabs(hd_mesh_cos(special[k]) - cos(special[k])));
  printf("hd_mesh_cos: worst |error| %.2e on [-2000, 2000] rad\n", worst);
  assert_true(worst < 2e-16 * 4);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_owc4_hydrostatics), cmocka_unit_test(test_iti_hst),
      cmocka_unit_test(test_box_reference_point), cmocka_unit_test(test_symmetry),
      cmocka_unit_test(test_checks),           cmocka_unit_test(test_bad_barge),
      cmocka_unit_test(test_fast_cos),          cmocka_unit_test(test_lid),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
