/* `hydrode bem`: a box barge through the command line, its ROOT.1 / ROOT.3
 * read back by the WAMIT reader and compared with the library called
 * directly at the same periods; period lists in both forms; bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <string.h>

#include <hydrode/hd_bem.h>
#include <hydrode/hd_mesh.h>

#include "hydro/hydro_db.h"
#include "test_cli_util.h"

static char dir[600];

/* ROOT1 and ROOT2's .1, .3 and .hst are the same, byte for byte. */
static void same_database(const char *root1, const char *root2) {
  static const char *ext[3] = {".1", ".3", ".hst"};
  for (int k = 0; k < 3; k++) {
    char a[1000], b[1000];
    snprintf(a, sizeof a, "%s%s", root1, ext[k]);
    snprintf(b, sizeof b, "%s%s", root2, ext[k]);
    char *x = slurp(a), *y = slurp(b);
    assert_true(strlen(x) > 100);
    assert_string_equal(x, y);
    free(x);
    free(y);
  }
}

static void test_box(void **st) {
  (void)st;
  char args[1400], root[800], err[512] = "";
  snprintf(root, sizeof root, "%s/box", dir);
  snprintf(args, sizeof args,
           "bem barge:box --panel-size 10 --periods 8:4:16 --headings 0,45 --digits 13 --no-lid "
           "--threads 2 -o '%s'",
           root);
  cli_result r = run_cli(dir, args);
  printf("%s", r.out);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "3 periods + the zero and infinite frequency, 2 headings"));
  assert_non_null(strstr(r.out, "estimate"));
  assert_non_null(strstr(r.out, "(lid off)"));
  result_free(&r);
  hd_hydro_db *db = hd_wamit_read(root, 1025, 9.81, 1, err, sizeof err);
  if (!db) printf("  %s\n", err);
  assert_non_null(db);
  assert_int_equal(db->nw, 3);
  assert_int_equal(db->nhead, 2);
  assert_true(db->has_C && db->has_A0 && db->has_Ainf);
  assert_true(fabs(db->w[0] - 2 * M_PI / 16) < 1e-9 && fabs(db->w[2] - 2 * M_PI / 8) < 1e-9);
  assert_true(fabs(db->head[1] - M_PI / 4) < 1e-9);
  hd_barge_def d;
  assert_int_equal(hd_barge_preset("box", &d), 0);
  d.panel_size = 10;
  hd_mesh *m = hd_barge_mesh(&d, NULL, 0);
  assert_non_null(m);
  hd_bem_def def = hd_bem_default();
  double A[36], B[36], h[2] = {0, M_PI / 4};
  double complex X[12];
  assert_int_equal(hd_bem_radiation(m, &def, db->w[1], A, B, NULL, 0), 0);
  assert_int_equal(hd_bem_excitation(m, &def, db->w[1], 2, h, X, NULL, NULL, NULL, 0), 0);
  printf("  T 12 s: A33 %.6e (library %.6e), B33 %.6e (%.6e), X3(45) %.6e (%.6e)\n", db->A[36 + 14],
         A[14], db->B[36 + 14], B[14], db->X_re[(1 * 2 + 1) * 6 + 2], creal(X[6 + 2]));
  assert_true(fabs(db->A[36 + 14] - A[14]) < 1e-9 * A[14]);
  assert_true(fabs(db->B[36 + 14] - B[14]) < 1e-9 * B[14]);
  assert_true(fabs(db->X_re[(1 * 2 + 1) * 6 + 2] - creal(X[6 + 2])) < 1e-9 * cabs(X[6 + 2]));
  /* .3fk + .3sc = .3, line by line, and .3fk is the library's Froude-Krylov part. */
  {
    double complex Xfk[12];
    assert_int_equal(hd_bem_excitation(m, &def, db->w[1], 2, h, NULL, Xfk, NULL, NULL, 0), 0);
    char p3[900], pfk[900], psc[900];
    snprintf(p3, sizeof p3, "%s.3", root);
    snprintf(pfk, sizeof pfk, "%s.3fk", root);
    snprintf(psc, sizeof psc, "%s.3sc", root);
    FILE *f3 = fopen(p3, "r"), *ffk = fopen(pfk, "r"), *fsc = fopen(psc, "r");
    assert_true(f3 && ffk && fsc);
    double v[3][7];
    int lines = 0, checked = 0;
    while (fscanf(f3, "%lf %lf %lf %lf %lf %lf %lf", &v[0][0], &v[0][1], &v[0][2], &v[0][3], &v[0][4], &v[0][5], &v[0][6]) == 7) {
      assert_int_equal(fscanf(ffk, "%lf %lf %lf %lf %lf %lf %lf", &v[1][0], &v[1][1], &v[1][2], &v[1][3], &v[1][4], &v[1][5], &v[1][6]), 7);
      assert_int_equal(fscanf(fsc, "%lf %lf %lf %lf %lf %lf %lf", &v[2][0], &v[2][1], &v[2][2], &v[2][3], &v[2][4], &v[2][5], &v[2][6]), 7);
      double scale = fmax(fabs(v[0][3]), fabs(v[1][3])) + 1e-300;
      assert_true(fabs(v[1][5] + v[2][5] - v[0][5]) <= 1e-11 * scale);
      assert_true(fabs(v[1][6] + v[2][6] - v[0][6]) <= 1e-11 * scale);
      if (fabs(v[0][0] - 12) < 1e-9) { /* T 12 s: the library's X_fk (database units / rho g) */
        int hh = fabs(v[0][1]) < 1e-9 ? 0 : 1, i = (int)v[0][2] - 1;
        double complex x = Xfk[6 * hh + i] / (1025 * 9.81);
        double big = 0;
        for (int q = 0; q < 12; q++) big = fmax(big, cabs(Xfk[q]) / (1025 * 9.81));
        assert_true(cabs(v[1][5] + I * v[1][6] - x) <= 1e-9 * big);
        checked++;
      }
      lines++;
    }
    fclose(f3);
    fclose(ffk);
    fclose(fsc);
    printf("  .3fk + .3sc = .3 on %d lines; .3fk = the library's X_fk on %d\n", lines, checked);
    assert_int_equal(lines, 36);
    assert_int_equal(checked, 12);
  }
  /* .hst: the hull's buoyancy restoring from the mesh (rho g A_wp in heave). */
  hd_mesh_hydrostatics hs;
  const double o[3] = {0, 0, 0};
  hd_mesh_hydrostatics_compute(m, 1025, 9.81, o, 0.0, o, &hs);
  assert_true(fabs(db->C[14] - hs.C[14]) < 1e-9 * hs.C[14] && fabs(hs.C[14] / (1025 * 9.81 * 1600) - 1) < 1e-12);
  hd_hydro_db_free(db);
  /* Default: the generator's lid (the library on hull + lid agrees), one
   * thread or two give the same files byte for byte, BEMIO written; a list
   * mixing values and ranges is the same list. */
  char root1[900], root2[900];
  snprintf(root1, sizeof root1, "%s/box_t1", dir);
  snprintf(root2, sizeof root2, "%s/box_t2", dir);
  snprintf(args, sizeof args, "bem barge:box --panel-size 10 --frequencies 0.4:0.2:0.8 --headings 0 --threads 1 -o '%s'", root1);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "lid panels, symmetry x = 0 y = 0"));
  result_free(&r);
  snprintf(args, sizeof args, "bem barge:box --panel-size 10 --frequencies 0.4,0.6:0.2:0.8 --headings 0 --threads 2 --h5 -o '%s'", root2);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  result_free(&r);
  same_database(root1, root2);
  db = hd_wamit_read(root1, 1025, 9.81, 1, err, sizeof err);
  assert_non_null(db);
  hd_mesh *lid = hd_barge_lid(&d, NULL, 0), *both = hd_mesh_merge(m, lid);
  assert_int_equal(hd_bem_radiation(both, &def, 0.6, A, B, NULL, 0), 0);
  printf("  lid, w 0.6: A33 %.6e (library %.6e)\n", db->A[36 + 14], A[14]);
  assert_true(fabs(db->A[36 + 14] - A[14]) < 1e-6 * A[14]); /* 7 digits written */
  assert_true(fabs(db->B[36 + 14] - B[14]) < 1e-6 * B[14]);
  hd_hydro_db_free(db);
  char h5[1000];
  snprintf(h5, sizeof h5, "%s.h5", root2);
  db = hd_hydro_db_load(h5, 1025, 9.81, 1, err, sizeof err);
  if (!db) printf("  %s\n", err);
  assert_non_null(db);
  assert_true(fabs(db->A[36 + 14] - A[14]) < 1e-9 * A[14]);
  hd_hydro_db_free(db);
  hd_mesh_free(both);
  hd_mesh_free(lid);
  hd_mesh_free(m);
}

