/* The BEM solver's results (hd_bem_table) as a hydro database, so that the
 * project's database writers (BEMIO HDF5) serve the solver too. */
#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hydro/bemio_h5.h"
#include "hydro/hydro_db.h"

int hd_bem_write_bemio(const char *path, const hd_bem_table *t, char *err, size_t errlen) {
  if (!path || !t || !(t->rho > 0) || !(t->g > 0) || t->nw < 1 || !t->w || !t->A || !t->B ||
      t->nhead < 0 || (t->nhead > 0 && (!t->head || !t->X))) {
    if (err && errlen) snprintf(err, errlen, "hd_bem_write_bemio: bad table");
    return HD_EINVAL;
  }
  int nh = t->nhead, nb = t->nbody > 1 ? t->nbody : 1;
  size_t nn = 36 * (size_t)nb * nb;
  hd_hydro_db *db = hd_hydro_db_alloc(nb, t->nw, t->A0 != NULL, t->Ainf != NULL, nh ? t->nw : 0, nh,
                                      t->C != NULL);
  if (!db) {
    if (err && errlen) snprintf(err, errlen, "hd_bem_write_bemio: out of memory");
    return HD_ENOMEM;
  }
  db->rho = t->rho;
  db->g = t->g;
  db->ulen = 1;
  memcpy(db->w, t->w, sizeof *t->w * (size_t)t->nw);
  memcpy(db->A, t->A, sizeof *t->A * nn * (size_t)t->nw);
  memcpy(db->B, t->B, sizeof *t->B * nn * (size_t)t->nw);
  if (t->A0) memcpy(db->A0, t->A0, sizeof *t->A0 * nn);
  if (t->Ainf) memcpy(db->Ainf, t->Ainf, sizeof *t->Ainf * nn);
  if (t->C) memcpy(db->C, t->C, sizeof *t->C * nn);
  if (nh) {
    memcpy(db->wx, t->w, sizeof *t->w * (size_t)t->nw);
    memcpy(db->head, t->head, sizeof *t->head * (size_t)nh);
    for (size_t k = 0; k < (size_t)t->nw * nh * 6 * nb; k++) {
      db->X_re[k] = creal(t->X[k]);
      db->X_im[k] = cimag(t->X[k]);
    }
  }
  int rc = hd_bemio_write(db, path, err, errlen);
  hd_hydro_db_free(db);
  return rc ? HD_EIO : HD_OK;
}
