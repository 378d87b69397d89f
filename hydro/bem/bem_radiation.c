/* The one-call forms of the panel BEM (hd_bem.h): each builds a solver
 * (hydro/bem/bem_solver.c, where the formulation is), solves one frequency
 * and frees it. A caller with several frequencies should keep a solver. */
#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

hd_bem_def hd_bem_default(void) {
  hd_bem_def d;
  memset(&d, 0, sizeof d);
  d.rho = 1025.0;
  d.g = 9.81;
  d.near = 4.0;
  d.lid = 1;
  d.symmetry = 1;
  return d;
}

static int one_solve(const hd_mesh *m, const hd_bem_def *def, double omega, int nhead,
                     const double *heading, double *A, double *B, double complex *X,
                     double complex *X_fk, double complex *X_haskind, double complex *phi,
                     char *err, size_t errlen) {
  if (!(omega >= 0)) {
    if (err && errlen) snprintf(err, errlen, "bad omega %g rad/s", omega);
    return HD_EINVAL;
  }
  hd_bem_solver *s = NULL;
  int rc = hd_bem_solver_create(m, def, &s, err, errlen);
  if (rc) return rc;
  rc = hd_bem_solver_solve(s, omega, nhead, heading, A, B, X, X_fk, X_haskind, phi, err, errlen);
  hd_bem_solver_free(s);
  return rc;
}

int hd_bem_radiation(const hd_mesh *m, const hd_bem_def *def, double omega, double A[36],
                     double B[36], char *err, size_t errlen) {
  if (!A) {
    if (err && errlen) snprintf(err, errlen, "NULL output");
    return HD_EINVAL;
  }
  return one_solve(m, def, omega, 0, NULL, A, B, NULL, NULL, NULL, NULL, err, errlen);
}

int hd_bem_radiation_potential(const hd_mesh *m, const hd_bem_def *def, double omega,
                               double complex *phi, char *err, size_t errlen) {
  if (!phi) {
    if (err && errlen) snprintf(err, errlen, "NULL output");
    return HD_EINVAL;
  }
  return one_solve(m, def, omega, 0, NULL, NULL, NULL, NULL, NULL, NULL, phi, err, errlen);
}

int hd_bem_excitation(const hd_mesh *m, const hd_bem_def *def, double omega, int nhead,
                      const double *heading, double complex *X, double complex *X_fk,
                      double complex *X_haskind, char *err, size_t errlen) {
  if (nhead < 1 || !heading || !(omega > 0) || isinf(omega)) {
    if (err && errlen)
      snprintf(err, errlen, "excitation needs headings and a finite omega > 0 (got %g)", omega);
    return HD_EINVAL;
  }
  for (int h = 0; h < nhead; h++)
    if (!isfinite(heading[h])) {
      if (err && errlen) snprintf(err, errlen, "heading %d is not finite", h + 1);
      return HD_EINVAL;
    }
  return one_solve(m, def, omega, nhead, heading, NULL, NULL, X, X_fk, X_haskind, NULL, err,
                   errlen);
}