/* A .gdf carrying its lid panels (WAMIT's convention) gives the same
 * database, hydrostatics included, as the generator's hull and lid. */
static void test_gdf_lid(void **st) {
  (void)st;
  hd_barge_def d;
  assert_int_equal(hd_barge_preset("owc4", &d), 0);
  d.panel_size = 4;
  char gdf[900], r1[900], r2[900], args[2000], err[256];
  hd_mesh *h = hd_barge_mesh(&d, err, sizeof err), *l = hd_barge_lid(&d, err, sizeof err);
  hd_mesh *b = hd_mesh_merge(h, l);
  snprintf(gdf, sizeof gdf, "%s/owc4_lid.gdf", dir);
  assert_int_equal(hd_mesh_write_gdf(b, gdf, 9.81, err, sizeof err), 0);
  hd_mesh_free(b);
  hd_mesh_free(h);
  hd_mesh_free(l);
  snprintf(r1, sizeof r1, "%s/gdf_lid", dir);
  snprintf(r2, sizeof r2, "%s/gen_lid", dir);
  snprintf(args, sizeof args, "bem '%s' --periods 6 --headings 30 -o '%s' -q", gdf, r1);
  cli_result r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "153 lid panels"));
  result_free(&r);
  snprintf(args, sizeof args, "bem barge:owc4 --panel-size 4 --periods 6 --headings 30 -o '%s' -q", r2);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  result_free(&r);
  same_database(r1, r2);
}

