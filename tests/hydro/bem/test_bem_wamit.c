/* The BEM's WAMIT writer (hydro/bem/bem_wamit.c), read back by the project's
 * independent WAMIT reader (hydro/wamit.c): every coefficient of a coarse
 * hemisphere run comes back to the written precision, in the database's
 * units and conventions. */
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

#include "hydro/bemio_h5.h"
#include "hydro/hydro_db.h"

static hd_mesh *hemisphere(double a, int nt, int np) {
  int npan = nt * np;
  double *xyz = calloc((size_t)npan * 12, sizeof *xyz);
  int *nv = calloc((size_t)npan, sizeof *nv);
  assert_non_null(xyz);
  int p = 0;
  for (int i = 0; i < nt; i++)
    for (int j = 0; j < np; j++) {
      double pts[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
      int k = 0;
      for (int c = 0; c < 4; c++) {
        if (i == 0 && c == 3) continue;
        double t = 0.5 * M_PI * pts[c][0] / nt, f = 2 * M_PI * pts[c][1] / np;
        double *q = xyz + 12 * p + 3 * k++;
        q[0] = a * sin(t) * cos(f);
        q[1] = a * sin(t) * sin(f);
        q[2] = -a * cos(t);
      }
      nv[p++] = k;
    }
  hd_mesh *m = hd_mesh_from_panels(npan, xyz, nv, 1e-9 * a, 0, NULL, 0);
  free(xyz);
  free(nv);
  assert_non_null(m);
  assert_true(hd_mesh_orient(m) >= 0);
  return m;
}

static int close_to(double x, double y, double scale) { return fabs(x - y) <= 1e-10 * scale; }

static void test_round_trip(void **state) {
  (void)state;
  hd_mesh *m = hemisphere(2.0, 5, 12);
  hd_bem_def d = hd_bem_default();
  const double w[3] = {0.8, 1.5, 2.4}, head[2] = {0.0, M_PI / 6};
  double A[3 * 36], B[3 * 36], A0[36], Ainf[36], Bx[36];
  double complex X[3 * 2 * 6];
  for (int k = 0; k < 3; k++) {
    assert_int_equal(hd_bem_radiation(m, &d, w[k], A + 36 * k, B + 36 * k, NULL, 0), 0);
    assert_int_equal(hd_bem_excitation(m, &d, w[k], 2, head, X + 12 * k, NULL, NULL, NULL, 0), 0);
  }
  assert_int_equal(hd_bem_radiation(m, &d, 0.0, A0, Bx, NULL, 0), 0);
  assert_int_equal(hd_bem_radiation(m, &d, INFINITY, Ainf, Bx, NULL, 0), 0);
  /* Buoyancy restoring of the hemisphere from the mesh (a 6x6 with the
   * heave, roll and pitch terms), written to .hst and read back. */
  hd_mesh_hydrostatics hs;
  const double ref[3] = {0, 0, 0}, cog[3] = {0, 0, 0};
  assert_int_equal(hd_mesh_hydrostatics_compute(m, d.rho, d.g, ref, 0.0, cog, &hs), 0);
  hd_bem_table t = {d.rho, d.g, 3, w, A, B, A0, Ainf, 2, head, X, hs.C, 0, NULL, 1};
  char root[512], err[512] = "";
  snprintf(root, sizeof root, "%s/test_bem_wamit_hemi", HD_BUILD_DIR);
  assert_int_equal(hd_bem_write_wamit(root, &t, err, sizeof err), 0);
  hd_hydro_db *db = hd_wamit_read(root, d.rho, d.g, 1.0, err, sizeof err);
  if (!db) printf("  %s\n", err);
  assert_non_null(db);
  assert_int_equal(db->nbody, 1);
  assert_int_equal(db->nw, 3);
  assert_int_equal(db->nwx, 3);
  assert_int_equal(db->nhead, 2);
  assert_true(db->has_A0 && db->has_Ainf);
  double sa = fabs(A[14]), sb = fabs(B[14]), sx = cabs(X[2]);
  for (int k = 0; k < 3; k++) {
    assert_true(close_to(db->w[k], w[k], w[k]));
    for (int q = 0; q < 36; q++) {
      double s = sa * (q % 6 >= 3 ? 4 : 1) * (q / 6 >= 3 ? 4 : 1);
      assert_true(close_to(db->A[36 * k + q], A[36 * k + q], s));
      assert_true(close_to(db->B[36 * k + q], B[36 * k + q], sb * s / sa));
    }
    for (int h = 0; h < 2; h++)
      for (int i = 0; i < 6; i++) {
        size_t at = ((size_t)k * 2 + h) * 6 + i;
        assert_true(close_to(db->X_re[at], creal(X[at]), sx * 4));
        assert_true(close_to(db->X_im[at], cimag(X[at]), sx * 4));
      }
  }
  assert_true(close_to(db->head[1], head[1], 1.0));
  for (int q = 0; q < 36; q++) {
    assert_true(close_to(db->A0[q], A0[q], sa * 16));
    assert_true(close_to(db->Ainf[q], Ainf[q], sa * 16));
  }
  assert_true(db->has_C);
  for (int q = 0; q < 36; q++) assert_true(close_to(db->C[q], hs.C[q], fabs(hs.C[14]) * 16));
  assert_true(hs.C[14] > 0);
  printf("  read back: A33(w=%.1f) %.6e kg, B33 %.6e N s/m, X3 %.6e%+.6ei N/m\n", w[1],
         db->A[36 + 14], db->B[36 + 14], db->X_re[(1 * 2 + 0) * 6 + 2],
         db->X_im[(1 * 2 + 0) * 6 + 2]);
  hd_hydro_db_free(db);
  /* BEMIO: the table written by hydrode reads back exactly (the reader's
   * exact copy) through the independent reader of hydro/bemio_h5.c. */
  char h5[600];
  snprintf(h5, sizeof h5, "%s.h5", root);
  assert_int_equal(hd_bem_write_bemio(h5, &t, err, sizeof err), 0);
  db = hd_bemio_read(h5, err, sizeof err);
  if (!db) printf("  %s\n", err);
  assert_non_null(db);
  assert_int_equal(db->nw, 3);
  assert_int_equal(db->nhead, 2);
  assert_true(db->has_A0 && db->has_Ainf && db->has_C);
  assert_memory_equal(db->A, A, sizeof A);
  assert_memory_equal(db->B, B, sizeof B);
  assert_memory_equal(db->A0, A0, sizeof A0);
  assert_memory_equal(db->Ainf, Ainf, sizeof Ainf);
  assert_memory_equal(db->C, hs.C, sizeof hs.C);
  for (int k = 0; k < 3 * 2 * 6; k++) {
    assert_true(db->X_re[k] == creal(X[k]));
    assert_true(db->X_im[k] == cimag(X[k]));
  }
  hd_hydro_db_free(db);
  /* bad table, unwritable path */
  hd_bem_table bad = t;
  bad.rho = 0;
  assert_int_equal(hd_bem_write_wamit(root, &bad, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_write_wamit(NULL, &t, err, sizeof err), HD_EINVAL);
  assert_int_equal(hd_bem_write_wamit("/nonexistent-dir/x", &t, err, sizeof err), HD_EIO);
  assert_non_null(strstr(err, "/nonexistent-dir/x.1"));
  hd_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_round_trip)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
