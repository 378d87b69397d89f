/* Modes of a linear model (hd_linear_modes): the eigenvalues of A (LAPACK
 * dgeev) with their frequency, damping ratio, how much of the mode is the
 * bodies' motion and which of their DOFs take part most, both from the
 * participation factors (Perez-Arriaga, Verghese & Schweppe 1982, IEEE
 * Trans. PAS-101(9)), which do not depend on the states' units. */
#include <hydrode/hd_error.h>
#include <hydrode/hd_linear.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"

/* The body DOF of each state: its displacement state's index (a rigid
 * body's <b>.x .y .z .rx .ry .rz, a spin angle) for the displacement and
 * its velocity (<b>.vx ... .wz, the spin rate; a spin rate without its
 * angle is its own DOF), -1 for the force modules' states. */
static int ends_with(const char *name, const char *end) {
  size_t n = strlen(name), e = strlen(end);
  return n > e && strcmp(name + n - e, end) == 0 && strncmp(name, "Rad.", 4) != 0;
}

static void dof_map(const hd_linear *l, int *dof_of) {
  static const char *const pos[] = {".x", ".y", ".z", ".rx", ".ry", ".rz", ".spin_angle"};
  static const char *const vel[] = {".vx", ".vy", ".vz", ".wx", ".wy", ".wz", ".spin_rate"};
  for (int i = 0; i < l->nx; i++) {
    dof_of[i] = -1;
    for (int k = 0; k < 7 && dof_of[i] < 0; k++) {
      if (ends_with(l->x_name[i], pos[k])) dof_of[i] = i;
      if (!ends_with(l->x_name[i], vel[k])) continue;
      char partner[HD_NAME_MAX];
      snprintf(partner, sizeof partner, "%.*s%s", (int)(strlen(l->x_name[i]) - strlen(vel[k])), l->x_name[i], pos[k]);
      dof_of[i] = i;
      for (int r = 0; r < l->nx; r++)
        if (strcmp(l->x_name[r], partner) == 0) dof_of[i] = r;
    }
  }
}

static int by_freq(const void *a, const void *b) {
  const hd_mode *x = a, *y = b;
  return (x->freq > y->freq) - (x->freq < y->freq);
}

int hd_linear_modes(const hd_linear *l, hd_mode **out, int *nout) {
  if (!l || !out || !nout) return HD_EINVAL;
  int n = l->nx;
  *out = NULL;
  *nout = 0;
  double *a = malloc(sizeof(double) * (size_t)n * n + 1), *wr = malloc(sizeof(double) * (size_t)n + 1);
  double *wi = malloc(sizeof(double) * (size_t)n + 1), *vr = malloc(sizeof(double) * (size_t)n * n + 1);
  double *vl = malloc(sizeof(double) * (size_t)n * n + 1), *part = malloc(sizeof(double) * (size_t)n + 1);
  int *dof_of = malloc(sizeof(int) * (size_t)n + 1);
  hd_mode *m = calloc((size_t)n + 1, sizeof *m);
  if (!a || !wr || !wi || !vr || !vl || !part || !dof_of || !m) {
    free(a), free(wr), free(wi), free(vr), free(vl), free(part), free(dof_of), free(m);
    return HD_ENOMEM;
  }
  dof_map(l, dof_of);
  memcpy(a, l->A, sizeof(double) * (size_t)n * n);
  lapack_int info = n > 0 ? LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'V', 'V', n, a, n, wr, wi, vl, n, vr, n) : 0;
  if (info != 0) {
    free(a), free(wr), free(wi), free(vr), free(vl), free(part), free(dof_of), free(m);
    return HD_ENUMERIC;
  }
  int k = 0;
  for (int j = 0; j < n; j++) {
    if (wi[j] < 0) continue; /* the conjugate of the previous one */
    hd_mode *md = &m[k++];
    md->re = wr[j];
    md->im = wi[j];
    double mag = hypot(wr[j], wi[j]);
    md->freq = mag / (2 * HD_PI);
    md->period = wi[j] > 0 ? 2 * HD_PI / wi[j] : INFINITY;
    md->zeta = mag > 0 ? -wr[j] / mag : 1.0;
    /* Participation of state i: |conj(u_i) v_i| with u the left eigenvector
     * (u^H A = lambda u^H), which does not depend on the states' units; a
     * body DOF's is that of its displacement and its velocity together. */
    for (int i = 0; i < n; i++) {
      double vre = vr[(size_t)i * n + j], vim = wi[j] > 0 ? vr[(size_t)i * n + j + 1] : 0.0;
      double ure = vl[(size_t)i * n + j], uim = wi[j] > 0 ? vl[(size_t)i * n + j + 1] : 0.0;
      part[i] = hypot(ure * vre + uim * vim, ure * vim - uim * vre);
    }
    double all = 0, body = 0, share[3] = {0, 0, 0};
    int dof[3] = {-1, -1, -1};
    for (int i = 0; i < n; i++) {
      all += part[i];
      if (dof_of[i] < 0) continue;
      body += part[i];
      if (dof_of[i] != i) continue; /* counted with its displacement */
      double v = part[i];
      for (int r = 0; r < n; r++)
        if (r != i && dof_of[r] == i) v += part[r];
      for (int q = 0; q < 3; q++)
        if (dof[q] < 0 || v > share[q]) {
          for (int r = 2; r > q; r--) dof[r] = dof[r - 1], share[r] = share[r - 1];
          dof[q] = i, share[q] = v;
          break;
        }
    }
    for (int q = 0; q < 3; q++) {
      md->dof[q] = body > 0 && dof[q] >= 0 && share[q] > 0 ? dof[q] : -1;
      md->share[q] = body > 0 ? share[q] / body : 0;
    }
    md->body_share = all > 0 ? body / all : 0;
  }
  qsort(m, (size_t)k, sizeof *m, by_freq);
  free(a), free(wr), free(wi), free(vr), free(vl), free(part), free(dof_of);
  *out = m;
  *nout = k;
  return HD_OK;
}
