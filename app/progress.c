/* Progress bar: one line on stderr, redrawn in place at most ~10 times a
 * second so it never costs the run measurable time. */
#define _POSIX_C_SOURCE 200809L

#include "app/progress.h"

#include <stdio.h>
#include <time.h>

#define BAR_WIDTH 30
#define REDRAW_INTERVAL 0.1 /* s of wall time between redraws */

double app_wall_now(void) {
  struct timespec ts;
  if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
    return 0.0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void app_progress_begin(app_progress *p, int enabled, double t_end) {
  if (!p)
    return;
  p->enabled = enabled;
  p->t_end = t_end;
  p->wall_start = app_wall_now();
  /* Back-date the last redraw so the first update draws at once. */
  p->wall_last = p->wall_start - REDRAW_INTERVAL;
  p->drawn = 0;
}

static void draw(app_progress *p, double t_sim, double now) {
  double frac = p->t_end > 0.0 ? t_sim / p->t_end : 1.0;
  if (frac < 0.0)
    frac = 0.0;
  if (frac > 1.0)
    frac = 1.0;
  int fill = (int)(frac * BAR_WIDTH + 0.5);
  char bar[BAR_WIDTH + 1];
  for (int i = 0; i < BAR_WIDTH; i++)
    bar[i] = i < fill ? '#' : '.';
  bar[BAR_WIDTH] = '\0';
  double wall = now - p->wall_start;
  /* "\033[K" clears what a longer previous line left behind. */
  if (wall > 0.0)
    fprintf(stderr, "\r[%s] %3.0f%%  t = %.1f s  RTF %.1f\033[K", bar, 100.0 * frac, t_sim,
            t_sim / wall);
  else
    fprintf(stderr, "\r[%s] %3.0f%%  t = %.1f s\033[K", bar, 100.0 * frac, t_sim);
  fflush(stderr);
  p->drawn = 1;
}

void app_progress_update(app_progress *p, double t_sim) {
  if (!p || !p->enabled)
    return;
  double now = app_wall_now();
  if (now - p->wall_last < REDRAW_INTERVAL)
    return;
  p->wall_last = now;
  draw(p, t_sim, now);
}

void app_progress_end(app_progress *p) {
  if (!p || !p->enabled || !p->drawn)
    return;
  fprintf(stderr, "\r\033[K");
  fflush(stderr);
  p->drawn = 0;
}
