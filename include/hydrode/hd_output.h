/* hydrode — output writers: OpenFAST-style .out text and CSV.
 *
 * Rows are streamed and flushed after each write, so a run that stops (by a
 * numerical failure, a signal, or the host) keeps every row computed so far. */
#ifndef HYDRODE_HD_OUTPUT_H
#define HYDRODE_HD_OUTPUT_H

#include "hd_export.h"

#include <stddef.h>
#include "hd_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hd_writer hd_writer;

/* Resolve the model's output selection against the sim's channels. Fills
 * `index` (capacity cap) with the selected channel indices in output order and
 * returns their count, or HD_ESCENE with "file:line: outputs.channels: unknown
 * channel 'X'" in err when a name or pattern matches nothing. */
HD_API int hd_output_select(const hd_sim *sim, int *index, int cap, char *err, size_t errlen);

/* Open the writers the model's output block asks for, in directory `dir`
 * (created if missing; NULL = current directory): <dir>/<file>.out and/or
 * .csv, and write their headers. Returns NULL with a message on failure. */
HD_API hd_writer *hd_writer_open(const hd_sim *sim, const char *dir, char *err, size_t errlen);

/* Write the current row when the sim's step count is a multiple of the
 * decimation (step 0, the initial state, is always written). 0 or HD_EIO. */
HD_API int hd_writer_write(hd_writer *w, const hd_sim *sim);

/* Path of the first file written (for messages), or "". */
HD_API const char *hd_writer_path(const hd_writer *w);

/* Flush and close. Accepts NULL. Returns 0 or HD_EIO. */
HD_API int hd_writer_close(hd_writer *w);

#ifdef __cplusplus
}
#endif
#endif