/* The same body of revolution named on the command line (revolve:) and
 * written by mesh-info --write --lid and read back (15 digits): the same
 * lid, the same numbers to rounding. */
static void test_revolve(void **st) {
  (void)st;
  char gdf[900], r1[900], r2[900], args[2000];
  snprintf(gdf, sizeof gdf, "%s/spar.gdf", dir);
  snprintf(r1, sizeof r1, "%s/spar_gdf", dir);
  snprintf(r2, sizeof r2, "%s/spar_gen", dir);
  const char *spar = "revolve:3.25,5/3.25,-4/4.7,-12/4.7,-30 --panel-size 2.5 --sectors 16";
  snprintf(args, sizeof args, "mesh-info %s --write '%s' --lid", spar, gdf);
  cli_result r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  result_free(&r);
  snprintf(args, sizeof args, "bem '%s' --periods 8 --headings 0 --digits 15 -o '%s' -q", gdf, r1);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "32 lid panels"));
  assert_non_null(strstr(r.out, "symmetry x = 0 y = 0"));
  result_free(&r);
  snprintf(args, sizeof args, "bem %s --periods 8 --headings 0 --digits 15 -o '%s' -q", spar, r2);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "32 lid panels"));
  result_free(&r);
  char err[512];
  hd_hydro_db *a = hd_wamit_read(r1, 1025, 9.81, 1, err, sizeof err), *b = hd_wamit_read(r2, 1025, 9.81, 1, err, sizeof err);
  assert_non_null(a);
  assert_non_null(b);
  assert_int_equal(a->nw, b->nw);
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      /* yaw has no added mass (axisymmetric): surge's sets its scale */
      double sc = sqrt(fmax(b->Ainf[7 * i], b->Ainf[0]) * fmax(b->Ainf[7 * j], b->Ainf[0]));
      assert_true(fabs(a->Ainf[6 * i + j] - b->Ainf[6 * i + j]) <= 1e-9 * sc);
      assert_true(fabs(a->A[6 * i + j] - b->A[6 * i + j]) <= 1e-9 * sc);
      assert_true(fabs(a->C[6 * i + j] - b->C[6 * i + j]) <= 1e-9 * fabs(b->C[14]) * 1e3);
    }
  printf("  revolve: A11(inf) %.6e kg, A33(inf) %.6e kg (.gdf route the same to 1e-9)\n", b->Ainf[0], b->Ainf[14]);
  hd_hydro_db_free(a);
  hd_hydro_db_free(b);
}

