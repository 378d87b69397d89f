/* Hulls of revolution from a profile (hd_mesh.h): spars, columns, buoys,
 * heave plates. Every vertex is computed from (r, z, angle) by the same
 * formula, so mirrored vertices are mirrored to rounding and the BEM finds
 * the symmetry planes. */
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hydro/mesh_internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int hd_revolution_parse(const char *text, hd_revolution_def *d, char *err, size_t errlen) {
  if (!text || !d) {
    hd_mesh_msg(err, errlen, "NULL profile");
    return HD_EINVAL;
  }
  memset(d, 0, sizeof *d);
  d->panel_size = 1;
  d->grading = 0.1;
  const char *s = text;
  while (*s) {
    if (d->npoint == HD_REVOLUTION_MAX_POINTS) {
      hd_mesh_msg(err, errlen, "profile '%s': more than %d points", text, HD_REVOLUTION_MAX_POINTS);
      return HD_EINVAL;
    }
    char *e;
    double r = strtod(s, &e);
    if (e == s || *e != ',') goto bad;
    s = e + 1;
    double z = strtod(s, &e);
    if (e == s || (*e != '/' && *e != '\0') || !isfinite(r) || !isfinite(z)) goto bad;
    d->r[d->npoint] = r;
    d->z[d->npoint] = z;
    d->npoint++;
    s = *e ? e + 1 : e;
    if (*e == '/' && !*s) goto bad;
  }
  if (d->npoint < 2) goto bad;
  return 0;
bad:
  hd_mesh_msg(err, errlen, "profile '%s' is not R,Z/R,Z/... (m, at least two points, top down)", text);
  return HD_EINVAL;
}

/* The whole meridian as segments: the profile with the waterline crossings
 * inserted and the closing discs as segments from and to the axis (at most
 * 2 npoint + 2 points); returns their count or -1 with a message. rows[k] is the
 * row count asked for segment k (0: from the panel size). */
static int meridian(const hd_revolution_def *d, double *pr, double *pz, int *rows, char *err,
                    size_t errlen) {
  if (!d || d->npoint < 2 || d->npoint > HD_REVOLUTION_MAX_POINTS || !(d->panel_size > 0) ||
      d->nsector < 0 || !(d->grading > 0 && d->grading <= 1) || !isfinite(d->center[0]) ||
      !isfinite(d->center[1])) {
    hd_mesh_msg(err, errlen,
                "bad body of revolution (%d profile points, panel size %g m, %d sectors, grading %g)",
                d ? d->npoint : 0, d ? d->panel_size : 0, d ? d->nsector : 0, d ? d->grading : 0);
    return -1;
  }
  double scale = 0;
  for (int k = 0; k < d->npoint; k++) {
    if (!(d->r[k] >= 0) || !isfinite(d->r[k]) || !isfinite(d->z[k]) || d->rows[k] < 0) {
      hd_mesh_msg(err, errlen, "profile point %d: radius %g m, z %g m, %d rows (radius >= 0, finite)",
                  k + 1, d->r[k], d->z[k], d->rows[k]);
      return -1;
    }
    scale = fmax(scale, fmax(d->r[k], fabs(d->z[k])));
  }
  /* Radii within rounding of the axis are on it (a sphere's poles given as
   * sin(pi) = 1e-16). */
  double r0first = d->r[0] > 1e-12 * scale ? d->r[0] : 0;
  double r0last = d->r[d->npoint - 1] > 1e-12 * scale ? d->r[d->npoint - 1] : 0;
  int m = 0;
  /* A profile that starts at the waterline stays open there (a wetted
   * surface); one that starts above or below it is closed on top. */
  if (r0first > 0 && d->z[0] != 0.0) {
    pr[m] = 0;
    pz[m] = d->z[0];
    rows[m++] = 0;
  }
  for (int k = 0; k < d->npoint; k++) {
    pr[m] = k == 0 ? r0first : k + 1 == d->npoint ? r0last : d->r[k];
    pz[m] = d->z[k];
    rows[m++] = d->rows[k];
    if (k + 1 == d->npoint) break;
    double r0 = d->r[k], z0 = d->z[k], r1 = d->r[k + 1], z1 = d->z[k + 1];
    if (z1 > z0 || !(hypot(r1 - r0, z1 - z0) > 1e-9 * scale)) {
      hd_mesh_msg(err, errlen, "profile segment %d (%g,%g to %g,%g m) %s", k + 1, r0, z0, r1, z1,
                  z1 > z0 ? "goes up: the profile runs from the top down" : "has zero length");
      return -1;
    }
    if (z0 > 0 && z1 < 0) { /* split at the waterline, both parts from the panel size */
      rows[m - 1] = 0;
      pr[m] = r0 + (r1 - r0) * z0 / (z0 - z1);
      pz[m] = 0.0;
      rows[m++] = 0;
    }
  }
  if (r0last > 0) {
    pr[m] = 0;
    pz[m] = d->z[d->npoint - 1];
    rows[m++] = 0;
  }
  return m;
}

