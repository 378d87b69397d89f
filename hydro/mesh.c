/* Panel mesh type, welding, checks and orientation (hd_mesh.h). */
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydro/mesh_internal.h"

void hd_mesh_msg(char *err, size_t n, const char *fmt, ...) {
  if (!err || n == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, n, fmt, ap);
  va_end(ap);
}

hd_mesh *hd_mesh_alloc(int nvert, int npanel) {
  if (nvert < 0 || npanel < 0) return NULL;
  hd_mesh *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  size_t nv = (size_t)(nvert ? nvert : 1), np = (size_t)(npanel ? npanel : 1);
  m->x = calloc(nv, sizeof(double));
  m->y = calloc(nv, sizeof(double));
  m->z = calloc(nv, sizeof(double));
  m->v = malloc(4 * np * sizeof(int));
  if (!m->x || !m->y || !m->z || !m->v) {
    hd_mesh_free(m);
    return NULL;
  }
  for (size_t i = 0; i < 4 * np; i++) m->v[i] = -1;
  m->nvert = nvert;
  m->npanel = npanel;
  return m;
}

hd_mesh *hd_mesh_merge(const hd_mesh *a, const hd_mesh *b) {
  if (!a || !b) return NULL;
  hd_mesh *m = hd_mesh_alloc(a->nvert + b->nvert, a->npanel + b->npanel);
  if (!m) return NULL;
  const hd_mesh *part[2] = {a, b};
  int v0 = 0, p0 = 0;
  for (int k = 0; k < 2; k++) {
    const hd_mesh *q = part[k];
    for (int i = 0; i < q->nvert; i++) {
      m->x[v0 + i] = q->x[i];
      m->y[v0 + i] = q->y[i];
      m->z[v0 + i] = q->z[i];
    }
    for (int i = 0; i < 4 * q->npanel; i++)
      m->v[4 * p0 + i] = q->v[i] < 0 ? -1 : q->v[i] + v0;
    v0 += q->nvert;
    p0 += q->npanel;
  }
  return m;
}

/* The panels of m with flat_at_zero == want, vertices renumbered. */
static hd_mesh *select_panels(const hd_mesh *m, const char *flat, int want) {
  int np = 0;
  for (int p = 0; p < m->npanel; p++) np += flat[p] == want;
  int *map = malloc(sizeof *map * (size_t)(m->nvert ? m->nvert : 1));
  if (!map) return NULL;
  for (int i = 0; i < m->nvert; i++) map[i] = -1;
  int nv = 0;
  for (int p = 0; p < m->npanel; p++)
    if (flat[p] == want)
      for (int k = 0; k < 4; k++) {
        int v = m->v[4 * p + k];
        if (v >= 0 && map[v] < 0) map[v] = nv++;
      }
  hd_mesh *o = hd_mesh_alloc(nv, np);
  if (o) {
    for (int i = 0; i < m->nvert; i++)
      if (map[i] >= 0) {
        o->x[map[i]] = m->x[i];
        o->y[map[i]] = m->y[i];
        o->z[map[i]] = m->z[i];
      }
    int q = 0;
    for (int p = 0; p < m->npanel; p++)
      if (flat[p] == want) {
        for (int k = 0; k < 4; k++) o->v[4 * q + k] = m->v[4 * p + k] < 0 ? -1 : map[m->v[4 * p + k]];
        q++;
      }
  }
  free(map);
  return o;
}

int hd_mesh_split_lid(const hd_mesh *m, double tol, hd_mesh **hull, hd_mesh **lid) {
  *hull = *lid = NULL;
  char *flat = malloc((size_t)(m->npanel ? m->npanel : 1));
  if (!flat) return HD_ENOMEM;
  int nlid = 0;
  for (int p = 0; p < m->npanel; p++) {
    int nv = hd_mesh_panel_nv(m, p), at0 = 1;
    for (int k = 0; k < nv; k++) at0 &= fabs(m->z[m->v[4 * p + k]]) <= tol;
    flat[p] = (char)at0;
    nlid += at0;
  }
  *hull = select_panels(m, flat, 0);
  if (nlid) *lid = select_panels(m, flat, 1);
  free(flat);
  if (!*hull || (nlid && !*lid)) {
    hd_mesh_free(*hull);
    hd_mesh_free(*lid);
    *hull = *lid = NULL;
    return HD_ENOMEM;
  }
  return 0;
}