/* A scene's mesh block: its rho, g and reference point are used. */
static void test_scene(void **st) {
  (void)st;
  char scene[900], root[900], args[2000];
  snprintf(scene, sizeof scene, "%s/owc.yaml", dir);
  FILE *f = fopen(scene, "w");
  assert_non_null(f);
  fprintf(f, "name: owc\nsimulation: {dt: 0.01, duration: 1}\nenvironment: {rho: 1000, g: 9.8}\nbodies:\n  - name: barge\n    mass: 6.0e6\n"
             "    center_of_mass: [0, 0, -0.5]\n    inertia: [7e8, 7e8, 1.4e9]\n    hydro:\n"
             "      reference_point: [0, 0, -0.5]\n      mesh:\n        barge: {preset: owc4, panel_size: 8}\n"
             "        hydrostatics: nonlinear\n");
  fclose(f);
  snprintf(root, sizeof root, "%s/owc", dir);
  snprintf(args, sizeof args, "bem '%s' --periods 10 -o '%s' -q", scene, root);
  cli_result r = run_cli(dir, args);
  printf("%s%s", r.out, r.err);
  assert_int_equal(r.code, 0);
  result_free(&r);
  char err[512];
  hd_hydro_db *db = hd_wamit_read(root, 1000, 9.8, 1, err, sizeof err);
  assert_non_null(db);
  /* rho g A_wp with the chambers' 100 m^2 taken out of the 1600 m^2 box */
  printf("  scene: C33 %.6e N/m (rho g 1500 = %.6e)\n", db->C[14], 1000 * 9.8 * 1500.0);
  assert_true(fabs(db->C[14] / (1000 * 9.8 * 1500.0) - 1) < 1e-9);
  hd_hydro_db_free(db);
}

/* Bad command lines: exit 1 and a message naming what is wrong (NULL: any). */
static void test_bad(void **st) {
  (void)st;
  static const char *const cases[][2] = {
      {"bem barge:box --periods 8:x:16 -o x", "--periods"},
      {"bem barge:nope --periods 8 -o x", "unknown barge preset"},
      {"bem barge:box --periods -3 -o x", NULL},
      {"bem barge:box --periods 8", "required"},
      {"bem barge:box --periods 8,10,8 -o x", "listed twice"},
      {"bem barge:box --periods 8 --frequencies 1 -o x", NULL},
      {"bem barge:box --periods 8 --threads 0 -o x", "--threads"},
      {"bem revolve:2,0/2 --periods 8 -o x", "R,Z/R,Z"},
      {"bem revolve:2,0/2,-2 --sectors 2 --periods 8 -o x", "--sectors"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    cli_result r = run_cli(dir, cases[k][0]);
    printf("  %s -> %d: %s", cases[k][0], r.code, r.err);
    assert_int_equal(r.code, 1);
    if (cases[k][1]) assert_non_null(strstr(r.err, cases[k][1]));
    result_free(&r);
  }
}

int main(void) {
  snprintf(dir, sizeof dir, "%s/tests/bem_cli", HD_BUILD_DIR);
  char cmd[700];
  snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
  if (system(cmd) != 0) return 1;
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_box), cmocka_unit_test(test_gdf_lid),
                                     cmocka_unit_test(test_revolve), cmocka_unit_test(test_scene), cmocka_unit_test(test_bad)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