/* Is meridian point k a sharp corner (a turn of more than 30 degrees between
 * its two segments)? The flow is singular there (the velocity like
 * distance^-1/3 at a right-angled keel edge) and constant panels converge
 * only at first order with uniform rows (measured: docs/theory/bem.md). */
static int sharp(const double *pr, const double *pz, int m, int k) {
  if (k <= 0 || k >= m - 1 || pr[k] == 0) return 0;
  double ax = pr[k] - pr[k - 1], az = pz[k] - pz[k - 1], bx = pr[k + 1] - pr[k], bz = pz[k + 1] - pz[k];
  double c = (ax * bx + az * bz) / (hypot(ax, az) * hypot(bx, bz));
  return c < cos(M_PI / 6);
}

#define HD_REV_GROWTH 1.25 /* row-to-row growth away from a sharp corner */

/* The rows of the meridian: nodes (R[k], Z[k]). Returns the count or -1. */
static int meridian_nodes(const hd_revolution_def *d, const double *pr, const double *pz,
                          const int *rows, int m, double *R, double *Z, int cap, char *err,
                          size_t errlen) {
  double h = d->panel_size, h0 = d->grading * h;
  int n = 0;
  for (int k = 0; k + 1 < m; k++) {
    double L = hypot(pr[k + 1] - pr[k], pz[k + 1] - pz[k]);
    /* Graded too: the wetted side of the waterline, where the waves' fields
     * vary like e^{Kz} (e-folding 1/K, 1.1 m at 3 rad/s): a deep spar's
     * damping and excitation there converged at 4 to 5 % per refinement with
     * uniform 1 m rows (docs/theory/bem.md). */
    int wa = pz[k] == 0 && pr[k] > 0 && pz[k + 1] < 0, wb = pz[k + 1] == 0 && pr[k + 1] > 0 && pz[k] < 0;
    int ga = h0 < h && (sharp(pr, pz, m, k) || wa), gb = h0 < h && (sharp(pr, pz, m, k + 1) || wb);
    /* Node positions s_j in [0, L], graded: equal steps of the measure
     * mu(s) = int ds / size(s) with size(s) = min(h, h0 + c s), s from the
     * sharp end, c = ln(HD_REV_GROWTH): a unit of mu then grows the rows by
     * HD_REV_GROWTH, the first about 1.12 h0 (closed forms below). */
    double c = log(HD_REV_GROWTH), dcap = (h - h0) / c;
    double la = ga ? (gb ? fmin(dcap, 0.5 * L) : fmin(dcap, L)) : 0;
    double lb = gb ? (ga ? fmin(dcap, 0.5 * L) : fmin(dcap, L)) : 0;
    double ma = ga ? log((h0 + c * la) / h0) / c : 0, mb = gb ? log((h0 + c * lb) / h0) / c : 0;
    double mmid = fmax(0, L - la - lb) / h, mu = ma + mmid + mb;
    int parts = rows[k] > 0 ? rows[k] : (int)ceil(mu - 1e-9);
    if (parts < 1) parts = 1;
    for (int j = k == 0 ? 0 : 1; j <= parts; j++) {
      if (n >= cap) {
        hd_mesh_msg(err, errlen, "body of revolution: more than %d rows (panel size %g m)", cap, h);
        return -1;
      }
      double t = (double)j / parts, s;
      if (rows[k] > 0 || (!ga && !gb)) {
        s = t * L;
      } else {
        double q = t * mu; /* invert the measure */
        if (q <= ma) s = (h0 * exp(c * q) - h0) / c;
        else if (q <= ma + mmid) s = la + (q - ma) * h;
        else s = L - (h0 * exp(c * (mu - q)) - h0) / c;
      }
      /* The segment's end points exactly, so that z = 0 stays 0. */
      R[n] = j == parts ? pr[k + 1] : pr[k] + (pr[k + 1] - pr[k]) * s / L;
      Z[n] = j == parts ? pz[k + 1] : pz[k] + (pz[k + 1] - pz[k]) * s / L;
      n++;
    }
  }
  return n;
}

static int sectors(const hd_revolution_def *d, const double *R, int n) {
  if (d->nsector > 0) return d->nsector;
  double rmax = 0;
  for (int k = 0; k < n; k++) rmax = fmax(rmax, R[k]);
  int ns = 4 * (int)ceil(2 * M_PI * rmax / d->panel_size / 4 - 1e-9);
  return ns < 8 ? 8 : ns;
}