void hd_mesh_free(hd_mesh *m) {
  if (!m) return;
  free(m->x);
  free(m->y);
  free(m->z);
  free(m->v);
  free(m);
}

int hd_mesh_panel_nv(const hd_mesh *m, int p) {
  if (!m || p < 0 || p >= m->npanel) return 0;
  return m->v[4 * p + 3] < 0 ? 3 : 4;
}

void hd_mesh_panel_geometry(const hd_mesh *m, int p, double normal[3], double *area,
                            double centroid[3]) {
  int nv = hd_mesh_panel_nv(m, p);
  if (nv == 0) {
    if (area) *area = 0;
    for (int k = 0; k < 3; k++) {
      if (normal) normal[k] = 0;
      if (centroid) centroid[k] = 0;
    }
    return;
  }
  const int *v = m->v + 4 * p;
  double a[3] = {0, 0, 0}, c[3] = {0, 0, 0}, atot = 0;
  /* Fan of triangles from vertex 0: vector area and area-weighted centroid. */
  for (int t = 1; t + 1 < nv; t++) {
    int i0 = v[0], i1 = v[t], i2 = v[t + 1];
    double e1[3] = {m->x[i1] - m->x[i0], m->y[i1] - m->y[i0], m->z[i1] - m->z[i0]};
    double e2[3] = {m->x[i2] - m->x[i0], m->y[i2] - m->y[i0], m->z[i2] - m->z[i0]};
    double n[3] = {0.5 * (e1[1] * e2[2] - e1[2] * e2[1]), 0.5 * (e1[2] * e2[0] - e1[0] * e2[2]),
                   0.5 * (e1[0] * e2[1] - e1[1] * e2[0])};
    double at = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++) a[k] += n[k];
    c[0] += at * (m->x[i0] + m->x[i1] + m->x[i2]) / 3;
    c[1] += at * (m->y[i0] + m->y[i1] + m->y[i2]) / 3;
    c[2] += at * (m->z[i0] + m->z[i1] + m->z[i2]) / 3;
    atot += at;
  }
  double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (area) *area = len;
  for (int k = 0; k < 3; k++) {
    if (normal) normal[k] = len > 0 ? a[k] / len : 0;
    if (centroid) centroid[k] = atot > 0 ? c[k] / atot : 0;
  }
  if (centroid && !(atot > 0)) {
    /* Degenerate: the vertex mean, so that messages say where it is. */
    centroid[0] = centroid[1] = centroid[2] = 0;
    for (int j = 0; j < nv; j++) {
      centroid[0] += m->x[v[j]] / nv;
      centroid[1] += m->y[v[j]] / nv;
      centroid[2] += m->z[v[j]] / nv;
    }
  }
}

/* ---- welding ------------------------------------------------------------- */

typedef struct {
  double key;
  int i;
} keyed;

static int keyed_cmp(const void *a, const void *b) {
  double ka = ((const keyed *)a)->key, kb = ((const keyed *)b)->key;
  return (ka > kb) - (ka < kb);
}

