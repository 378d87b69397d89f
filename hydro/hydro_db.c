/* Lifetime of hd_hydro_db: one allocator that every reader shares, so the
 * arrays' sizes and zero-fill (missing BEM entries are zero) are decided in
 * one place. */
#include "hydro/hydro_db.h"

#include <stdint.h>
#include <stdlib.h>

/* calloc of a*b*c doubles, NULL on overflow; n = 0 gives NULL without error. */
static double *zeros(size_t a, size_t b, size_t c, int *fail) {
  if (a == 0 || b == 0 || c == 0)
    return NULL;
  if (a > SIZE_MAX / b || a * b > SIZE_MAX / c || a * b * c > SIZE_MAX / sizeof(double)) {
    *fail = 1;
    return NULL;
  }
  double *p = calloc(a * b * c, sizeof(double));
  if (!p)
    *fail = 1;
  return p;
}

hd_hydro_db *hd_hydro_db_alloc(int nbody, int nw, int has_A0, int has_Ainf, int nwx, int nhead,
                               int has_C) {
  if (nbody <= 0 || nbody > INT32_MAX / 6 || nw < 0 || nwx < 0 || nhead < 0)
    return NULL;
  hd_hydro_db *db = calloc(1, sizeof *db);
  if (!db)
    return NULL;
  int fail = 0;
  size_t n = (size_t)6 * (size_t)nbody;
  db->nbody = nbody;
  db->ndof = 6 * nbody;
  db->nw = nw;
  db->w = zeros((size_t)nw, 1, 1, &fail);
  db->A = zeros((size_t)nw, n, n, &fail);
  db->B = zeros((size_t)nw, n, n, &fail);
  db->has_A0 = has_A0 != 0;
  db->has_Ainf = has_Ainf != 0;
  db->A0 = has_A0 ? zeros(n, n, 1, &fail) : NULL;
  db->Ainf = has_Ainf ? zeros(n, n, 1, &fail) : NULL;
  if (nwx > 0 && nhead > 0) {
    db->nwx = nwx;
    db->nhead = nhead;
    db->wx = zeros((size_t)nwx, 1, 1, &fail);
    db->head = zeros((size_t)nhead, 1, 1, &fail);
    db->X_re = zeros((size_t)nwx, (size_t)nhead, n, &fail);
    db->X_im = zeros((size_t)nwx, (size_t)nhead, n, &fail);
  }
  db->has_C = has_C != 0;
  db->C = has_C ? zeros(n, n, 1, &fail) : NULL;
  if (fail) {
    hd_hydro_db_free(db);
    return NULL;
  }
  return db;
}

void hd_hydro_db_free(hd_hydro_db *db) {
  if (!db)
    return;
  free(db->w);
  free(db->A);
  free(db->B);
  free(db->A0);
  free(db->Ainf);
  free(db->wx);
  free(db->head);
  free(db->X_re);
  free(db->X_im);
  free(db->C);
  free(db);
}
