/* libFuzzer harness: the WAMIT reader (hydro/wamit.c, hydro/wamit_drift.c).
 * Built once per file kind with FZ_EXT = ".1", ".3", ".hst", ".8", ".9" or
 * ".12d": the input becomes ROOT<FZ_EXT>; for the other kinds a small valid
 * ROOT.1 (one body, two periods) sits beside it, since .1 is required. */
#include "tests/fuzz/fuzz_util.h"

#include <math.h>

#include "hydro/hydro_db.h"

#ifndef FZ_EXT
#error define FZ_EXT
#endif

static const char one[] =
    "  -1.0 1 1 1.0E+00\n   0.0 1 1 2.0E+00\n  10.0 1 1 1.5E+00 1.0E-01\n   5.0 1 1 1.4E+00 2.0E-01\n"
    "  10.0 6 6 1.0E+00 1.0E-01\n   5.0 6 6 1.0E+00 1.0E-01\n";

static void check_finite(const double *v, size_t n) {
  for (size_t i = 0; v && i < n; i++)
    if (!isfinite(v[i])) {
      fprintf(stderr, "fuzz: the database holds a non-finite value\n");
      abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int ready;
  if (!ready) {
    if (strcmp(FZ_EXT, ".1") != 0) fz_write("db.1", one, sizeof one - 1);
    ready = 1;
  }
  fz_write("db" FZ_EXT, data, size);
  char root[512], err[1024] = "";
  snprintf(root, sizeof root, "%s/db", fz_dir());
  hd_hydro_db *db = hd_wamit_read(root, 1025, 9.80665, 1, err, sizeof err);
  fz_check(!db, err);
  if (db) {
    size_t n = (size_t)db->ndof;
    check_finite(db->A, (size_t)db->nw * n * n);
    check_finite(db->B, (size_t)db->nw * n * n);
    check_finite(db->X_re, (size_t)db->nwx * db->nhead * n);
    check_finite(db->X_im, (size_t)db->nwx * db->nhead * n);
    check_finite(db->C, db->has_C ? n * n : 0);
    check_finite(db->D, db->has_drift ? (size_t)db->nwd * db->nheadd * n : 0);
    check_finite(db->wd, db->has_drift ? (size_t)db->nwd : 0);
    check_finite(db->headd, db->has_drift ? (size_t)db->nheadd : 0);
  }
  hd_hydro_db_free(db);
  return 0;
}
