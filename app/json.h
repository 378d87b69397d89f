/* hydrode CLI — JSON text out: strings and numbers, written the same way
 * by every writer (case records, summary.json) so their bytes depend only
 * on the values. */
#ifndef HYDRODE_APP_JSON_H
#define HYDRODE_APP_JSON_H

#include <stdio.h>

/* A JSON string: quotes, backslash and control characters escaped. */
void app_json_string(FILE *f, const char *s);

/* A number with 17 significant digits (it reads back to the same double),
 * or null when it is not finite (JSON has no NaN). */
void app_json_number(FILE *f, double v);

#endif