hd_mesh *hd_mesh_from_panels(int npanel, const double *xyz, const int *nv, double tol,
                             int keep_degenerate, char *err, size_t errlen) {
  if (npanel <= 0 || !xyz || !nv) {
    hd_mesh_msg(err, errlen, "no panels");
    return NULL;
  }
  int n = 4 * npanel;
  keyed *k = malloc((size_t)n * sizeof *k);
  int *map = malloc((size_t)n * sizeof *map);
  hd_mesh *m = hd_mesh_alloc(n, npanel);
  if (!k || !map || !m) {
    free(k);
    free(map);
    hd_mesh_free(m);
    hd_mesh_msg(err, errlen, "out of memory");
    return NULL;
  }
  /* Sort along a generic direction so that grid planes do not tie. */
  const double dir[3] = {0.8017837, 0.5345225, 0.2672612};
  int nk = 0;
  for (int p = 0; p < npanel; p++) {
    if (nv[p] != 3 && nv[p] != 4) {
      hd_mesh_msg(err, errlen, "panel %d has %d vertices (3 or 4 expected)", p + 1, nv[p]);
      goto fail;
    }
    for (int j = 0; j < 4; j++) {
      int q = 4 * p + j;
      map[q] = -1;
      if (j >= nv[p]) continue;
      const double *r = xyz + 3 * q;
      if (!isfinite(r[0]) || !isfinite(r[1]) || !isfinite(r[2])) {
        hd_mesh_msg(err, errlen, "panel %d: vertex %d is not a finite number", p + 1, j + 1);
        goto fail;
      }
      k[nk].key = r[0] * dir[0] + r[1] * dir[1] + r[2] * dir[2];
      k[nk].i = q;
      nk++;
    }
  }
  qsort(k, (size_t)nk, sizeof *k, keyed_cmp);
  int nvert = 0;
  double span = tol * 1.7320508 + 1e-300;
  for (int a = 0; a < nk; a++) {
    int qa = k[a].i;
    if (map[qa] >= 0) continue;
    const double *ra = xyz + 3 * qa;
    m->x[nvert] = ra[0];
    m->y[nvert] = ra[1];
    m->z[nvert] = ra[2];
    map[qa] = nvert;
    for (int b = a + 1; b < nk && k[b].key - k[a].key <= span; b++) {
      int qb = k[b].i;
      if (map[qb] >= 0) continue;
      const double *rb = xyz + 3 * qb;
      double dx = rb[0] - ra[0], dy = rb[1] - ra[1], dz = rb[2] - ra[2];
      if (dx * dx + dy * dy + dz * dz <= tol * tol) map[qb] = nvert;
    }
    nvert++;
  }
  int np = 0;
  for (int p = 0; p < npanel; p++) {
    int ids[4], c = 0;
    for (int j = 0; j < nv[p]; j++) {
      int id = map[4 * p + j];
      if (c > 0 && ids[c - 1] == id) continue;
      ids[c++] = id;
    }
    if (c > 1 && ids[c - 1] == ids[0]) c--;
    if (c == 4 && (ids[0] == ids[2] || ids[1] == ids[3])) c = 2; /* a bow tie of two points */
    if (c < 3) {
      if (!keep_degenerate) continue;
      /* Kept so that hd_mesh_check names it: the original first three vertices. */
      for (int j = 0; j < 3; j++) m->v[4 * np + j] = map[4 * p + j];
      m->v[4 * np + 3] = -1;
      np++;
      continue;
    }
    for (int j = 0; j < 4; j++) m->v[4 * np + j] = j < c ? ids[j] : -1;
    np++;
  }
  free(k);
  free(map);
  m->nvert = nvert;
  m->npanel = np;
  if (np == 0) {
    hd_mesh_msg(err, errlen, "every panel is degenerate");
    hd_mesh_free(m);
    return NULL;
  }
  return m;
fail:
  free(k);
  free(map);
  hd_mesh_free(m);
  return NULL;
}

/* ---- edges ---------------------------------------------------------------- */

typedef hd_mesh_edge edge;

static int edge_cmp(const void *pa, const void *pb) {
  const edge *x = pa, *y = pb;
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  if (x->b != y->b) return x->b < y->b ? -1 : 1;
  return (x->panel > y->panel) - (x->panel < y->panel);
}

hd_mesh_edge *hd_mesh_edges_sorted(const hd_mesh *m, int *ne) {
  edge *e = malloc(4 * (size_t)(m->npanel ? m->npanel : 1) * sizeof *e);
  if (!e) return NULL;
  int n = 0;
  for (int p = 0; p < m->npanel; p++) {
    int nv = hd_mesh_panel_nv(m, p);
    for (int j = 0; j < nv; j++) {
      int a = m->v[4 * p + j], b = m->v[4 * p + (j + 1) % nv];
      if (a == b) continue;
      e[n].a = a < b ? a : b;
      e[n].b = a < b ? b : a;
      e[n].panel = p;
      e[n].dir = a < b ? 1 : -1;
      n++;
    }
  }
  qsort(e, (size_t)n, sizeof *e, edge_cmp);
  *ne = n;
  return e;
}