/* Append the panel strip between rings (ra, za) and (rb, zb), vertices
 * counter-clockwise seen from outside when the profile runs from a to b
 * downwards or outwards (the caller orders a, b so). */
static void strip(double ra, double za, double rb, double zb, int ns, const double c[2], double *xyz,
                  int *nv, int *np) {
  for (int j = 0; j < ns; j++) {
    double f0 = 2 * M_PI * j / ns, f1 = 2 * M_PI * (j + 1) / ns;
    double ca = cos(f0), sa = sin(f0), cb = cos(f1), sb = sin(f1);
    double pts[4][3] = {{c[0] + ra * ca, c[1] + ra * sa, za},
                        {c[0] + rb * ca, c[1] + rb * sa, zb},
                        {c[0] + rb * cb, c[1] + rb * sb, zb},
                        {c[0] + ra * cb, c[1] + ra * sb, za}};
    double *q = xyz + 12 * (size_t)*np;
    for (int k = 0; k < 4; k++)
      for (int e = 0; e < 3; e++) q[3 * k + e] = pts[k][e];
    nv[(*np)++] = 4; /* a ring at r = 0 makes it a triangle (welded) */
  }
}

/* Build the mesh from the strips; lid: only the disc at z = 0. */
static hd_mesh *revolve(const hd_revolution_def *d, int lid, char *err, size_t errlen) {
  int cap = 100000;
  double *R = malloc(sizeof *R * cap), *Z = malloc(sizeof *Z * cap);
  double pr[2 * HD_REVOLUTION_MAX_POINTS + 2], pz[2 * HD_REVOLUTION_MAX_POINTS + 2];
  int rows[2 * HD_REVOLUTION_MAX_POINTS + 2];
  hd_mesh *m = NULL;
  double *xyz = NULL;
  int *nv = NULL;
  if (!R || !Z) {
    hd_mesh_msg(err, errlen, "out of memory");
    goto done;
  }
  int mp = meridian(d, pr, pz, rows, err, errlen);
  if (mp < 0) goto done;
  int n = meridian_nodes(d, pr, pz, rows, mp, R, Z, cap, err, errlen);
  if (n < 0) goto done;
  if (n < 2) {
    hd_mesh_msg(err, errlen, "body of revolution: no rows");
    goto done;
  }
  int ns = sectors(d, R, n);
  double h = d->panel_size;
  if (lid) {
    double rwl = -1;
    for (int k = 0; k < n; k++)
      if (Z[k] == 0.0 && R[k] > 0) rwl = R[k];
    if (!(rwl > 0)) {
      hd_mesh_msg(err, errlen, "the body of revolution has no waterplane (no profile point at z = 0 "
                               "with r > 0): no lid");
      goto done;
    }
    /* Uniform rings from the axis to the waterline (normal up): the lid
     * carries no singularity to resolve. */
    double wl_rows = ceil(rwl / h - 1e-9);
    if (wl_rows >= cap) {
      hd_mesh_msg(err, errlen, "body of revolution: more than %d lid rings (panel size %g m)", cap, h);
      goto done;
    }
    int wl = wl_rows < 1 ? 1 : (int)wl_rows;
    n = 0;
    for (int i = 0; i <= wl; i++, n++) {
      R[n] = i == wl ? rwl : rwl * i / wl;
      Z[n] = 0.0;
    }
  }
  size_t cells = (size_t)(n > 1 ? n - 1 : 1) * (size_t)(ns > 0 ? ns : 1);
  xyz = malloc(sizeof *xyz * 12 * cells);
  nv = malloc(sizeof *nv * cells);
  if (!xyz || !nv) {
    hd_mesh_msg(err, errlen, "out of memory");
    goto done;
  }
  int np = 0;
  for (int k = 0; k + 1 < n; k++) strip(R[k], Z[k], R[k + 1], Z[k + 1], ns, d->center, xyz, nv, &np);
  /* Weld to a millionth of the smallest row so that the ring at the axis
   * collapses and neighbouring strips share their vertices. */
  double rmin_row = h;
  for (int k = 0; k + 1 < n; k++) rmin_row = fmin(rmin_row, hypot(R[k + 1] - R[k], Z[k + 1] - Z[k]));
  m = hd_mesh_from_panels(np, xyz, nv, 1e-6 * rmin_row, 0, err, errlen);
done:
  free(R);
  free(Z);
  free(xyz);
  free(nv);
  return m;
}

hd_mesh *hd_revolution_mesh(const hd_revolution_def *d, char *err, size_t errlen) {
  return revolve(d, 0, err, errlen);
}

hd_mesh *hd_revolution_lid(const hd_revolution_def *d, char *err, size_t errlen) {
  return revolve(d, 1, err, errlen);
}
