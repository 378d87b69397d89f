/* hydrode CLI — the two halves of running one sweep case (sweep_case.c
 * puts them together): its model, and its statistics while it runs. */
#ifndef HYDRODE_APP_SWEEP_CASE_H
#define HYDRODE_APP_SWEEP_CASE_H

#include <stddef.h>

#include "app/cli.h"
#include "app/rainflow.h"
#include "app/stats.h"
#include "app/sweep.h"
#include "app/sweep_record.h"

struct hd_model;

/* sweep_scene.c: the case's model: the base scene with its overrides in
 * order. Null overrides remove their block first: its lines are blanked in
 * the scene's text (a mapping key written on lines of its own, down to what
 * follows it at its level or above), so every other line keeps its number
 * and the loader's messages still point into the scene file. A loader
 * message about an override gets the sweep file's position of that override
 * appended. NULL with the message in err. */
struct hd_model *app_sweep_case_model(const app_sweep *s, int index, char *err, size_t errlen);

/* sweep_stats.c: statistics and rainflow counters of the sweep's channels,
 * fed by the run loop through an app_observer (every step from
 * statistics.start on). */
typedef struct app_collector {
  const app_sweep *s;
  int resolved;              /* channel indices found (at the first step) */
  int *index;                /* the sim's channel of each sweep channel */
  app_stats *st;
  app_rainflow *rf;
  char (*unit)[HD_NAME_MAX];
  char (*name)[HD_NAME_MAX];
  double t_first, t_last;    /* s, span of the samples kept */
  long nkept;
  char err[1024];
} app_collector;

/* 0, or -1 when out of memory (free it anyway). */
int app_collector_init(app_collector *k, const app_sweep *s);
void app_collector_free(app_collector *k);
/* The observer to hand to app_run_model. */
app_observer app_collector_observer(app_collector *k);
/* The finished case's statistics and DELs into r (r->channel allocated; free
 * with app_record_free). 0, or -1 with the message in r->message. */
int app_collector_result(app_collector *k, app_case_result *r);

#endif
