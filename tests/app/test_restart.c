/* Restart through the command line (app/cmd_run.c): a run stopped at T1
 * with a checkpoint, continued in a fresh process to T2, writes the rows
 * T1..T2 byte for byte as the run never interrupted (the .out and the CSV).
 * Cases: the reference operating case (NREL 5-MW BEM rotor read in place
 * from ../shared/reference, state-space radiation, turbulent wind, JONSWAP
 * sea, 8 catenaries) to 300 + 300 s; then, shorter, with lumped-mass lines,
 * with convolution radiation, with nonlinear Froude-Krylov (the shipped
 * operating scene) and in the single-body formulation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <sys/stat.h>

#include "test_cli_util.h"
#include "test_util.h"

#define REF HD_SOURCE_DIR "/../shared/reference/openfast-5mw-itibarge"

/* The data rows of a file from the row whose first field is `from` on
 * (the header, with its date, is left out). */
static const char *rows_from(const char *text, const char *from) {
  size_t n = strlen(from);
  for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
    if (strncmp(p, from, n) == 0 && (p[n] == '\t' || p[n] == ',')) return p;
  return NULL;
}

static int count_lines(const char *p) {
  int n = 0;
  for (; p && *p; p++) n += *p == '\n';
  return n;
}

/* Runs the three processes for a case and compares; `sets` is the shared
 * list of --set options (already quoted). */
static void restart_case(const char *name, const char *scene, const char *sets, double t1, double t2) {
  char dir[1024], args[12000], full[1200], first[1200], second[1200], chk[1200];
  snprintf(dir, sizeof dir, "%s/test_restart_%s", HD_BUILD_DIR, name);
  mkdir(dir, 0755);
  snprintf(full, sizeof full, "%s/full", dir);
  snprintf(first, sizeof first, "%s/first", dir);
  snprintf(second, sizeof second, "%s/second", dir);
  snprintf(chk, sizeof chk, "%s/run.chk", dir);
  remove(chk);
  const char *outs[3] = {full, first, second};
  for (int r = 0; r < 3; r++) {
    char extra[1400] = "";
    if (r == 1) snprintf(extra, sizeof extra, "--until %g --checkpoint '%s'", t1, chk);
    if (r == 2) snprintf(extra, sizeof extra, "--restart '%s'", chk);
    snprintf(args, sizeof args, "run '%s' %s --set simulation.duration=%g --csv -q -o '%s' %s", scene, sets, t2,
             outs[r], extra);
    cli_result res = run_cli(dir, args);
    if (res.code != 0) fprintf(stderr, "%s run %d: %s\n", name, r, res.err);
    assert_int_equal(res.code, 0);
    result_free(&res);
  }
  /* The scene's name is the output file's. */
  const char *base = strrchr(scene, '/') ? strrchr(scene, '/') + 1 : scene;
  char stem[256];
  snprintf(stem, sizeof stem, "%.*s", (int)(strlen(base) - 5), base);
  const char *ext[2] = {"out", "csv"};
  char from[2][64];
  snprintf(from[0], sizeof from[0], "%.9E", t1);
  snprintf(from[1], sizeof from[1], "%.9g", t1);
  for (int e = 0; e < 2; e++) {
    char pa[1500], pb[1500];
    snprintf(pa, sizeof pa, "%s/%s.%s", full, stem, ext[e]);
    snprintf(pb, sizeof pb, "%s/%s.%s", second, stem, ext[e]);
    char *a = slurp(pa), *b = slurp(pb);
    const char *ra = rows_from(a, from[e]), *rb = rows_from(b, from[e]);
    assert_non_null(ra);
    assert_non_null(rb);
    assert_true(count_lines(rb) > 2);
    if (strcmp(ra, rb) != 0) fprintf(stderr, "%s: the .%s rows from %g s differ\n", name, ext[e], t1);
    assert_string_equal(ra, rb);
    printf("%s: %d rows of .%s from %g s to %g s byte-identical after the restart\n", name, count_lines(rb), ext[e],
           t1, t2);
    free(a);
    free(b);
  }
}

static const char *bem_sets(void) {
  static char s[4096];
  snprintf(s, sizeof s,
           "--set turbine.aero.model=bem --set 'turbine.aero.aerodyn=%s/aerodyn/NRELOffshrBsline5MW_ITIBarge4_AeroDyn.dat'"
           " --set 'turbine.aero.airfoil_dir=%s/airfoils' --set 'turbine.aero.blade=%s/aerodyn/NRELOffshrBsline5MW_AeroDyn_blade.dat'",
           REF, REF, REF);
  return s;
}

#define WAMIT_OPERATING HD_TEST_SCENES "/iti_barge_wamit_operating.yaml"

static void test_operating_bem(void **state) {
  if (!tu_iti_wamit()) skip();
  restart_case("bem", WAMIT_OPERATING, bem_sets(), 300, 600);
}

static void test_lumped(void **state) {
  if (!tu_iti_wamit()) skip();
  restart_case("lumped", WAMIT_OPERATING,
               "--set 'mooring.lines[0].model=lumped' --set 'mooring.lines[2].model=lumped' "
               "--set 'mooring.lines[5].model=lumped'",
               20, 40);
}

static void test_convolution(void **state) {
  if (!tu_iti_wamit()) skip();
  restart_case("convolution", WAMIT_OPERATING, "--set 'bodies[0].hydro.radiation=convolution'", 30, 60);
}

static void test_nonlinear_fk(void **state) {
  /* Its render block drawn over no time: one VTK frame, no video. */
  restart_case("nonlinear_fk", HD_SHIPPED_SCENES "/iti_barge_operating.yaml",
               "--set render.formats=vtk --set render.duration=0", 15, 30);
}

static void test_single_body(void **state) {
  if (!tu_iti_wamit()) skip();
  char sets[4200];
  snprintf(sets, sizeof sets, "%s --set simulation.formulation=single-body", bem_sets());
  restart_case("single_body", WAMIT_OPERATING, sets, 30, 60);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_operating_bem), cmocka_unit_test(test_lumped),      cmocka_unit_test(test_convolution),
      cmocka_unit_test(test_nonlinear_fk),  cmocka_unit_test(test_single_body),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
