/* `hydrode mesh-info`: JSON keys and values for a generated hull, a scene's
 * mesh block, a written and re-read .gdf, and a broken mesh's message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <hydrode/hd_mesh.h>

#include "test_cli_util.h"
#include "test_util.h"

static char dir[600];

static double key(const char *json, const char *name) {
  char k[128];
  snprintf(k, sizeof k, "\"%s\": ", name);
  const char *p = strstr(json, k);
  assert_non_null(p);
  p += strlen(k);
  while (*p == '[') p++;
  return strtod(p, NULL);
}

static void test_owc4_json(void **st) {
  (void)st;
  cli_result r = run_cli(dir, "mesh-info barge:owc4 --json --panel-size 2");
  assert_int_equal(r.code, 0);
  /* Seed Table 2: 6000 m^3; waterplane 40 x 40 less four 5 x 5 chambers. */
  assert_true(fabs(key(r.out, "volume") - 6000) < 1e-6);
  assert_true(fabs(key(r.out, "waterplane_area") - 1500) < 1e-6);
  const char *cb = strstr(r.out, "\"center_of_buoyancy\": [");
  assert_non_null(cb);
  double x, y, z;
  assert_int_equal(sscanf(cb, "\"center_of_buoyancy\": [%lf, %lf, %lf]", &x, &y, &z), 3);
  assert_true(fabs(z + 2) < 1e-9);
  assert_non_null(strstr(r.out, "\"C\": [["));
  result_free(&r);
}

static void test_scene_and_gdf(void **st) {
  (void)st;
  char text[1024], args[2048];
  snprintf(text, sizeof text,
           "simulation: {dt: 0.01, duration: 1}\nenvironment: {rho: 1000, g: 10}\n"
           "bodies:\n  - name: hull\n    mass: 1.0e6\n    center_of_mass: [0, 0, 1]\n"
           "    inertia: [1e8, 1e8, 1e8]\n    hydro:\n      mesh:\n"
           "        barge: {width: 20, length: 10, height: 6, draft: 2, panel_size: 2}\n");
  assert_int_equal(tu_write_file(dir, "hull.yaml", text), 0);
  snprintf(args, sizeof args, "mesh-info '%s/hull.yaml' --json", dir);
  cli_result r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  assert_true(fabs(key(r.out, "volume") - 400) < 1e-9);
  /* C44 by hand: rho g (L B^3/12 + V z_B) - m g z_G, B = 10 (y), L = 20. */
  const char *c = strstr(r.out, "\"C\": [[");
  double C[36];
  c += strlen("\"C\": [");
  for (int i = 0; i < 36; i++) {
    while (*c == '[' || *c == ',' || *c == ' ' || *c == ']' || *c == '\n') c++;
    C[i] = strtod(c, (char **)&c);
  }
  double want = 1000 * 10 * (20 * 1000 / 12.0 - 400 * 1.0) - 1.0e6 * 10 * 1;
  assert_true(fabs(C[21] / want - 1) < 1e-9);
  result_free(&r);
  snprintf(args, sizeof args, "mesh-info barge:box --panel-size 5 --write '%s/box.gdf'", dir);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  result_free(&r);
  snprintf(args, sizeof args, "mesh-info '%s/box.gdf' --json", dir);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  assert_true(fabs(key(r.out, "volume") - 6400) < 1e-6);
  result_free(&r);
}

static void test_broken(void **st) {
  (void)st;
  /* A box without its keel's first panel: open below the waterline. */
  const char *gdf =
      "open box\n1 9.81\n0 0\n5\n"
      "1 -1 -1  1 1 -1  1 1 1  1 -1 1\n"
      "-1 -1 -1  -1 -1 1  -1 1 1  -1 1 -1\n"
      "-1 1 -1  -1 1 1  1 1 1  1 1 -1\n"
      "-1 -1 -1  1 -1 -1  1 -1 1  -1 -1 1\n"
      "-1 -1 1  1 -1 1  1 1 1  -1 1 1\n";
  assert_int_equal(tu_write_file(dir, "open.gdf", gdf), 0);
  char args[1024];
  snprintf(args, sizeof args, "mesh-info '%s/open.gdf'", dir);
  cli_result r = run_cli(dir, args);
  assert_int_equal(r.code, 1);
  printf("%s", r.out);
  assert_non_null(strstr(r.out, "open edge"));
  assert_non_null(strstr(r.out, "below the waterline"));
  result_free(&r);
  r = run_cli(dir, "mesh-info barge:nope");
  assert_int_equal(r.code, 1);
  assert_non_null(strstr(r.err, "unknown barge preset"));
  result_free(&r);
}

