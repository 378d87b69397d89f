/* Reading small numeric tables from text: one row per line, columns split by
 * white space or commas; blank lines and lines starting with '#', '!' or '%'
 * are skipped (OpenFAST's comment characters). */
#ifndef HYDRODE_HYDRO_TABLE_IO_H
#define HYDRODE_HYDRO_TABLE_IO_H

#include <stddef.h>

/* Read a table of exactly `ncol` columns: *data receives nrow * ncol values
 * row by row (malloc'd, the caller frees). 0, or HD_EIO / HD_ESCENE with
 * "FILE:LINE: what" in err. */
int hd_table_read(const char *path, int ncol, double **data, int *nrow, char *err, size_t errlen);

#endif