static double signed_volume(const hd_mesh *m, int p) {
  double n[3], a, c[3];
  hd_mesh_panel_geometry(m, p, n, &a, c);
  return c[2] * n[2] * a;
}

int hd_mesh_check(const hd_mesh *m, double tol, char *err, size_t errlen) {
  if (!m || m->npanel <= 0) {
    hd_mesh_msg(err, errlen, "empty mesh");
    return HD_EINVAL;
  }
  double asum = 0;
  for (int p = 0; p < m->npanel; p++) {
    double a;
    hd_mesh_panel_geometry(m, p, NULL, &a, NULL);
    asum += a;
  }
  double amin = 1e-9 * asum / m->npanel;
  for (int p = 0; p < m->npanel; p++) {
    const int *v = m->v + 4 * p;
    int nv = hd_mesh_panel_nv(m, p), rep = 0;
    for (int i = 0; i < nv; i++)
      for (int j = i + 1; j < nv; j++) rep |= v[i] == v[j];
    double a, c[3];
    hd_mesh_panel_geometry(m, p, NULL, &a, c);
    if (rep || !(a > amin)) {
      hd_mesh_msg(err, errlen, "panel %d is degenerate (area %.3g m^2 at (%.3f, %.3f, %.3f) m)", p + 1,
                  a, c[0], c[1], c[2]);
      return HD_EINVAL;
    }
  }
  int ne, rc = 0;
  edge *e = hd_mesh_edges_sorted(m, &ne);
  if (!e) {
    hd_mesh_msg(err, errlen, "out of memory");
    return HD_ENOMEM;
  }
  /* An inverted panel runs every shared edge the same way as its
   * neighbours; name the panel with the most such edges. */
  int *bad = calloc((size_t)m->npanel, sizeof(int));
  if (!bad) {
    free(e);
    hd_mesh_msg(err, errlen, "out of memory");
    return HD_ENOMEM;
  }
  int worst = -1;
  for (int i = 0; i + 1 < ne; i++)
    if (e[i].a == e[i + 1].a && e[i].b == e[i + 1].b && e[i].dir == e[i + 1].dir) {
      int p = e[i].panel, q = e[i + 1].panel;
      bad[p]++;
      bad[q]++;
      if (worst < 0 || bad[p] > bad[worst]) worst = p;
      if (bad[q] > bad[worst]) worst = q;
    }
  for (int i = 0; i < ne && !rc;) {
    int j = i;
    while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b) j++;
    int cnt = j - i, a = e[i].a, b = e[i].b;
    if (cnt == 1) {
      double zmin = fmin(m->z[a], m->z[b]);
      if (zmin < -tol) {
        hd_mesh_msg(err, errlen,
                    "panel %d: open edge from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f) m below the "
                    "waterline (a hole in the hull)",
                    e[i].panel + 1, m->x[a], m->y[a], m->z[a], m->x[b], m->y[b], m->z[b]);
        rc = HD_EINVAL;
      }
    } else if (cnt > 2) {
      hd_mesh_msg(err, errlen, "panel %d: edge at (%.3f, %.3f, %.3f) m is shared by %d panels",
                  e[i].panel + 1, 0.5 * (m->x[a] + m->x[b]), 0.5 * (m->y[a] + m->y[b]),
                  0.5 * (m->z[a] + m->z[b]), cnt);
      rc = HD_EINVAL;
    }
    i = j;
  }
  if (!rc && worst >= 0) {
    double c[3];
    hd_mesh_panel_geometry(m, worst, NULL, NULL, c);
    hd_mesh_msg(err, errlen,
                "panel %d (centroid (%.3f, %.3f, %.3f) m) is inverted: %d of its edges run the "
                "same way as in the neighbouring panel",
                worst + 1, c[0], c[1], c[2], bad[worst]);
    rc = HD_EINVAL;
  }
  free(bad);
  free(e);
  if (rc) return rc;
  double vol = 0;
  for (int p = 0; p < m->npanel; p++) vol += signed_volume(m, p);
  if (!(vol > 0)) {
    hd_mesh_msg(err, errlen,
                "the normals point into the hull (enclosed volume %.6g m^3): every panel is "
                "inverted, reverse the vertex order",
                vol);
    return HD_EINVAL;
  }
  return 0;
}

