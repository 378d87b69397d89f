/* hydrode CLI — a sweep's summary from its case records:
 *   DIR/summary.csv   one row per case (by id): group, status, probability,
 *                     the varying overrides, the kept statistics and the DELs
 *                     of every channel, the failure's message;
 *   DIR/summary.json  the same, plus per group the extremes (and the case and
 *                     time of each) and the group's share of the lifetime
 *                     DELs, plus the lifetime DELs and the annual energy;
 *   DIR/groups.csv    the per-group table;
 *   DIR/lifetime.csv  lifetime DELs and AEP (with a lifetime: block).
 * Fixed formats, no times or paths of DIR: the bytes depend only on the
 * sweep and its records, however the cases were run. */
#ifndef HYDRODE_APP_SWEEP_SUMMARY_H
#define HYDRODE_APP_SWEEP_SUMMARY_H

#include <stdio.h>

#include "app/sweep.h"

#define APP_HOURS_PER_YEAR 8766.0 /* 365.25 days */

/* Write the summary files into outdir from records[i] (the text of case
 * i's result.json, NULL when it has none), and print the lifetime results
 * and every case that failed or is missing on `report`. Returns the count
 * of cases not finished (failed or missing), or -1 with a message. */
int app_sweep_summary(const app_sweep *s, char *const *records, const char *outdir, FILE *report,
                      char *err, size_t errlen);

#endif
