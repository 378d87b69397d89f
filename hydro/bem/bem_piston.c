/* Thin piston bodies for the OWC chambers of a barge-generator hull
 * (hd_bem.h, docs/theory/bem.md "OWC chambers as piston bodies"): every
 * chamber open to the deck is closed by a flat cap `depth` below still water
 * (the generator's capped-moonpool geometry), and the cap's panels become a
 * body of their own. */
#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The panels of m with body[p] == b as a mesh of their own. */
static hd_mesh *subset(const hd_mesh *m, const int *body, int b, char *err, size_t errlen) {
  double *xyz = malloc(sizeof *xyz * 12 * (size_t)(m->npanel > 0 ? m->npanel : 1));
  int *nv = malloc(sizeof *nv * (size_t)(m->npanel > 0 ? m->npanel : 1)), n = 0;
  hd_mesh *out = NULL;
  if (xyz && nv) {
    for (int p = 0; p < m->npanel; p++) {
      if (body[p] != b) continue;
      nv[n] = hd_mesh_panel_nv(m, p);
      for (int k = 0; k < nv[n]; k++) {
        int v = m->v[4 * p + k];
        xyz[12 * n + 3 * k] = m->x[v];
        xyz[12 * n + 3 * k + 1] = m->y[v];
        xyz[12 * n + 3 * k + 2] = m->z[v];
      }
      n++;
    }
    out = hd_mesh_from_panels(n, xyz, nv, 1e-9, 0, err, errlen);
  } else if (err && errlen) {
    snprintf(err, errlen, "out of memory");
  }
  free(xyz);
  free(nv);
  return out;
}

int hd_bem_owc_pistons(const hd_barge_def *d, double depth, hd_mesh **hull, hd_mesh **piston,
                       int *npiston, char *err, size_t errlen) {
  if (hull) *hull = NULL;
  if (npiston) *npiston = 0;
  if (!d || !hull || !piston || !npiston) {
    if (err && errlen) snprintf(err, errlen, "hd_bem_owc_pistons: NULL argument");
    return HD_EINVAL;
  }
  if (!(depth > 0) || !(depth < d->draft)) {
    if (err && errlen)
      snprintf(err, errlen, "piston depth %g m must be between 0 and the draft %g m", depth, d->draft);
    return HD_EINVAL;
  }
  hd_barge_def c = *d;
  int np = 0, which[HD_BARGE_MAX_OPENINGS];
  for (int o = 0; o < c.nopen && o < HD_BARGE_MAX_OPENINGS; o++)
    if (!(c.open[o].cap_depth > 0)) {
      c.open[o].cap_depth = depth;
      which[np++] = o;
    }
  if (np == 0) {
    if (err && errlen) snprintf(err, errlen, "the barge has no chamber open to the deck");
    return HD_EINVAL;
  }
  hd_mesh *m = hd_barge_mesh(&c, err, errlen);
  if (!m) return HD_EINVAL;
  int *body = calloc((size_t)(m->npanel > 0 ? m->npanel : 1), sizeof *body);
  if (!body) {
    hd_mesh_free(m);
    if (err && errlen) snprintf(err, errlen, "out of memory");
    return HD_ENOMEM;
  }
  /* A cap panel: every vertex at z = -depth, centroid inside the chamber. */
  double tol = 1e-9 * (1 + d->width + d->length + d->height);
  for (int p = 0; p < m->npanel; p++) {
    body[p] = 0;
    int nv = hd_mesh_panel_nv(m, p), flat = 1;
    for (int k = 0; k < nv; k++) flat &= fabs(m->z[m->v[4 * p + k]] + depth) <= tol;
    if (!flat) continue;
    double n[3], a, ctr[3];
    hd_mesh_panel_geometry(m, p, n, &a, ctr);
    for (int k = 0; k < np; k++) {
      const hd_barge_opening *o = &c.open[which[k]];
      if (fabs(ctr[0] - o->center[0]) < 0.5 * o->size[0] &&
          fabs(ctr[1] - o->center[1]) < 0.5 * o->size[1])
        body[p] = 1 + k;
    }
  }
  int rc = HD_OK;
  *hull = subset(m, body, 0, err, errlen);
  if (!*hull) rc = HD_ENOMEM;
  for (int k = 0; k < np && !rc; k++)
    if (!(piston[k] = subset(m, body, 1 + k, err, errlen))) {
      for (int j = 0; j < k; j++) {
        hd_mesh_free(piston[j]);
        piston[j] = NULL;
      }
      rc = HD_ENOMEM;
    }
  if (rc) {
    hd_mesh_free(*hull);
    *hull = NULL;
  } else {
    *npiston = np;
  }
  free(body);
  hd_mesh_free(m);
  return rc;
}