static void flip_panel(hd_mesh *m, int p) {
  int *v = m->v + 4 * p;
  int nv = hd_mesh_panel_nv(m, p);
  int t = v[1];
  v[1] = v[nv - 1];
  v[nv - 1] = t;
}

int hd_mesh_orient(hd_mesh *m) {
  if (!m) return HD_EINVAL;
  int ne, np = m->npanel;
  edge *e = hd_mesh_edges_sorted(m, &ne);
  /* Adjacency in CSR form: for each manifold edge pair, both directions. */
  int *deg = calloc((size_t)np + 1, sizeof(int));
  int *adj = malloc(2 * (size_t)(ne ? ne : 1) * sizeof(int));
  int *same = malloc(2 * (size_t)(ne ? ne : 1) * sizeof(int));
  int *flip = malloc((size_t)(np ? np : 1) * sizeof(int));
  int *comp = malloc((size_t)(np ? np : 1) * sizeof(int));
  int *queue = malloc((size_t)(np ? np : 1) * sizeof(int));
  int *fill = calloc((size_t)np + 1, sizeof(int));
  int rc = 0;
  if (!e || !deg || !adj || !same || !flip || !comp || !queue || !fill) {
    rc = HD_ENOMEM;
    goto done;
  }
  for (int i = 0; i + 1 < ne; i++)
    if (e[i].a == e[i + 1].a && e[i].b == e[i + 1].b &&
        (i + 2 >= ne || e[i + 2].a != e[i].a || e[i + 2].b != e[i].b) &&
        (i == 0 || e[i - 1].a != e[i].a || e[i - 1].b != e[i].b)) {
      deg[e[i].panel + 1]++;
      deg[e[i + 1].panel + 1]++;
    }
  for (int p = 0; p < np; p++) deg[p + 1] += deg[p];
  for (int i = 0; i + 1 < ne; i++)
    if (e[i].a == e[i + 1].a && e[i].b == e[i + 1].b &&
        (i + 2 >= ne || e[i + 2].a != e[i].a || e[i + 2].b != e[i].b) &&
        (i == 0 || e[i - 1].a != e[i].a || e[i - 1].b != e[i].b)) {
      int p = e[i].panel, q = e[i + 1].panel, s = e[i].dir == e[i + 1].dir;
      adj[deg[p] + fill[p]] = q;
      same[deg[p] + fill[p]++] = s;
      adj[deg[q] + fill[q]] = p;
      same[deg[q] + fill[q]++] = s;
    }
  for (int p = 0; p < np; p++) comp[p] = -1;
  int ncomp = 0, flipped = 0;
  for (int p0 = 0; p0 < np; p0++) {
    if (comp[p0] >= 0) continue;
    int head = 0, tail = 0;
    queue[tail++] = p0;
    comp[p0] = ncomp;
    flip[p0] = 0;
    double vol = 0;
    while (head < tail) {
      int p = queue[head++];
      vol += (flip[p] ? -1 : 1) * signed_volume(m, p);
      for (int k = deg[p]; k < deg[p + 1]; k++) {
        int q = adj[k];
        if (comp[q] >= 0) continue;
        comp[q] = ncomp;
        /* Neighbours running a shared edge the same way need opposite flips. */
        flip[q] = same[k] ? !flip[p] : flip[p];
        queue[tail++] = q;
      }
    }
    int outward = vol >= 0;
    for (int i = 0; i < tail; i++) {
      int p = queue[i];
      if (flip[p] == outward) {
        flip_panel(m, p);
        flipped++;
      }
    }
    ncomp++;
  }
  rc = flipped;
done:
  free(e);
  free(deg);
  free(adj);
  free(same);
  free(flip);
  free(comp);
  free(queue);
  free(fill);
  return rc;
}

void hd_mesh_set_free(hd_mesh_set *s) {
  if (!s) return;
  for (int i = 0; i < s->n; i++) {
    hd_mesh_free(s->item[i].mesh);
    hd_mesh_free(s->item[i].lid);
  }
  free(s->item);
  free(s);
}
