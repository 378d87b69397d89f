/* Parametric barge hulls: a box with vertical rectangular openings (OWC
 * chambers, moonpools), meshed on one conforming grid (hd_mesh.h). */
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hydro/mesh_internal.h"

hd_barge_def hd_barge_default(void) {
  hd_barge_def d;
  memset(&d, 0, sizeof d);
  d.width = 40;
  d.length = 40;
  d.height = 10;
  d.draft = 4;
  d.panel_size = 1;
  return d;
}

int hd_barge_add_chamber_grid(hd_barge_def *d, int nx, int ny, double sx, double sy, double wall) {
  if (!d || nx < 1 || ny < 1 || !(sx > 0) || !(sy > 0) || !(wall > 0) ||
      d->nopen + nx * ny > HD_BARGE_MAX_OPENINGS)
    return HD_EINVAL;
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < ny; j++) {
      hd_barge_opening *o = &d->open[d->nopen++];
      o->center[0] = (i - 0.5 * (nx - 1)) * (sx + wall);
      o->center[1] = (j - 0.5 * (ny - 1)) * (sy + wall);
      o->size[0] = sx;
      o->size[1] = sy;
      o->cap_depth = 0;
    }
  return 0;
}

int hd_barge_preset(const char *name, hd_barge_def *out) {
  if (!name || !out) return HD_EINVAL;
  *out = hd_barge_default();
  if (strcmp(name, "box") == 0) return 0;
  if (strcmp(name, "owc4") == 0) return hd_barge_add_chamber_grid(out, 2, 2, 5, 5, 0.5);
  if (strcmp(name, "iti") == 0) {
    out->nopen = 1;
    out->open[0].center[0] = out->open[0].center[1] = 0;
    out->open[0].size[0] = out->open[0].size[1] = 10;
    out->open[0].cap_depth = 0.01;
    return 0;
  }
  return HD_EINVAL;
}

/* ---- grid ------------------------------------------------------------------- */

static int dcmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Sorted unique breakpoints subdivided into equal parts no longer than h.
 * Returns the count written to out (cap entries), or -1 when out is short. */
static int grid_line(double *bp, int nbp, double h, double *out, int cap) {
  qsort(bp, (size_t)nbp, sizeof *bp, dcmp);
  int n = 0;
  double scale = fabs(bp[0]) + fabs(bp[nbp - 1]) + 1;
  for (int i = 0; i < nbp; i++)
    if (n == 0 || bp[i] - bp[n - 1] > 1e-9 * scale) bp[n++] = bp[i];
  int k = 0;
  for (int i = 0; i + 1 < n; i++) {
    int parts = (int)ceil((bp[i + 1] - bp[i]) / h - 1e-9);
    if (parts < 1) parts = 1;
    for (int j = 0; j < parts; j++) {
      if (k >= cap) return -1;
      out[k++] = bp[i] + (bp[i + 1] - bp[i]) * j / parts;
    }
  }
  if (k >= cap) return -1;
  out[k++] = bp[n - 1];
  return k;
}

typedef struct soup {
  double *xyz;
  int *nv;
  int n, cap;
} soup;

/* A rectangle on the plane coordinate[axis] = c, spanning [u0,u1] x [v0,v1]
 * in the next two axes (cyclic), normal +axis (sign > 0) or -axis. */