/* revolve:: the polyhedral volume exactly (n-gon sections: the frustum
 * volumes times n sin(2 pi/n)/(2 pi)); --write --lid puts the lid panels
 * (z = 0) in the file after the hull's, and the file's hull is the same. */
static void test_revolve(void **st) {
  (void)st;
  cli_result r = run_cli(dir, "mesh-info revolve:2,0/2,-3/0,-3 --panel-size 1 --sectors 16 --json");
  assert_int_equal(r.code, 0);
  double f = 16 * sin(2 * M_PI / 16) / (2 * M_PI);
  double V = f * M_PI * 4 * 3;
  assert_true(fabs(key(r.out, "volume") / V - 1) < 1e-9);
  assert_true(fabs(key(r.out, "waterplane_area") / (f * M_PI * 4) - 1) < 1e-9);
  result_free(&r);
  char args[2048];
  snprintf(args, sizeof args,
           "mesh-info revolve:2,0/2,-3/0,-3 --panel-size 1 --sectors 16 --write '%s/cyl.gdf' --lid", dir);
  r = run_cli(dir, args);
  assert_int_equal(r.code, 0);
  result_free(&r);
  char path[700];
  snprintf(path, sizeof path, "%s/cyl.gdf", dir);
  char *gdf = slurp(path);
  int npan = 0;
  const char *p = gdf;
  for (int line = 0; line < 3 && p; line++) p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL;
  assert_non_null(p);
  npan = atoi(p);
  /* The generator's hull and lid, in that order. */
  hd_revolution_def d;
  char e[256];
  assert_int_equal(hd_revolution_parse("2,0/2,-3/0,-3", &d, e, sizeof e), 0);
  d.nsector = 16;
  hd_mesh *hull = hd_revolution_mesh(&d, e, sizeof e), *lid = hd_revolution_lid(&d, e, sizeof e);
  assert_int_equal(npan, hull->npanel + lid->npanel);
  assert_int_equal(lid->npanel, 16 * 2);
  hd_mesh_free(hull);
  hd_mesh_free(lid);
  free(gdf);
  snprintf(args, sizeof args, "mesh-info '%s/cyl.gdf' --json", dir);
  r = run_cli(dir, args);
  /* Read back whole: the lid closes the open top (its panels at z = 0 add
   * no volume); hydrode bem splits it off for the solver (test_bem_cli). */
  assert_int_equal(r.code, 0);
  assert_true(fabs(key(r.out, "volume") / V - 1) < 1e-9);
  result_free(&r);
  r = run_cli(dir, "mesh-info revolve:2,0/2,-3/0,-3 --lid");
  assert_int_equal(r.code, 1);
  assert_non_null(strstr(r.err, "--lid goes with --write"));
  result_free(&r);
  r = run_cli(dir, "mesh-info revolve:2,0/2,3 --panel-size 1");
  assert_int_equal(r.code, 1);
  assert_non_null(strstr(r.err, "goes up"));
  result_free(&r);
}

/* The BEM quality block: numbers and warnings (the ITI barge's 0.01 m
 * moonpool strip), none for the box, JSON keys. */
static void test_quality(void **st) {
  (void)st;
  cli_result r = run_cli(dir, "mesh-info barge:iti --panel-size 1");
  assert_int_equal(r.code, 0); /* warnings do not fail the checks */
  printf("%s", strstr(r.out, "BEM mesh quality"));
  assert_non_null(strstr(r.out, "aspect ratio up to 100 "));
  assert_non_null(strstr(r.out, "warning: 160 panels with aspect ratio"));
  assert_non_null(strstr(r.out, "warning: 160 neighbour pairs"));
  result_free(&r);
  r = run_cli(dir, "mesh-info barge:box --panel-size 4");
  assert_int_equal(r.code, 0);
  assert_non_null(strstr(r.out, "BEM mesh quality"));
  assert_null(strstr(r.out, "warning"));
  result_free(&r);
  r = run_cli(dir, "mesh-info barge:iti --panel-size 1 --json");
  assert_int_equal(r.code, 0);
  assert_true(fabs(key(r.out, "aspect_max") - 100) < 1e-6);
  assert_true(key(r.out, "aspect_over") == 160 && key(r.out, "waterline_cut") == 0);
  assert_true(fabs(key(r.out, "jump_max") - 9.987) < 0.01);
  result_free(&r);
}

int main(void) {
  snprintf(dir, sizeof dir, "%s/tests/mesh_info", HD_BUILD_DIR);
  char cmd[700];
  snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
  if (system(cmd) != 0) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_owc4_json),
      cmocka_unit_test(test_scene_and_gdf),
      cmocka_unit_test(test_broken),
      cmocka_unit_test(test_revolve),
      cmocka_unit_test(test_quality),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
