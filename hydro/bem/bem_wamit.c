/* WAMIT .1 / .3 writer for the BEM solver's results (hd_bem.h). */
#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>

#include <complex.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int open_fail(const char *path, char *err, size_t errlen) {
  if (err && errlen) snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
  return HD_EIO;
}

/* Couplings that vanish by the hull's symmetry come out of the solver as
 * round-off (1e-14 of the diagonal), whose digits and phases are noise that
 * changes with the BLAS kernel; they are written as exact zeros. A value is
 * round-off when it is below 1e-10 of its scale: sqrt(|M_ii M_jj|) for a
 * matrix entry; for the real and imaginary parts of an excitation, the
 * largest |X| at that frequency over the headings and the DOFs of its kind
 * (forces 1-3, moments 4-6). */
#define ROUNDOFF 1e-10

static double matrix_entry(const double *M, int n, int i, int j) {
  double v = M[n * i + j];
  return fabs(v) <= ROUNDOFF * sqrt(fabs(M[(n + 1) * i] * M[(n + 1) * j])) ? 0.0 : v;
}

/* ROOT + ext in the .3 format: X - Xm (Xm may be NULL) per unit amplitude. */
static int write_excitation(const char *root, const char *ext, const hd_bem_table *t,
                            const double complex *X, const double complex *Xm, int pr, char *err,
                            size_t errlen) {
  char path[4096];
  snprintf(path, sizeof path, "%s%s", root, ext);
  FILE *f = fopen(path, "w");
  if (!f) return open_fail(path, err, errlen);
  int n = 6 * (t->nbody > 1 ? t->nbody : 1); /* modes */
  size_t per_w = (size_t)t->nhead * n;
  for (int k = 0; k < t->nw; k++) {
    double per = 2 * M_PI / t->w[k], big[2] = {0, 0};
    for (size_t q = 0; q < per_w; q++) {
      double complex v = X[k * per_w + q] - (Xm ? Xm[k * per_w + q] : 0);
      big[(q % n) % 6 / 3] = fmax(big[(q % n) % 6 / 3], cabs(v));
    }
    for (int h = 0; h < t->nhead; h++)
      for (int i = 0; i < n; i++) {
        size_t at = k * per_w + (size_t)n * h + i;
        double complex v = X[at] - (Xm ? Xm[at] : 0);
        double re = creal(v), im = cimag(v), tiny = ROUNDOFF * big[i % 6 / 3];
        double complex x = ((fabs(re) <= tiny ? 0.0 : re) + I * (fabs(im) <= tiny ? 0.0 : im)) /
                           (t->rho * t->g);
        fprintf(f, "%20.12e %20.12e %5d %.*e %.*e %.*e %.*e\n", per, t->head[h] * 180 / M_PI,
                i + 1, pr, cabs(x), pr, carg(x) * 180 / M_PI, pr, creal(x), pr, cimag(x));
      }
  }
  if (fclose(f) != 0) return open_fail(path, err, errlen);
  return HD_OK;
}

int hd_bem_write_wamit(const char *root, const hd_bem_table *t, char *err, size_t errlen) {
  if (!root || !t || !(t->rho > 0) || !(t->g > 0) || t->nw < 0 || t->nhead < 0 ||
      (t->nw > 0 && (!t->w || !t->A || !t->B)) || (t->nhead > 0 && (!t->head || !t->X))) {
    if (err && errlen) snprintf(err, errlen, "hd_bem_write_wamit: bad table");
    return HD_EINVAL;
  }
  for (int k = 0; k < t->nw; k++)
    if (!(t->w[k] > 0) || isinf(t->w[k])) {
      if (err && errlen) snprintf(err, errlen, "hd_bem_write_wamit: frequency %d is %g", k + 1, t->w[k]);
      return HD_EINVAL;
    }
  int n = 6 * (t->nbody > 1 ? t->nbody : 1); /* modes */
  int pr = (t->digits >= 1 && t->digits <= 17 ? t->digits : 13) - 1; /* %e precision */
  char path[4096];
  snprintf(path, sizeof path, "%s.1", root);
  FILE *f = fopen(path, "w");
  if (!f) return open_fail(path, err, errlen);
  /* ULEN = 1, so the length powers drop out of the nondimensionalisation. */
  const double *lim[2] = {t->A0, t->Ainf};
  for (int l = 0; l < 2; l++) {
    if (!lim[l]) continue;
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++)
        fprintf(f, "%14.6e %5d %5d %.*e\n", l == 0 ? -1.0 : 0.0, i + 1, j + 1, pr,
                matrix_entry(lim[l], n, i, j) / t->rho);
  }
  for (int k = 0; k < t->nw; k++) {
    double per = 2 * M_PI / t->w[k];
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++)
        fprintf(f, "%20.12e %5d %5d %.*e %.*e\n", per, i + 1, j + 1, pr,
                matrix_entry(t->A + (size_t)n * n * k, n, i, j) / t->rho, pr,
                matrix_entry(t->B + (size_t)n * n * k, n, i, j) / (t->rho * t->w[k]));
  }
  if (fclose(f) != 0) return open_fail(path, err, errlen);
  if (t->C) {
    snprintf(path, sizeof path, "%s.hst", root);
    f = fopen(path, "w");
    if (!f) return open_fail(path, err, errlen);
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++)
        if (i / 6 == j / 6) /* each body's own block */
          fprintf(f, "%5d %5d %.*e\n", i + 1, j + 1, pr, matrix_entry(t->C, n, i, j) / (t->rho * t->g));
    if (fclose(f) != 0) return open_fail(path, err, errlen);
  }
  if (t->nhead == 0) return HD_OK;
  int rc = write_excitation(root, ".3", t, t->X, NULL, pr, err, errlen);
  if (!rc && t->X_fk) rc = write_excitation(root, ".3fk", t, t->X_fk, NULL, pr, err, errlen);
  if (!rc && t->X_fk) rc = write_excitation(root, ".3sc", t, t->X, t->X_fk, pr, err, errlen);
  return rc;
}

