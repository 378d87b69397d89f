/* Symmetry planes of a BEM mesh (bem_solver.h).
 *
 * The mesh is symmetric about x = 0 when every panel (hull and lid alike)
 * has a mirror panel: same kind, same number of vertices, every mirrored
 * vertex on one of the partner's, to 1e-5 of the mesh's size (below). A panel lying
 * across the plane may be its own mirror. With the group {e, Rx, Ry, RxRy}
 * (or a part of it) the solution splits into parity parts phi_s, each solved
 * on one representative panel per orbit with each source panel's images
 * summed with the signs chi(s, r) (docs/theory/bem.md); a panel that is its
 * own image under r (r in its stabiliser) carries no part of a parity odd
 * under r. With several bodies only the panels count, not which body they
 * belong to: a plane may map one body onto another (the radiation right-hand
 * side of a DOF has no parity of its own, and is projected like any other). */
#include <hydrode/hd_error.h>

#include "hydro/bem/bem_solver.h"

#include <math.h>
#include <stdlib.h>

typedef struct keyed {
  double key;
  int idx;
} keyed;

static int by_key(const void *a, const void *b) {
  double x = ((const keyed *)a)->key, y = ((const keyed *)b)->key;
  return (x > y) - (x < y);
}

static void reflect(const double *p, int mask, double *out) {
  out[0] = mask & 1 ? -p[0] : p[0];
  out[1] = mask & 2 ? -p[1] : p[1];
  out[2] = p[2];
}

static int same_point(const double *a, const double *b, double tol) {
  return fabs(a[0] - b[0]) <= tol && fabs(a[1] - b[1]) <= tol && fabs(a[2] - b[2]) <= tol;
}

/* Is q the mirror (mask) of p? */
static int is_mirror(const bem_panel *p, const bem_panel *q, int mask, double tol) {
  if (p->lid != q->lid || p->nv != q->nv) return 0;
  for (int k = 0; k < p->nv; k++) {
    double v[3];
    reflect(p->v + 3 * k, mask, v);
    int found = 0;
    for (int l = 0; l < q->nv && !found; l++) found = same_point(v, q->v + 3 * l, tol);
    if (!found) return 0;
  }
  return 1;
}

/* mirror[p] for the reflection mask (1: x, 2: y); 0 when some panel has no
 * distinct mirror, 1 when all have, -1 out of memory. */
static int mirror_map(const hd_bem_solver *s, int mask, double tol, int *mirror) {
  int np = s->np, axis = mask == 1 ? 0 : 1;
  keyed *k = malloc(sizeof *k * np);
  if (!k) return -1;
  for (int p = 0; p < np; p++) {
    k[p].key = s->P[p].c[axis];
    k[p].idx = p;
  }
  qsort(k, np, sizeof *k, by_key);
  int ok = 1;
  for (int p = 0; p < np && ok; p++) {
    const bem_panel *a = &s->P[p];
    double target[3];
    reflect(a->c, mask, target);
    int lo = 0, hi = np; /* first key >= target - tol */
    while (lo < hi) {
      int mid = (lo + hi) / 2;
      if (k[mid].key < target[axis] - tol) lo = mid + 1;
      else hi = mid;
    }
    mirror[p] = -1;
    for (int t = lo; t < np && k[t].key <= target[axis] + tol; t++) {
      const bem_panel *b = &s->P[k[t].idx];
      if (same_point(target, b->c, tol) && is_mirror(a, b, mask, tol)) {
        mirror[p] = k[t].idx;
        break;
      }
    }
    if (mirror[p] < 0) ok = 0;
  }
  free(k);
  return ok;
}

int bem_symmetry_setup(hd_bem_solver *s, int allow) {
  int np = s->np;
  int *mx = malloc(sizeof *mx * np), *my = malloc(sizeof *my * np);
  if (!mx || !my) {
    free(mx);
    free(my);
    return HD_ENOMEM;
  }
  s->sym = 0;
  if (allow) {
    /* A mesh file keeps its coordinates to some digits (6 with C's %g, 7 in
     * a float STL): mirror vertices match to 1e-5 of the mesh's size, and to
     * a hundredth of its shortest panel edge, so that no two distinct vertices of
     * a panel can be taken for each other. The parity systems then solve the
     * mesh symmetrised to that tolerance. */
    double size = 0, emin = INFINITY;
    for (int p = 0; p < np; p++) {
      const bem_panel *q = &s->P[p];
      for (int k = 0; k < q->nv; k++) {
        const double *a = q->v + 3 * k, *b = q->v + 3 * ((k + 1) % q->nv);
        size = fmax(size, fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2]))));
        emin = fmin(emin, sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                               (a[2] - b[2]) * (a[2] - b[2])));
      }
    }
    double tol = fmin(1e-5 * size, 1e-2 * emin);
    int rx = mirror_map(s, 1, tol, mx), ry = mirror_map(s, 2, tol, my);
    if (rx < 0 || ry < 0) {
      free(mx);
      free(my);
      return HD_ENOMEM;
    }
    s->sym = (rx ? HD_BEM_SYM_X : 0) | (ry ? HD_BEM_SYM_Y : 0);
  }
  s->ng = 0;
  for (int r = 0; r < 4; r++)
    if ((r & ~s->sym) == 0) s->elem[s->ng++] = r;
  /* One representative per orbit, in panel order (so wetted ones first). */
  char *done = calloc(np, 1);
  s->img = malloc(sizeof *s->img * (size_t)np * s->ng);
  s->stab = malloc(sizeof *s->stab * np);
  if (!done || !s->img || !s->stab) {
    free(mx);
    free(my);
    free(done);
    return HD_ENOMEM;
  }
  int nr = 0, nrw = 0;
  for (int p = 0; p < np; p++) {
    if (done[p]) continue;
    int st = 0;
    for (int r = 0; r < s->ng; r++) {
      int e = s->elem[r], q = p;
      if (e & 1) q = mx[q];
      if (e & 2) q = my[q];
      s->img[(size_t)nr * s->ng + r] = q;
      done[q] = 1;
      if (q == p) st |= 1 << r;
    }
    s->stab[nr] = st;
    nr++;
    if (!s->P[p].lid) nrw++;
  }
  free(done);
  s->nr = nr;
  s->nrw = nrw;
  free(mx);
  free(my);
  return HD_OK;
}
