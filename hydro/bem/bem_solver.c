/* The reusable BEM solver (hd_bem.h): Green's identity for the potential on
 * constant flat panels, collocated at the centroids (docs/theory/bem.md),
 *   2 pi phi_i - sum_j phi_j int_{S_j} dG/dn_xi dS + sum_l sigma_l int_{L_l} G dS
 *       = -sum_j (dphi/dn)_j int_{S_j} G dS
 * at each wetted centroid x_i, and the same without the free term 2 pi phi_i
 * at each lid centroid (a point outside the fluid: the extended boundary
 * integral equation, sigma the lid's source strength, 0 for exact data).
 * G = 1/r + 1/r1 + Gw; n into the fluid.
 *
 * What is frequency-independent is done once at create: the panels, the
 * symmetry group (bem_symmetry.c) and the exact Rankine integrals of
 * 1/r + 1/r1 for every (representative centroid, representative panel) pair,
 * summed over the panel's mirror images with each parity's signs, kept as
 * real matrices. A solve adds the wave part (Gauss points on near panels,
 * the centroid on far ones), forms one complex system per parity and solves
 * it by LU (zgesv) with the six radiation and the diffraction right-hand
 * sides. The solver is read-only after create; every solve allocates its
 * own work arrays, so solves may run in parallel threads. */
#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>

#include "hydro/bem/bem_solver.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int fail(char *err, size_t errlen, int rc, const char *fmt, ...) {
  if (err && errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
  }
  return rc;
}

double bem_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Above this K x panel diameter the wave's phase varies across a panel:
 * the wave term and the incident wave are integrated by the panel's Gauss
 * points rather than sampled at its centroid, whatever the distance. With
 * the centroid the ITI barge at 1 m panels had B33 45 % below WAMIT's at
 * 1.8 rad/s and negative from 1.9 rad/s (-3 % and positive with the Gauss
 * points); a 2 x 2 x 1 m box at 1/6 m panels at its irregular frequency gave
 * B33 61.76, 61.37, 60.73 N s/m at 1/6, 1/8, 1/12 m panels with the
 * centroid, 60.53, 60.46, 60.38 with the Gauss points (docs/theory/bem.md). */
#define BEM_PHASE_KD 0.2

/* Gauss points: 2x2 on the bilinear quadrilateral, the 3-point interior rule
 * on a triangle; weights include the area Jacobian. Neither rule has a point
 * at the centroid (the lid's log-singular self term relies on it). */
static void panel_gauss(bem_panel *p) {
  if (p->nv == 3) {
    static const double b[3][3] = {{2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6},
                                   {1.0 / 6, 1.0 / 6, 2.0 / 3}};
    p->nq = 3;
    for (int g = 0; g < 3; g++) {
      for (int c = 0; c < 3; c++)
        p->q[g][c] = b[g][0] * p->v[c] + b[g][1] * p->v[3 + c] + b[g][2] * p->v[6 + c];
      p->qw[g] = p->area / 3.0;
    }
    return;
  }
  const double gx = 1.0 / sqrt(3.0);
  p->nq = 4;
  double wsum = 0;
  for (int g = 0; g < 4; g++) {
    double u = (g & 1) ? gx : -gx, w = (g & 2) ? gx : -gx;
    double N[4] = {0.25 * (1 - u) * (1 - w), 0.25 * (1 + u) * (1 - w), 0.25 * (1 + u) * (1 + w),
                   0.25 * (1 - u) * (1 + w)};
    double du[3], dw[3];
    for (int c = 0; c < 3; c++) {
      p->q[g][c] = 0;
      for (int k = 0; k < 4; k++) p->q[g][c] += N[k] * p->v[3 * k + c];
      du[c] = 0.25 * ((1 - w) * (p->v[3 + c] - p->v[c]) + (1 + w) * (p->v[6 + c] - p->v[9 + c]));
      dw[c] = 0.25 * ((1 - u) * (p->v[9 + c] - p->v[c]) + (1 + u) * (p->v[6 + c] - p->v[3 + c]));
    }
    double cr[3] = {du[1] * dw[2] - du[2] * dw[1], du[2] * dw[0] - du[0] * dw[2],
                    du[0] * dw[1] - du[1] * dw[0]};
    p->qw[g] = sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    wsum += p->qw[g];
  }
  /* Scale so the rule integrates 1 to the flat panel's area exactly. */
  for (int g = 0; g < 4; g++) p->qw[g] *= p->area / wsum;
}

