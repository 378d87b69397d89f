/* hydrode CLI — the progress bar on stderr (only on a terminal). */
#ifndef HYDRODE_APP_PROGRESS_H
#define HYDRODE_APP_PROGRESS_H

#include <time.h>

typedef struct app_progress {
  int enabled;               /* 0: every call is a no-op */
  double t_end;              /* s, simulated time at 100 % */
  double wall_start;         /* s, monotonic clock at begin */
  double wall_last;          /* s, monotonic clock at the last redraw */
  int drawn;                 /* 1 once something is on the line */
} app_progress;

/* Seconds on the monotonic clock. */
double app_wall_now(void);

/* Start; `enabled` is usually isatty(2) && !quiet. */
void app_progress_begin(app_progress *p, int enabled, double t_end);

/* Redraw if at least 0.1 s of wall time passed since the last redraw. */
void app_progress_update(app_progress *p, double t_sim);

/* Erase the bar so later messages start on a clean line. */
void app_progress_end(app_progress *p);

#endif
