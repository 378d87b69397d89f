/* A sweep case's statistics while it runs (see sweep_case.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep_case.h"

#include <hydrode/hydrode.h>

#include "app/fatigue.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *collector_error(void *user) { return ((app_collector *)user)->err; }

static int resolve(app_collector *k, const hd_sim *sim) {
  const app_sweep *s = k->s;
  for (int i = 0; i < s->nchannel; i++) {
    const app_sweep_channel *ch = &s->channel[i];
    k->index[i] = hd_sim_channel_index(sim, ch->name);
    if (k->index[i] < 0) {
      snprintf(k->err, sizeof k->err, "%s:%d:%d: channels[%d]: the case's scene has no channel '%s' "
               "(hydrode channels SCENE lists them)", s->path, ch->line, ch->col, ch->entry, ch->name);
      return -1;
    }
    const char *u = hd_sim_channel_unit(sim, k->index[i]);
    snprintf(k->unit[i], HD_NAME_MAX, "%s", u ? u : "");
    snprintf(k->name[i], HD_NAME_MAX, "%s", hd_sim_channel_name(sim, k->index[i]));
  }
  k->resolved = 1;
  return 0;
}

static int collect_step(void *user, const hd_sim *sim) {
  app_collector *k = user;
  if (!k->resolved && resolve(k, sim)) return -1;
  double t = hd_sim_time(sim);
  /* Steps land on multiples of dt: a start of 60 s keeps the sample at
   * 60 s even when rounding puts it a hair below. */
  if (t < k->s->start - 1e-9 * fmax(1.0, k->s->start)) return 0;
  if (k->nkept++ == 0) k->t_first = t;
  k->t_last = t;
  for (int i = 0; i < k->s->nchannel; i++) {
    double x = hd_sim_channel_value(sim, k->index[i]);
    app_stats_push(&k->st[i], t, x);
    if (k->s->channel[i].nwohler > 0 && app_rainflow_push(&k->rf[i], x)) {
      snprintf(k->err, sizeof k->err, "out of memory counting cycles of '%s'", k->name[i]);
      return -1;
    }
  }
  return 0;
}

int app_collector_init(app_collector *k, const app_sweep *s) {
  memset(k, 0, sizeof *k);
  k->s = s;
  int n = s->nchannel ? s->nchannel : 1;
  k->index = calloc((size_t)n, sizeof *k->index);
  k->st = calloc((size_t)n, sizeof *k->st);
  k->rf = calloc((size_t)n, sizeof *k->rf);
  k->unit = calloc((size_t)n, sizeof *k->unit);
  k->name = calloc((size_t)n, sizeof *k->name);
  if (!k->index || !k->st || !k->rf || !k->unit || !k->name) return -1;
  for (int i = 0; i < s->nchannel; i++) {
    app_stats_init(&k->st[i]);
    app_rainflow_init(&k->rf[i], s->method);
  }
  return 0;
}

void app_collector_free(app_collector *k) {
  for (int i = 0; k->rf && i < k->s->nchannel; i++) app_rainflow_free(&k->rf[i]);
  free(k->index);
  free(k->st);
  free(k->rf);
  free(k->unit);
  free(k->name);
}

/* The finished case's statistics and DELs into r (channels allocated). */
int app_collector_result(app_collector *k, app_case_result *r) {
  const app_sweep *s = k->s;
  if (k->nkept == 0) {
    snprintf(r->message, sizeof r->message, "%s: statistics.start %g s lies after the case's end", s->path,
             s->start);
    return -1;
  }
  r->window = k->t_last - k->t_first;
  r->neq = s->neq > 0 ? s->neq : s->neq_frequency * r->window;
  r->channel = calloc((size_t)(s->nchannel ? s->nchannel : 1), sizeof *r->channel);
  if (!r->channel) return -1;
  r->nchannel = s->nchannel;
  for (int i = 0; i < s->nchannel; i++) {
    app_channel_result *c = &r->channel[i];
    snprintf(c->name, sizeof c->name, "%s", k->name[i]);
    snprintf(c->unit, sizeof c->unit, "%s", k->unit[i]);
    c->st = app_stats_get(&k->st[i]);
    c->ndel = s->channel[i].nwohler;
    if (c->ndel > 0 && app_rainflow_finish(&k->rf[i], s->residue)) {
      snprintf(r->message, sizeof r->message, "out of memory counting cycles of '%s'", c->name);
      return -1;
    }
    for (int j = 0; j < c->ndel; j++) {
      c->wohler[j] = s->channel[i].wohler[j];
      c->del[j] = app_fatigue_del(k->rf[i].cycle, k->rf[i].ncycle, c->wohler[j], r->neq);
    }
  }
  return 0;
}

app_observer app_collector_observer(app_collector *k) {
  app_observer o = {collect_step, collector_error, k};
  return o;
}