/* A warped quadrilateral (its four vertices not in one plane, e.g. a sloped
 * panel whose coordinates a file kept to 6 or 7 digits) becomes the flat
 * panel the solver integrates over: its vertices projected onto the plane
 * through their mean normal to the vector area (which, like the area, is the
 * same for the warped and the flat panel), and the centroid of that flat
 * panel as collocation point. Without it the centroid of the warped panel
 * lies off the plane the Rankine integrals use (hd_bem_rankine_panel projects
 * too), by about the warp, and the panel's solid angle seen from its own
 * centroid is +-2 pi instead of its principal value 0: the diagonal of the
 * system is then 0 or 4 pi instead of 2 pi (issue 17: A11 of a tapered
 * cylinder 4 to 6 times too large). Panels flat to 1e-12 of their size are
 * left exactly as meshed. */
static void flatten_panel(bem_panel *q) {
  double c0[3] = {0, 0, 0}, size = 0, warp = 0;
  for (int k = 0; k < 4; k++)
    for (int c = 0; c < 3; c++) c0[c] += 0.25 * q->v[3 * k + c];
  double h[4];
  for (int k = 0; k < 4; k++) {
    double d[3] = {q->v[3 * k] - c0[0], q->v[3 * k + 1] - c0[1], q->v[3 * k + 2] - c0[2]};
    h[k] = d[0] * q->n[0] + d[1] * q->n[1] + d[2] * q->n[2];
    size = fmax(size, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    warp = fmax(warp, fabs(h[k]));
  }
  if (!(warp > 1e-12 * size)) return;
  for (int k = 0; k < 4; k++)
    for (int c = 0; c < 3; c++) {
      q->v[3 * k + c] -= h[k] * q->n[c];
      q->vimg[3 * k + c] = c == 2 ? -q->v[3 * k + c] : q->v[3 * k + c];
    }
  /* Centroid of the flat quadrilateral: its two triangles from vertex 0,
   * weighted by their areas signed along n. */
  double a = 0, cs[3] = {0, 0, 0};
  for (int t = 1; t <= 2; t++) {
    const double *p0 = q->v, *p1 = q->v + 3 * t, *p2 = q->v + 3 * t + 3;
    double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    double at = 0.5 * ((e1[1] * e2[2] - e1[2] * e2[1]) * q->n[0] + (e1[2] * e2[0] - e1[0] * e2[2]) * q->n[1] +
                       (e1[0] * e2[1] - e1[1] * e2[0]) * q->n[2]);
    a += at;
    for (int c = 0; c < 3; c++) cs[c] += at * (p0[c] + p1[c] + p2[c]) / 3.0;
  }
  if (a > 0)
    for (int c = 0; c < 3; c++) q->c[c] = cs[c] / a;
}

/* Fill panel q from mesh panel p (of body b; index = its number over all the
 * bodies' meshes); lid panels are snapped to z = 0 exactly. */
static int make_panel(const hd_mesh *m, int p, int lid, int b, int index, const char *pre,
                      bem_panel *q, char *err, size_t errlen) {
  int nv = hd_mesh_panel_nv(m, p);
  q->nv = nv;
  q->mesh_index = index;
  q->body = b;
  q->lid = lid;
  for (int k = 0; k < nv; k++) {
    int iv = m->v[4 * p + k];
    double z = lid ? 0.0 : m->z[iv];
    q->v[3 * k] = q->vimg[3 * k] = m->x[iv];
    q->v[3 * k + 1] = q->vimg[3 * k + 1] = m->y[iv];
    q->v[3 * k + 2] = z;
    q->vimg[3 * k + 2] = -z;
  }
  hd_mesh_panel_geometry(m, p, q->n, &q->area, q->c);
  if (nv == 4 && !lid) flatten_panel(q);
  if (lid) q->c[2] = 0.0;
  q->diam = 0;
  for (int k = 0; k < nv; k++) {
    double d = 0;
    for (int c = 0; c < 3; c++) d += (q->v[3 * k + c] - q->c[c]) * (q->v[3 * k + c] - q->c[c]);
    if (2 * sqrt(d) > q->diam) q->diam = 2 * sqrt(d);
  }
  if (!(q->area > 0))
    return fail(err, errlen, HD_EINVAL, "%spanel %d is degenerate (area %g m^2)", pre, p + 1,
                q->area);
  panel_gauss(q);
  return HD_OK;
}
/* Wetted panels first (body by body), then lid panels (when def->lid), from
 * any body's mesh. */
static int collect_panels(hd_bem_solver *s, const hd_mesh *const *mesh, int nbody, char *err,
                          size_t errlen) {
  int total = 0;
  for (int b = 0; b < nbody; b++) total += mesh[b]->npanel;
  s->P = malloc(sizeof *s->P * (total > 0 ? total : 1));
  if (!s->P) return HD_ENOMEM;
  char *kind = calloc(total > 0 ? total : 1, 1); /* 1 wetted, 2 lid */
  if (!kind) return HD_ENOMEM;
  int nw = 0, nl = 0;
  char pre[32] = "";
  for (int b = 0, off = 0; b < nbody; off += mesh[b++]->npanel) {
    const hd_mesh *m = mesh[b];
    int nwb = 0;
    if (nbody > 1) snprintf(pre, sizeof pre, "body %d: ", b + 1);
    for (int p = 0; p < m->npanel; p++) {
      int nv = hd_mesh_panel_nv(m, p);
      double zmin = INFINITY, zmax = -INFINITY;
      for (int k = 0; k < nv; k++) {
        double z = m->z[m->v[4 * p + k]];
        if (z < zmin) zmin = z;
        if (z > zmax) zmax = z;
      }
      double tol = 1e-9 * (1.0 + fabs(zmin));
      if (zmin >= -tol) { /* at or above the free surface */
        if (s->def.lid && zmax <= tol) {
          kind[off + p] = 2;
          nl++;
        }
        continue;
      }
      if (zmax > tol) {
        free(kind);
        return fail(err, errlen, HD_EINVAL,
                    "%spanel %d crosses the waterline (z from %g to %g m): the BEM mesh must have "
                    "a grid line at z = 0",
                    pre, p + 1, zmin, zmax);
      }
      kind[off + p] = 1;
      nwb++;
    }
    if (nwb == 0) {
      free(kind);
      return fail(err, errlen, HD_EINVAL, "%s%s has no panel below the waterline", pre,
                  nbody > 1 ? "the body's mesh" : "the mesh");
    }
    nw += nwb;
  }
  int iw = 0, il = nw, rc = HD_OK;
  for (int b = 0, off = 0; b < nbody && !rc; off += mesh[b++]->npanel) {
    if (nbody > 1) snprintf(pre, sizeof pre, "body %d: ", b + 1);
    for (int p = 0; p < mesh[b]->npanel && !rc; p++) {
      if (kind[off + p] == 1) rc = make_panel(mesh[b], p, 0, b, off + p, pre, &s->P[iw++], err, errlen);
      else if (kind[off + p] == 2) rc = make_panel(mesh[b], p, 1, b, off + p, pre, &s->P[il++], err, errlen);
    }
  }
  free(kind);
  s->nw = nw;
  s->nl = nl;
  s->np = nw + nl;
  return rc;
}

/* The cached Rankine matrices (see bem_solver.h). The kernels depend on
 * x - xi (1/r) or on R and z + zeta (1/r1), so grad_xi = -grad_x, resp.
 * diag(-1, -1, 1) grad_x; the dipole entry -grad_xi G . n is
 * g0 . n + (g1x nx + g1y ny - g1z nz) with g0, g1 the gradients in x. */
static void rankine_cache(hd_bem_solver *s) {
  int nr = s->nr, ng = s->ng;
  for (int i = 0; i < nr; i++) {
    const double *x = s->P[s->img[i * ng]].c;
    for (int j = 0; j < nr; j++) {
      double sv[4], dv[4];
      for (int r = 0; r < ng; r++) {
        const bem_panel *p = &s->P[s->img[j * ng + r]];
        double s0, g0[3], s1, g1[3];
        hd_bem_rankine_panel(p->v, p->nv, x, &s0, g0);
        if (p->lid) { /* in z = 0: the image is the panel itself; no dipole */
          sv[r] = 2.0 * s0;
          dv[r] = 0.0;
          continue;
        }
        hd_bem_rankine_panel(p->vimg, p->nv, x, &s1, g1);
        sv[r] = s0 + s1;
        dv[r] = g0[0] * p->n[0] + g0[1] * p->n[1] + g0[2] * p->n[2] + g1[0] * p->n[0] +
                g1[1] * p->n[1] - g1[2] * p->n[2];
      }
      /* Each distinct panel of the orbit once: a panel fixed by part of the
       * group appears nstab times in the sum. */
      double inv = 1.0 / bem_nstab(s, j);
      for (int ps = 0; ps < ng; ps++) {
        double a = 0, b = 0;
        for (int r = 0; r < ng; r++) {
          int chi = bem_chi(s->elem[ps], s->elem[r]);
          a += chi * sv[r];
          b += chi * dv[r];
        }
        size_t k = ((size_t)ps * nr + i) * nr + j;
        s->S[k] = a * inv;
        s->D[k] = b * inv;
      }
    }
  }
}

static int finite3(const double *v) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

int hd_bem_solver_create_bodies(const hd_mesh *const *mesh, int nbody, const hd_bem_def *def,
                                const double (*ref)[3], hd_bem_solver **out, char *err,
                                size_t errlen) {
  if (out) *out = NULL;
  if (!mesh || !def || !out || nbody < 1)
    return fail(err, errlen, HD_EINVAL, "NULL mesh, definition or output");
  for (int b = 0; b < nbody; b++)
    if (!mesh[b]) return fail(err, errlen, HD_EINVAL, "NULL mesh, definition or output");
  if (!(def->rho > 0) || !(def->g > 0) || !(def->near >= 0) ||
      isnan(def->ref[0] + def->ref[1] + def->ref[2]) || isinf(def->ref[0] + def->ref[1] + def->ref[2]))
    return fail(err, errlen, HD_EINVAL, "bad BEM definition (rho %g, g %g, near %g)", def->rho,
                def->g, def->near);
  if (!(def->depth >= 0))
    return fail(err, errlen, HD_EINVAL, "bad water depth %g m (0 or inf: infinite depth)", def->depth);
  for (int b = 0; ref && b < nbody; b++)
    if (!finite3(ref[b]))
      return fail(err, errlen, HD_EINVAL, "body %d: reference point is not finite", b + 1);
  hd_bem_solver *s = calloc(1, sizeof *s);
  if (!s) return HD_ENOMEM;
  s->def = *def;
  s->nbody = nbody;
  s->npanel_mesh = 0;
  for (int b = 0; b < nbody; b++) s->npanel_mesh += mesh[b]->npanel;
  /* The tabulated wave term (hd_bem_green_wave_fast, hydro/bem/green_table.c)
   * has the same signature: this is the one place to switch. */
  s->green = hd_bem_green_wave_fast;
  s->depth = def->depth > 0 ? def->depth : INFINITY;
  s->ref = malloc(sizeof *s->ref * nbody);
  int rc = s->ref ? HD_OK : HD_ENOMEM;
  for (int b = 0; !rc && b < nbody; b++)
    for (int c = 0; c < 3; c++) s->ref[b][c] = ref ? ref[b][c] : def->ref[c];
  if (!rc) rc = collect_panels(s, mesh, nbody, err, errlen);
  for (int p = 0; !rc && isfinite(s->depth) && p < s->nw; p++)
    for (int k = 0; k < s->P[p].nv; k++)
      if (!(s->P[p].v[3 * k + 2] > -s->depth)) {
        rc = fail(err, errlen, HD_EINVAL, "panel %d reaches the seabed (z = %g m, depth %g m)",
                  s->P[p].mesh_index + 1, s->P[p].v[3 * k + 2], s->depth);
        break;
      }
  if (!rc) {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    s->zmin = 0;
    for (int p = 0; p < s->np; p++)
      for (int k = 0; k < s->P[p].nv; k++) {
        const double *v = s->P[p].v + 3 * k;
        for (int c = 0; c < 2; c++) {
          lo[c] = fmin(lo[c], v[c]);
          hi[c] = fmax(hi[c], v[c]);
        }
        s->zmin = fmin(s->zmin, v[2]);
      }
    s->rmax = hypot(hi[0] - lo[0], hi[1] - lo[1]);
  }
  if (!rc) rc = bem_symmetry_setup(s, def->symmetry);
  if (!rc) {
    size_t nn = (size_t)s->ng * s->nr * s->nr;
    s->S = malloc(sizeof *s->S * nn);
    s->D = malloc(sizeof *s->D * nn);
    if (!s->S || !s->D) rc = HD_ENOMEM;
  }
  if (rc) {
    if (rc == HD_ENOMEM) fail(err, errlen, rc, "out of memory building the BEM solver");
    hd_bem_solver_free(s);
    return rc;
  }
  rankine_cache(s);
  *out = s;
  return HD_OK;
}

int hd_bem_solver_create(const hd_mesh *m, const hd_bem_def *def, hd_bem_solver **out, char *err,
                         size_t errlen) {
  return hd_bem_solver_create_bodies(&m, 1, def, NULL, out, err, errlen);
}

void hd_bem_solver_free(hd_bem_solver *s) {
  if (!s) return;
  free(s->P);
  free(s->ref);
  free(s->img);
  free(s->stab);
  free(s->S);
  free(s->D);
  free(s);
}

static size_t per_solve_bytes(const hd_bem_solver *s, int nhead, int nunk) {
  size_t nc = 6 * (size_t)s->nbody + (size_t)nhead, ng = s->ng, nw = s->nw;
  size_t b = ng * nunk * nunk * sizeof(double complex); /* system matrices */
  b += ng * nunk * nc * sizeof(double complex);         /* right-hand sides, solutions */
  b += ng * (size_t)s->nrw * nc * sizeof(double complex); /* projected normal velocities */
  b += 2 * nw * nc * sizeof(double complex);            /* normal velocities, potentials */
  b += nw * (nhead ? nhead : 1) * sizeof(double complex) + nw * 6 * sizeof(double);
  b += 3 * 36 * (size_t)s->nbody * s->nbody * sizeof(double complex); /* F and the 6N sums */
  b += nunk * sizeof(lapack_int);
  return b;
}

int hd_bem_solver_info(const hd_bem_solver *s, int nhead, hd_bem_info *out) {
  if (!s || !out || nhead < 0) return HD_EINVAL;
  out->npanel = s->nw;
  out->nlid = s->nl;
  out->symmetry = s->sym;
  out->nsystem = s->ng;
  out->nunknown = s->nr;
  out->nbody = s->nbody;
  out->bytes_shared = sizeof *s + sizeof *s->P * (size_t)s->np + sizeof *s->img * (size_t)s->nr * s->ng +
                      2 * sizeof(double) * (size_t)s->ng * s->nr * s->nr;
  out->bytes_per_solve = per_solve_bytes(s, nhead, s->nr);
  return HD_OK;
}

/* The wave part integrated over panel p seen from x: its value int Gw dS
 * (sw) and, when dw is given, the dipole term -int grad_xi Gw . n dS. With x
 * and p both on the lid (z = 0, Y = 0) the wave part is
 * -2K (ln R + K R) + smooth (from Y0 and H0 at small KR): on near panels that
 * part is subtracted at the Gauss points and integrated exactly
 * (hd_bem_lid_panel). */
void bem_wave_panel(const hd_bem_solver *s, double K, const double x[3], int xlid,
                    const bem_panel *p, const bem_depth_table *dt, double complex *sw,
                    double complex *dw) {
  double d2 = 0;
  for (int c = 0; c < 3; c++) d2 += (x[c] - p->c[c]) * (x[c] - p->c[c]);
  /* The centroid alone also misses the wave's phase across a panel of
   * K diam > BEM_PHASE_KD (error ~ (K diam)^2 / 24 per panel, of one sign). */
  int nq = d2 < s->def.near * s->def.near * p->diam * p->diam || K * p->diam > BEM_PHASE_KD ? p->nq : 1;
  int logsub = xlid && p->lid && nq > 1;
  double complex a = 0, b = 0;
  for (int q = 0; q < nq; q++) {
    const double *xq = nq == 1 ? p->c : p->q[q];
    double wq = nq == 1 ? p->area : p->qw[q];
    double complex gw, gg[3];
    if (dt) /* gg[2] becomes dGw/dzeta: Gw_h is not a function of z + zeta */
      bem_green_wave_depth_tab(dt, x, xq, &gw, dw ? gg : NULL, dw ? &gg[2] : NULL);
    else if (isfinite(s->depth))
      hd_bem_green_wave_depth_ex(K, s->depth, x, xq, &gw, dw ? gg : NULL, dw ? &gg[2] : NULL, 1);
    else s->green(K, x, xq, &gw, dw ? gg : NULL);
    if (logsub) {
      double R = hypot(x[0] - xq[0], x[1] - xq[1]);
      gw += 2.0 * K * (log(R) + K * R);
    }
    a += wq * gw;
    if (dw) b += wq * (gg[0] * p->n[0] + gg[1] * p->n[1] - gg[2] * p->n[2]);
  }
  if (logsub) {
    double il, ir;
    hd_bem_lid_panel(p->v, p->nv, x, &il, &ir);
    a -= 2.0 * K * (il + K * ir);
  }
  *sw = a;
  if (dw) *dw = b;
}

int bem_depth_table_for(const hd_bem_solver *s, double K, bem_depth_table *dt) {
  return bem_depth_table_build(dt, K, s->depth, s->rmax, s->zmin);
}

int bem_solve_timed(const hd_bem_solver *s, double omega, int nhead, const double *heading,
                    double *A, double *B, double complex *X, double complex *X_fk,
                    double complex *X_haskind, double complex *phi, bem_timing *tm, char *err,
                    size_t errlen) {
  double t_start = bem_now();
  if (tm) memset(tm, 0, sizeof *tm);
  if (!s) return fail(err, errlen, HD_EINVAL, "NULL solver");
  if (!(omega >= 0)) return fail(err, errlen, HD_EINVAL, "bad omega %g rad/s", omega);
  int want_x = nhead > 0 && (X || X_fk || X_haskind);
  if (nhead < 0 || (want_x && !heading))
    return fail(err, errlen, HD_EINVAL, "bad heading list (%d headings)", nhead);
  if (want_x && (!(omega > 0) || isinf(omega)))
    return fail(err, errlen, HD_EINVAL, "excitation needs a finite omega > 0 (got %g)", omega);
  if (isfinite(s->depth) && (!(omega > 0) || isinf(omega)))
    return fail(err, errlen, HD_EINVAL,
                "omega %g rad/s: the limits omega = 0 and infinity are not available in finite "
                "depth (%g m)", omega, s->depth);
  int nh = want_x ? nhead : 0;
  for (int h = 0; h < nh; h++)
    if (!isfinite(heading[h])) return fail(err, errlen, HD_EINVAL, "heading %d is not finite", h + 1);
  const hd_bem_def *def = &s->def;
  int inf = isinf(omega);
  double K = inf ? 0.0 : omega * omega / def->g;
  double k0 = hd_bem_wavenumber(K, s->depth); /* K in deep water */
  int ng = s->ng, nr = s->nr, nw = s->nw;
  /* At infinite frequency G vanishes on z = 0, so lid sources do nothing
   * (and no irregular frequency exists): the lid is left out. */
  int nu = inf ? s->nrw : nr;
  int n6 = 6 * s->nbody; /* DOFs: the radiation right-hand sides */
  int nrw = s->nrw, nc = n6 + nh;
  size_t nn = (size_t)nu * nu;
  double complex *M = malloc(sizeof *M * nn * ng);
  double complex *rhs = calloc((size_t)ng * nu * nc, sizeof *rhs);
  double complex *qs = malloc(sizeof *qs * (size_t)ng * nrw * nc);
  double complex *q = malloc(sizeof *q * (size_t)nw * nc);
  double complex *sol = malloc(sizeof *sol * (size_t)nw * nc);
  double complex *phiI = malloc(sizeof *phiI * (size_t)nw * (nh ? nh : 1));
  double *nrm = malloc(sizeof *nrm * (size_t)nw * 6);
  lapack_int *piv = malloc(sizeof *piv * nu);
  /* F (n6 x n6), then the excitation sums xd, xf, xh (n6 each). */
  double complex *F = calloc((size_t)n6 * n6 + 3 * (size_t)n6, sizeof *F);
  int rc = HD_OK;
  bem_depth_table dtab, *dt = NULL;
  if (!M || !rhs || !qs || !q || !sol || !phiI || !nrm || !piv || !F) {
    rc = fail(err, errlen, HD_ENOMEM, "out of memory for the BEM system (%d unknowns)", nu);
    goto done;
  }
  /* Normal velocities: the six radiation problems of each body (n_k on its
   * own panels, 0 on the other bodies'), then one diffraction
   * problem per heading (the incident wave of unit amplitude travelling to
   * heading b, e^{-i w t}: phi_I = -i g / w e^{K z} e^{i K (x cos b + y sin b)},
   * whose normal velocity the diffraction potential cancels). */
  for (int i = 0; i < nw; i++) {
    const bem_panel *p = &s->P[i];
    const double *ref = s->ref[p->body];
    double r[3] = {p->c[0] - ref[0], p->c[1] - ref[1], p->c[2] - ref[2]};
    double *g = nrm + 6 * i;
    for (int c = 0; c < 3; c++) g[c] = p->n[c];
    g[3] = r[1] * p->n[2] - r[2] * p->n[1];
    g[4] = r[2] * p->n[0] - r[0] * p->n[2];
    g[5] = r[0] * p->n[1] - r[1] * p->n[0];
    for (int k = 0; k < n6; k++) q[(size_t)nc * i + k] = 0;
    for (int k = 0; k < 6; k++) q[(size_t)nc * i + 6 * p->body + k] = g[k];
    /* The incident wave over the panel: its mean over the Gauss points
     * where K diam > 0.2 (as the wave term: the phase across the panel), the
     * centroid's value below (where the two agree to (K diam)^2 / 24). */
    int ng_i = K * p->diam > BEM_PHASE_KD ? p->nq : 1;
    for (int h = 0; h < nh; h++) {
      double cb = cos(heading[h]), sb = sin(heading[h]);
      double complex pI = 0, dn = 0;
      for (int g = 0; g < ng_i; g++) {
        const double *c = ng_i == 1 ? p->c : p->q[g];
        double wg = ng_i == 1 ? 1.0 : p->qw[g] / p->area;
        if (isfinite(s->depth)) { /* cosh k0(z + h) / cosh k0 h, k0 tanh k0 h = K */
          double h = s->depth, z = c[2], e = exp(-2.0 * k0 * (z + h)), d = 1.0 + exp(-2.0 * k0 * h);
          double complex ph = -I * def->g / omega * cexp(I * k0 * (c[0] * cb + c[1] * sb));
          double ez = exp(k0 * z) / d;
          pI += wg * ph * ez * (1.0 + e);
          dn += wg * k0 * ph * ez * ((1.0 - e) * p->n[2] + (1.0 + e) * I * (p->n[0] * cb + p->n[1] * sb));
        } else {
          double complex pg = -I * def->g / omega * cexp(K * c[2] + I * K * (c[0] * cb + c[1] * sb));
          pI += wg * pg;
          dn += wg * pg * K * (p->n[2] + I * (p->n[0] * cb + p->n[1] * sb));
        }
      }
      phiI[(size_t)nh * i + h] = pI;
      q[(size_t)nc * i + n6 + h] = -dn;
    }
  }
  /* Parity parts of the normal velocities on the wetted representatives. */
  for (int ps = 0; ps < ng; ps++)
    for (int j = 0; j < nrw; j++)
      for (int k = 0; k < nc; k++) {
        double complex a = 0;
        for (int r = 0; r < ng; r++)
          a += bem_chi(s->elem[ps], s->elem[r]) * q[(size_t)nc * s->img[j * ng + r] + k];
        qs[((size_t)ps * nrw + j) * nc + k] = a / ng;
      }
  double t_wave = 0, t_rank = 0;
  /* Finite depth: the seabed's smooth part of G tabulated for this K over
   * the panels' range (green_finite_table.c), read-only in the loop. */
  if (isfinite(s->depth) && K > 0 && s->depth * K <= 1e3 && !s->depth_direct) {
    double t0 = tm ? bem_now() : 0;
    if (bem_depth_table_for(s, K, &dtab)) {
      rc = fail(err, errlen, HD_ENOMEM, "out of memory for the finite-depth table");
      goto done;
    }
    dt = &dtab;
    if (tm) t_wave += bem_now() - t0;
  }
  for (int i = 0; i < nu; i++) {
    const double *x = s->P[s->img[i * ng]].c;
    int xlid = i >= nrw;
    for (int j = 0; j < nu; j++) {
      int wet = j < nrw;
      double inv = 1.0 / bem_nstab(s, j);
      double complex ws[4] = {0}, wd[4] = {0};
      if (K > 0) {
        double t0 = tm ? bem_now() : 0;
        for (int r = 0; r < ng; r++) {
          double complex sw, dw = 0;
          bem_wave_panel(s, K, x, xlid, &s->P[s->img[j * ng + r]], dt, &sw, wet ? &dw : NULL);
          for (int ps = 0; ps < ng; ps++) {
            int chi = bem_chi(s->elem[ps], s->elem[r]);
            ws[ps] += chi * sw;
            wd[ps] += chi * dw;
          }
        }
        if (tm) t_wave += bem_now() - t0;
      } else if (inf) {
        /* phi = 0 on z = 0: the odd image, G = 1/r - 1/r1 = (1/r + 1/r1) - 2/r1. */
        double t0 = tm ? bem_now() : 0;
        for (int r = 0; r < ng; r++) {
          const bem_panel *p = &s->P[s->img[j * ng + r]];
          double s1, g1[3];
          hd_bem_rankine_panel(p->vimg, p->nv, x, &s1, g1);
          double d1 = g1[0] * p->n[0] + g1[1] * p->n[1] - g1[2] * p->n[2];
          for (int ps = 0; ps < ng; ps++) {
            int chi = bem_chi(s->elem[ps], s->elem[r]);
            ws[ps] -= 2.0 * chi * s1;
            wd[ps] -= 2.0 * chi * d1;
          }
        }
        if (tm) t_rank += bem_now() - t0;
      }
      for (int ps = 0; ps < ng; ps++) {
        size_t ck = ((size_t)ps * nr + i) * nr + j;
        double complex *Mij = &M[nn * ps + (size_t)i * nu + j];
        ws[ps] *= inv;
        wd[ps] *= inv;
        if (!wet) { /* lid dipole mu: the source K mu plus the free term 2 pi mu */
          *Mij = K * (s->S[ck] + ws[ps]) + (i == j ? 2.0 * M_PI : 0.0);
          continue;
        }
        *Mij = s->D[ck] + wd[ps] + (i == j ? 2.0 * M_PI : 0.0);
        double complex st = s->S[ck] + ws[ps];
        const double complex *qj = qs + ((size_t)ps * nrw + j) * nc;
        double complex *ri = rhs + ((size_t)ps * nu + i) * nc;
        for (int k = 0; k < nc; k++) ri[k] -= st * qj[k];
      }
    }
  }
  /* A representative fixed by a reflection odd in parity ps (a panel across
   * the plane) has no part in it: its row becomes phi_s = 0 (its column is
   * 0 already, the images cancelling). */
  for (int ps = 0; ps < ng; ps++)
    for (int i = 0; i < nu; i++)
      if (!bem_alive(s, ps, i)) {
        double complex *row = M + nn * ps + (size_t)i * nu;
        for (int j = 0; j < nu; j++) row[j] = i == j;
        for (int k = 0; k < nc; k++) rhs[((size_t)ps * nu + i) * nc + k] = 0;
      }
  double t_lu = bem_now();
  for (int ps = 0; ps < ng; ps++)
    if (LAPACKE_zgesv(LAPACK_ROW_MAJOR, nu, nc, M + nn * ps, nu, piv, rhs + (size_t)ps * nu * nc,
                      nc) != 0) {
      rc = fail(err, errlen, HD_ENUMERIC, "the BEM system is singular at omega %g rad/s", omega);
      goto done;
    }
  t_lu = bem_now() - t_lu;
  /* Whole-body potentials from the parity parts: phi(r P) = sum_s chi(s, r) phi_s(P). */
  for (int j = 0; j < nrw; j++)
    for (int r = 0; r < ng; r++) {
      double complex *dst = sol + (size_t)nc * s->img[j * ng + r];
      for (int k = 0; k < nc; k++) {
        double complex a = 0;
        for (int ps = 0; ps < ng; ps++)
          a += bem_chi(s->elem[ps], s->elem[r]) * rhs[((size_t)ps * nu + j) * nc + k];
        dst[k] = a;
      }
    }
  /* F_ij = int phi_j n_i dS, phi constant on each panel; n_i is 0 on the
   * panels of the bodies other than DOF i's. */
  for (int p = 0; p < nw; p++) {
    double complex *Fb = F + (size_t)n6 * 6 * s->P[p].body;
    for (int a = 0; a < 6; a++)
      for (int b = 0; b < n6; b++)
        Fb[n6 * a + b] += sol[(size_t)nc * p + b] * nrm[6 * p + a] * s->P[p].area;
  }
  if (phi) {
    for (size_t k = 0; k < (size_t)s->npanel_mesh * n6; k++) phi[k] = 0;
    for (int p = 0; p < nw; p++)
      for (int k = 0; k < n6; k++) phi[n6 * (size_t)s->P[p].mesh_index + k] = sol[(size_t)nc * p + k];
  }
  /* Excitation X_i = -i w rho int (phi_I + phi_D) n_i dS directly, and by
   * Haskind's relation -i w rho int (phi_I n_i - phi_i dphi_I/dn) dS from the
   * radiation potentials alone; conjugated to the database's e^{i w t}. */
  /* With several bodies, DOF k's Haskind integral of phi_k dphi_I/dn runs
   * over every body (phi_k lives on all of them), its n_k over its own. */
  double complex *xd = F + (size_t)n6 * n6, *xf = xd + n6, *xh = xf + n6;
  for (int h = 0; h < nh; h++) {
    for (int k = 0; k < 3 * n6; k++) xd[k] = 0;
    for (int p = 0; p < nw; p++) {
      double complex pI = phiI[(size_t)nh * p + h], pD = sol[(size_t)nc * p + n6 + h];
      double complex dnI = -q[(size_t)nc * p + n6 + h];
      int b0 = 6 * s->P[p].body;
      for (int k = 0; k < n6; k++) {
        double nk = k >= b0 && k < b0 + 6 ? nrm[6 * p + k - b0] * s->P[p].area : 0.0;
        xf[k] += pI * nk;
        xd[k] += (pI + pD) * nk;
        xh[k] += pI * nk - sol[(size_t)nc * p + k] * dnI * s->P[p].area;
      }
    }
    double complex c = -I * omega * def->rho;
    for (int k = 0; k < n6; k++) {
      if (X) X[(size_t)n6 * h + k] = conj(c * xd[k]);
      if (X_fk) X_fk[(size_t)n6 * h + k] = conj(c * xf[k]);
      if (X_haskind) X_haskind[(size_t)n6 * h + k] = conj(c * xh[k]);
    }
  }
  for (int k = 0; k < n6 * n6; k++) {
    if (A) A[k] = -def->rho * creal(F[k]);
    if (B) B[k] = (K > 0) ? -def->rho * omega * cimag(F[k]) : 0.0;
  }
  if (tm) {
    tm->wave = t_wave;
    tm->rankine = t_rank;
    tm->lu = t_lu;
  }
done:
  if (dt) bem_depth_table_free(dt);
  free(M);
  free(rhs);
  free(qs);
  free(q);
  free(sol);
  free(phiI);
  free(nrm);
  free(piv);
  free(F);
  if (tm) tm->total = bem_now() - t_start;
  return rc;
}

int hd_bem_solver_solve(const hd_bem_solver *s, double omega, int nhead, const double *heading,
                        double A[36], double B[36], double complex *X, double complex *X_fk,
                        double complex *X_haskind, double complex *phi, char *err,
                        size_t errlen) {
  if (s && s->nbody != 1)
    return fail(err, errlen, HD_EINVAL,
                "the solver has %d bodies: use hd_bem_solver_solve_bodies (6N x 6N outputs)",
                s->nbody);
  return bem_solve_timed(s, omega, nhead, heading, A, B, X, X_fk, X_haskind, phi, NULL, err,
                         errlen);
}

int hd_bem_solver_solve_bodies(const hd_bem_solver *s, double omega, int nhead,
                               const double *heading, double *A, double *B, double complex *X,
                               double complex *X_fk, double complex *X_haskind,
                               double complex *phi, char *err, size_t errlen) {
  return bem_solve_timed(s, omega, nhead, heading, A, B, X, X_fk, X_haskind, phi, NULL, err,
                         errlen);
}

int hd_bem_solver_nbody(const hd_bem_solver *s) { return s ? s->nbody : 0; }
