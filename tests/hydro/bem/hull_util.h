/* Test support: a hull of revolution from its profile (hd_revolution_mesh),
 * with its waterline lid merged in when asked, and a BEM solver for it.
 * Header-only, static. */
#ifndef HYDRODE_TESTS_HULL_UTIL_H
#define HYDRODE_TESTS_HULL_UTIL_H

#include <hydrode/hd_bem.h>
#include <hydrode/hd_mesh.h>
#include <stdio.h>

/* profile "R,Z/..." at panel size h (m), ns sectors, grading (1: uniform
 * rows), the axis at c (NULL: the origin). */
static __attribute__((unused)) hd_mesh *tu_revolve(const char *profile, double h, int ns, double grading,
                                                   int lid, const double c[2]) {
  hd_revolution_def d;
  char err[256] = "";
  assert_int_equal(hd_revolution_parse(profile, &d, err, sizeof err), 0);
  d.panel_size = h;
  d.nsector = ns;
  d.grading = grading;
  if (c) {
    d.center[0] = c[0];
    d.center[1] = c[1];
  }
  hd_mesh *m = hd_revolution_mesh(&d, err, sizeof err);
  assert_non_null(m);
  if (lid) {
    hd_mesh *l = hd_revolution_lid(&d, err, sizeof err), *b = hd_mesh_merge(m, l);
    assert_non_null(b);
    hd_mesh_free(l);
    hd_mesh_free(m);
    m = b;
  }
  return m;
}

/* A solver for m: rho, g, depth (m, INFINITY deep), lid and symmetry flags. */
static __attribute__((unused)) hd_bem_solver *tu_bem_solver(const hd_mesh *m, double rho, double g, double depth,
                                                            int lid, int symmetry) {
  hd_bem_def d = hd_bem_default();
  d.rho = rho;
  d.g = g;
  d.depth = depth;
  d.lid = lid;
  d.symmetry = symmetry;
  hd_bem_solver *s = NULL;
  char err[256] = "";
  int rc = hd_bem_solver_create(m, &d, &s, err, sizeof err);
  if (rc) printf("%s\n", err);
  assert_int_equal(rc, 0);
  return s;
}

#endif
