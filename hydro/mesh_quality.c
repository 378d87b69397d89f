/* What makes a constant-panel BEM inaccurate, measured (hd_mesh.h): panels
 * cut by the waterline (the solver refuses them: a grid line must lie at
 * z = 0), elongated panels, size jumps between neighbours, warped
 * quadrilaterals. The thresholds are where the verification set of
 * docs/theory/bem.md stops: its meshes, within 2 % of their references, have
 * aspect ratios up to 18 (the triangles round the axis of a disc of 48
 * sectors, the thin first rows at a graded keel edge), neighbour size ratios
 * up to 1.75 and no warp; beyond those the accuracy is not shown (the size
 * ratio of 3 is the usual panel-method rule, e.g. WAMIT's user manual on
 * panel discretisation). */
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hydro/mesh_internal.h"

static double dist2(const hd_mesh *m, int a, int b) {
  double dx = m->x[a] - m->x[b], dy = m->y[a] - m->y[b], dz = m->z[a] - m->z[b];
  return dx * dx + dy * dy + dz * dz;
}

int hd_mesh_quality_compute(const hd_mesh *m, hd_mesh_quality *q) {
  if (!m || !q) return HD_EINVAL;
  memset(q, 0, sizeof *q);
  q->size_min = INFINITY;
  double *size = malloc(sizeof *size * (size_t)(m->npanel ? m->npanel : 1));
  char *wet = calloc((size_t)(m->npanel ? m->npanel : 1), 1);
  if (!size || !wet) {
    free(size);
    free(wet);
    return HD_ENOMEM;
  }
  for (int p = 0; p < m->npanel; p++) {
    int nv = hd_mesh_panel_nv(m, p);
    double zmin = INFINITY, zmax = -INFINITY, lmax = 0;
    for (int k = 0; k < nv; k++) {
      int a = m->v[4 * p + k], b = m->v[4 * p + (k + 1) % nv];
      zmin = fmin(zmin, m->z[a]);
      zmax = fmax(zmax, m->z[a]);
      lmax = fmax(lmax, dist2(m, a, b));
    }
    double n[3], area, c[3];
    hd_mesh_panel_geometry(m, p, n, &area, c);
    size[p] = sqrt(area);
    double tol = 1e-9 * (1 + fabs(zmin));
    if (!(zmin < -tol)) continue;
    wet[p] = 1;
    q->nwet++;
    if (zmax > tol && q->ncross++ == 0) q->cross_panel = p + 1;
    q->size_min = fmin(q->size_min, size[p]);
    q->size_max = fmax(q->size_max, size[p]);
    double asp = area > 0 ? lmax / area : INFINITY;
    if (asp > q->aspect_max) {
      q->aspect_max = asp;
      q->aspect_panel = p + 1;
    }
    q->naspect += asp > HD_MESH_ASPECT_WARN;
    if (nv == 4 && size[p] > 0) {
      double c0[3] = {0, 0, 0}, w = 0;
      for (int k = 0; k < 4; k++) {
        int a = m->v[4 * p + k];
        c0[0] += 0.25 * m->x[a];
        c0[1] += 0.25 * m->y[a];
        c0[2] += 0.25 * m->z[a];
      }
      for (int k = 0; k < 4; k++) {
        int a = m->v[4 * p + k];
        w = fmax(w, fabs((m->x[a] - c0[0]) * n[0] + (m->y[a] - c0[1]) * n[1] + (m->z[a] - c0[2]) * n[2]));
      }
      w /= size[p];
      if (w > q->warp_max) {
        q->warp_max = w;
        q->warp_panel = p + 1;
      }
      q->nwarp += w > HD_MESH_WARP_WARN;
    }
  }
  if (q->nwet == 0) q->size_min = 0;
  int ne = 0;
  hd_mesh_edge *e = hd_mesh_edges_sorted(m, &ne);
  if (!e) {
    free(size);
    free(wet);
    return HD_ENOMEM;
  }
  for (int i = 0; i + 1 < ne; i++) {
    if (e[i].a != e[i + 1].a || e[i].b != e[i + 1].b) continue;
    int p = e[i].panel, r = e[i + 1].panel;
    if (!wet[p] || !wet[r] || !(size[p] > 0 && size[r] > 0)) continue;
    double j = size[p] > size[r] ? size[p] / size[r] : size[r] / size[p];
    if (j > q->jump_max) {
      q->jump_max = j;
      q->jump_panel[0] = p + 1;
      q->jump_panel[1] = r + 1;
    }
    q->njump += j > HD_MESH_JUMP_WARN;
  }
  free(e);
  free(size);
  free(wet);
  return 0;
}
