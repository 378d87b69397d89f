/* Numeric text tables (table_io.h). */
#include "hydro/table_io.h"

#include <hydrode/hd_error.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int hd_table_read(const char *path, int ncol, double **data, int *nrow, char *err, size_t errlen) {
  *data = NULL;
  *nrow = 0;
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open", path);
    return HD_EIO;
  }
  char line[4096];
  int cap = 0, lineno = 0, rc = HD_OK;
  double *d = NULL;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    char *s = line;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == '\0' || *s == '\n' || *s == '\r' || *s == '#' || *s == '!' || *s == '%') continue;
    if (*nrow == cap) {
      cap = cap ? 2 * cap : 256;
      double *nd = realloc(d, sizeof(double) * (size_t)cap * ncol);
      if (!nd) {
        snprintf(err, errlen, "%s: out of memory", path);
        rc = HD_ENOMEM;
        break;
      }
      d = nd;
    }
    int k = 0;
    for (char *tok = strtok(s, " \t,\r\n"); tok; tok = strtok(NULL, " \t,\r\n")) {
      char *end;
      double v = strtod(tok, &end);
      if (end == tok || *end != '\0' || !isfinite(v)) {
        snprintf(err, errlen, "%s:%d: not a number: '%.40s'", path, lineno, tok);
        rc = HD_ESCENE;
        break;
      }
      if (k < ncol) d[(size_t)*nrow * ncol + k] = v;
      k++;
    }
    if (rc) break;
    if (k != ncol) {
      snprintf(err, errlen, "%s:%d: expected %d columns, found %d", path, lineno, ncol, k);
      rc = HD_ESCENE;
      break;
    }
    (*nrow)++;
  }
  fclose(f);
  if (!rc && *nrow == 0) {
    snprintf(err, errlen, "%s: no data rows", path);
    rc = HD_ESCENE;
  }
  if (rc) {
    free(d);
    *nrow = 0;
    return rc;
  }
  *data = d;
  return HD_OK;
}
