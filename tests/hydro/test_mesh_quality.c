/* The BEM mesh-quality measures (hydro/mesh_quality.c) on panels whose
 * numbers follow by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <math.h>
#include <stdio.h>

static hd_mesh *soup(int np, const double *xyz) {
  int nv[8] = {4, 4, 4, 4, 4, 4, 4, 4};
  char err[256] = "";
  hd_mesh *m = hd_mesh_from_panels(np, xyz, nv, 1e-9, 0, err, sizeof err);
  assert_non_null(m);
  return m;
}

static void test_measures(void **st) {
  (void)st;
  /* Panel 1: 1 x 1 m at z = -1; panel 2: 1 x 0.1 m beside it, sharing the
   * edge x = 1 (aspect 1 / 0.1 = 10, size ratio 1 / sqrt(0.1) = 3.16); panel
   * 3: a 1 x 1 m square with one corner 0.01 m off its plane (each vertex
   * w/4 = 0.0025 m from the mean plane); panel 4 crosses z = 0; panel 5 is
   * above the water (not measured). */
  const double xyz[5 * 12] = {
      0, 0, -1, 1, 0, -1, 1, 1, -1, 0, 1, -1,
      1, 0, -1, 1.1, 0, -1, 1.1, 1, -1, 1, 1, -1,
      5, 0, -1, 6, 0, -1, 6, 1, -1, 5, 1, -0.99,
      9, 0, -1, 9, 0, 1, 9, 1, 1, 9, 1, -1,
      20, 0, 1, 21, 0, 1, 21, 1, 1, 20, 1, 1,
  };
  hd_mesh *m = soup(5, xyz);
  hd_mesh_quality q;
  assert_int_equal(hd_mesh_quality_compute(m, &q), 0);
  printf("  wet %d, aspect %.6f (panel %d), jump %.6f (panels %d %d), warp %.6f (panel %d), cut %d (panel %d)\n",
         q.nwet, q.aspect_max, q.aspect_panel, q.jump_max, q.jump_panel[0], q.jump_panel[1], q.warp_max,
         q.warp_panel, q.ncross, q.cross_panel);
  assert_int_equal(q.nwet, 4);
  assert_int_equal(q.ncross, 1);
  assert_int_equal(q.cross_panel, 4);
  assert_true(fabs(q.aspect_max - 10) < 1e-9 && q.aspect_panel == 2 && q.naspect == 0);
  assert_true(fabs(q.jump_max - 1 / sqrt(0.1)) < 1e-9 && q.njump == 1);
  assert_true((q.jump_panel[0] == 1 && q.jump_panel[1] == 2) || (q.jump_panel[0] == 2 && q.jump_panel[1] == 1));
  assert_true(fabs(q.warp_max - 0.0025) < 2e-5 && q.warp_panel == 3 && q.nwarp == 1);
  assert_true(fabs(q.size_max - sqrt(2.0)) < 1e-9); /* the 2 x 1 m crossing panel */
  assert_true(fabs(q.size_min - sqrt(0.1)) < 1e-9);
  assert_int_equal(hd_mesh_quality_compute(NULL, &q), HD_EINVAL);
  assert_int_equal(hd_mesh_quality_compute(m, NULL), HD_EINVAL);
  hd_mesh_free(m);
}

/* The generators' meshes: the box barge is clean; the ITI barge's capped
 * moonpool (a 0.01 m strip of 1 m wall panels below the waterline) is
 * flagged: aspect 1 / 0.01 = 100, size ratio 1 / 0.1 = 10. */
static void test_generators(void **st) {
  (void)st;
  const char *name[2] = {"box", "iti"};
  for (int k = 0; k < 2; k++) {
    hd_barge_def d;
    assert_int_equal(hd_barge_preset(name[k], &d), 0);
    char err[256];
    hd_mesh *m = hd_barge_mesh(&d, err, sizeof err);
    hd_mesh_quality q;
    assert_int_equal(hd_mesh_quality_compute(m, &q), 0);
    printf("  %s: aspect %.4g (%d over), jump %.4g (%d over), cut %d\n", name[k], q.aspect_max, q.naspect,
           q.jump_max, q.njump, q.ncross);
    assert_int_equal(q.ncross, 0);
    if (k == 0) {
      assert_true(fabs(q.aspect_max - 1) < 1e-9 && fabs(q.jump_max - 1) < 1e-9 && q.naspect == 0);
    } else {
      assert_true(fabs(q.aspect_max - 100) < 1e-6 && q.naspect == 160);
      assert_true(fabs(q.jump_max - 10) < 0.02 && q.njump == 160);
    }
    hd_mesh_free(m);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_measures), cmocka_unit_test(test_generators)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