static int add_rect(soup *s, int axis, double c, double u0, double u1, double v0, double v1,
                    int sign) {
  if (s->n == s->cap) {
    int cap = s->cap ? 2 * s->cap : 1024;
    double *x = realloc(s->xyz, (size_t)cap * 12 * sizeof(double));
    if (!x) return HD_ENOMEM;
    s->xyz = x;
    int *nv = realloc(s->nv, (size_t)cap * sizeof(int));
    if (!nv) return HD_ENOMEM;
    s->nv = nv;
    s->cap = cap;
  }
  double uv[4][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
  int ua = (axis + 1) % 3, va = (axis + 2) % 3;
  for (int j = 0; j < 4; j++) {
    int q = sign > 0 ? j : (4 - j) % 4;
    double *r = s->xyz + 12 * s->n + 3 * j;
    r[axis] = c;
    r[ua] = uv[q][0];
    r[va] = uv[q][1];
  }
  s->nv[s->n++] = 4;
  return 0;
}

/* Index of the opening containing the point strictly inside, or -1. */
static int opening_at(const hd_barge_def *d, double x, double y) {
  for (int o = 0; o < d->nopen; o++) {
    const hd_barge_opening *p = &d->open[o];
    if (fabs(x - p->center[0]) < 0.5 * p->size[0] && fabs(y - p->center[1]) < 0.5 * p->size[1])
      return o;
  }
  return -1;
}

static int check_def(const hd_barge_def *d, char *err, size_t n) {
  if (!(d->width > 0) || !(d->length > 0) || !(d->height > 0)) {
    hd_mesh_msg(err, n, "width, length and height must be > 0");
    return HD_EINVAL;
  }
  if (!(d->draft > 0) || !(d->draft < d->height)) {
    hd_mesh_msg(err, n, "draft must be between 0 and the height %g m (got %g)", d->height, d->draft);
    return HD_EINVAL;
  }
  if (!(d->panel_size > 0)) {
    hd_mesh_msg(err, n, "panel size must be > 0");
    return HD_EINVAL;
  }
  if (d->nopen < 0 || d->nopen > HD_BARGE_MAX_OPENINGS) {
    hd_mesh_msg(err, n, "at most %d openings", HD_BARGE_MAX_OPENINGS);
    return HD_EINVAL;
  }
  for (int o = 0; o < d->nopen; o++) {
    const hd_barge_opening *p = &d->open[o];
    double x0 = p->center[0] - 0.5 * p->size[0], x1 = p->center[0] + 0.5 * p->size[0];
    double y0 = p->center[1] - 0.5 * p->size[1], y1 = p->center[1] + 0.5 * p->size[1];
    if (!(p->size[0] > 0) || !(p->size[1] > 0)) {
      hd_mesh_msg(err, n, "opening %d: size must be > 0", o + 1);
      return HD_EINVAL;
    }
    if (!(x0 > -0.5 * d->width) || !(x1 < 0.5 * d->width) || !(y0 > -0.5 * d->length) ||
        !(y1 < 0.5 * d->length)) {
      hd_mesh_msg(err, n, "opening %d (centre %g, %g m, size %g x %g m) does not lie inside the hull",
                  o + 1, p->center[0], p->center[1], p->size[0], p->size[1]);
      return HD_EINVAL;
    }
    if (p->cap_depth > 0 && !(p->cap_depth < d->draft)) {
      hd_mesh_msg(err, n, "opening %d: cap depth %g m must be less than the draft %g m", o + 1,
                  p->cap_depth, d->draft);
      return HD_EINVAL;
    }
    for (int q = 0; q < o; q++) {
      const hd_barge_opening *r = &d->open[q];
      double gx = fabs(p->center[0] - r->center[0]) - 0.5 * (p->size[0] + r->size[0]);
      double gy = fabs(p->center[1] - r->center[1]) - 0.5 * (p->size[1] + r->size[1]);
      if (gx <= 0 && gy <= 0) {
        hd_mesh_msg(err, n, "openings %d and %d overlap or touch (walls need a thickness > 0)", q + 1,
                    o + 1);
        return HD_EINVAL;
      }
    }
  }
  return 0;
}

/* Generate the hull (lid = 0) or its interior waterplane lid (lid = 1). */
static hd_mesh *barge_surface(const hd_barge_def *d, int lid, char *err, size_t errlen) {
  if (!d) {
    hd_mesh_msg(err, errlen, "no barge definition");
    return NULL;
  }
  if (check_def(d, err, errlen)) return NULL;
  int nb = 2 * d->nopen + 3, cap = 100000;
  double *bx = malloc(sizeof(double) * (size_t)nb), *by = malloc(sizeof(double) * (size_t)nb),
         *bz = malloc(sizeof(double) * (size_t)nb);
  double *X = malloc(sizeof(double) * (size_t)cap), *Y = malloc(sizeof(double) * (size_t)cap),
         *Z = malloc(sizeof(double) * (size_t)cap);
  soup s = {0};
  hd_mesh *m = NULL;
  int rc = 0;
  if (!bx || !by || !bz || !X || !Y || !Z) goto nomem;
  double zk = -d->draft, zd = d->height - d->draft;
  int kx = 0, ky = 0, kz = 0;
  bx[kx++] = -0.5 * d->width;
  bx[kx++] = 0.5 * d->width;
  by[ky++] = -0.5 * d->length;
  by[ky++] = 0.5 * d->length;
  bz[kz++] = zk;
  bz[kz++] = 0;
  bz[kz++] = zd;
  for (int o = 0; o < d->nopen; o++) {
    const hd_barge_opening *p = &d->open[o];
    bx[kx++] = p->center[0] - 0.5 * p->size[0];
    bx[kx++] = p->center[0] + 0.5 * p->size[0];
    by[ky++] = p->center[1] - 0.5 * p->size[1];
    by[ky++] = p->center[1] + 0.5 * p->size[1];
    if (p->cap_depth > 0) bz[kz++] = -p->cap_depth;
  }
  int nx = grid_line(bx, kx, d->panel_size, X, cap), ny = grid_line(by, ky, d->panel_size, Y, cap),
      nz = grid_line(bz, kz, d->panel_size, Z, cap);
  if (nx < 0 || ny < 0 || nz < 0 || (double)nx * ny > 4e6) {
    hd_mesh_msg(err, errlen, "panel size %g m is too small for this hull", d->panel_size);
    goto fail;
  }
  if (lid) {
    /* The hull's interior at the still-water plane: every grid cell outside
     * the openings, on the same grid lines as the hull's waterline, normal up.
     * A capped opening's cell is left out too (the solid above its cap is
     * cap_depth thin, and a lid there would sit on top of the cap panels). */
    for (int i = 0; i + 1 < nx; i++)
      for (int j = 0; j + 1 < ny; j++)
        if (opening_at(d, 0.5 * (X[i] + X[i + 1]), 0.5 * (Y[j] + Y[j + 1])) < 0 &&
            (rc = add_rect(&s, 2, 0.0, X[i], X[i + 1], Y[j], Y[j + 1], 1)))
          goto nomem;
    goto build;
  }
  /* Keel, deck and caps. */
  for (int i = 0; i + 1 < nx; i++)
    for (int j = 0; j + 1 < ny; j++) {
      int o = opening_at(d, 0.5 * (X[i] + X[i + 1]), 0.5 * (Y[j] + Y[j + 1]));
      if (o < 0 && (rc = add_rect(&s, 2, zk, X[i], X[i + 1], Y[j], Y[j + 1], -1))) goto nomem;
      if ((o < 0 || d->open[o].cap_depth > 0) &&
          (rc = add_rect(&s, 2, zd, X[i], X[i + 1], Y[j], Y[j + 1], 1)))
        goto nomem;
      if (o >= 0 && d->open[o].cap_depth > 0 &&
          (rc = add_rect(&s, 2, -d->open[o].cap_depth, X[i], X[i + 1], Y[j], Y[j + 1], -1)))
        goto nomem;
    }
  /* Outer sides: x = const spans (y, z); y = const spans (z, x). */
  for (int k = 0; k + 1 < nz; k++) {
    for (int j = 0; j + 1 < ny; j++)
      if ((rc = add_rect(&s, 0, 0.5 * d->width, Y[j], Y[j + 1], Z[k], Z[k + 1], 1)) ||
          (rc = add_rect(&s, 0, -0.5 * d->width, Y[j], Y[j + 1], Z[k], Z[k + 1], -1)))
        goto nomem;
    for (int i = 0; i + 1 < nx; i++)
      if ((rc = add_rect(&s, 1, 0.5 * d->length, Z[k], Z[k + 1], X[i], X[i + 1], 1)) ||
          (rc = add_rect(&s, 1, -0.5 * d->length, Z[k], Z[k + 1], X[i], X[i + 1], -1)))
        goto nomem;
  }
  /* Opening walls face into the opening, from the keel to the deck or cap. */
  for (int o = 0; o < d->nopen; o++) {
    const hd_barge_opening *p = &d->open[o];
    double x0 = p->center[0] - 0.5 * p->size[0], x1 = p->center[0] + 0.5 * p->size[0];
    double y0 = p->center[1] - 0.5 * p->size[1], y1 = p->center[1] + 0.5 * p->size[1];
    double top = p->cap_depth > 0 ? -p->cap_depth : zd;
    for (int k = 0; k + 1 < nz; k++) {
      double zm = 0.5 * (Z[k] + Z[k + 1]);
      if (zm > top) continue;
      for (int j = 0; j + 1 < ny; j++) {
        double ym = 0.5 * (Y[j] + Y[j + 1]);
        if (ym <= y0 || ym >= y1) continue;
        if ((rc = add_rect(&s, 0, x0, Y[j], Y[j + 1], Z[k], Z[k + 1], 1)) ||
            (rc = add_rect(&s, 0, x1, Y[j], Y[j + 1], Z[k], Z[k + 1], -1)))
          goto nomem;
      }
      for (int i = 0; i + 1 < nx; i++) {
        double xm = 0.5 * (X[i] + X[i + 1]);
        if (xm <= x0 || xm >= x1) continue;
        if ((rc = add_rect(&s, 1, y0, Z[k], Z[k + 1], X[i], X[i + 1], 1)) ||
            (rc = add_rect(&s, 1, y1, Z[k], Z[k + 1], X[i], X[i + 1], -1)))
          goto nomem;
      }
    }
  }
build:;
  double tol = 1e-7 * (d->width + d->length + d->height);
  m = hd_mesh_from_panels(s.n, s.xyz, s.nv, tol, 0, err, errlen);
  goto done;
nomem:
  hd_mesh_msg(err, errlen, "out of memory");
fail:
  m = NULL;
done:
  free(bx);
  free(by);
  free(bz);
  free(X);
  free(Y);
  free(Z);
  free(s.xyz);
  free(s.nv);
  return m;
}

hd_mesh *hd_barge_mesh(const hd_barge_def *d, char *err, size_t errlen) {
  return barge_surface(d, 0, err, errlen);
}

hd_mesh *hd_barge_lid(const hd_barge_def *d, char *err, size_t errlen) {
  return barge_surface(d, 1, err, errlen);
}
