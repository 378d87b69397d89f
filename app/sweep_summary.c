/* A sweep's summary files (see sweep_summary.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep_summary.h"

#include "app/fatigue.h"
#include "app/fileio.h"
#include "app/json.h"
#include "app/sweep_record.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

enum { ST_MISSING = 0, ST_OK = 1, ST_FAILED = 2 };
static const char *const status_name[3] = {"missing", "ok", "failed"};

/* Everything the writers need, computed once. */
typedef struct summary {
  const app_sweep *s;
  app_case_result *res; /* per case (parsed records) */
  int *status;          /* ST_* per case */
  double *p;            /* probability per case */
  const char **keys;    /* the varying override keys, first appearance order */
  int nkey;
  const char **unit;    /* unit of each sweep channel (from the first finished case) */
  int nok, nfailed, nmissing;
  int complete;         /* every case of non-zero probability finished */
  double *life_del;     /* [channel][wohler]: lifetime DEL (NaN when not complete) */
  double *group_del;    /* [group][channel][wohler] */
  double neq_life;
  double aep;           /* MWh, NaN without power or when not complete */
  double pcover;        /* sum of the probabilities */
  char aep_note[128];
} summary;

#define DEL_AT(sm, ch, j) ((ch) * APP_SWEEP_MAX_WOHLER + (j))

/* ---- the numbers ----------------------------------------------------------- */

static const char *value_of(const app_sweep_case *c, const char *key) {
  for (int i = c->nov - 1; i >= 0; i--)
    if (c->ov[i].varies && !strcmp(c->ov[i].key, key)) return strchr(c->ov[i].text, '=') + 1;
  return NULL;
}

static int collect_keys(summary *sm) {
  const app_sweep *s = sm->s;
  int cap = 0;
  for (int i = 0; i < s->ncase; i++) cap += s->cases[i].nov;
  sm->keys = calloc((size_t)(cap ? cap : 1), sizeof *sm->keys);
  if (!sm->keys) return -1;
  for (int i = 0; i < s->ncase; i++)
    for (int j = 0; j < s->cases[i].nov; j++) {
      const app_override *o = &s->cases[i].ov[j];
      int seen = !o->varies;
      for (int k = 0; !seen && k < sm->nkey; k++) seen = !strcmp(sm->keys[k], o->key);
      if (!seen) sm->keys[sm->nkey++] = o->key;
    }
  return 0;
}

/* Parse the records; a record that does not fit the sweep counts as failed. */
static void read_records(summary *sm, char *const *records) {
  const app_sweep *s = sm->s;
  for (int i = 0; i < s->ncase; i++) {
    app_case_result *r = &sm->res[i];
    char err[512];
    if (!records[i]) {
      sm->status[i] = ST_MISSING;
      continue;
    }
    if (app_record_parse(records[i], strlen(records[i]), "result.json", r, err, sizeof err)) {
      memset(r, 0, sizeof *r);
      snprintf(r->message, sizeof r->message, "unreadable result: %s", err);
      sm->status[i] = ST_FAILED;
    } else if (r->ok && (r->id != s->cases[i].id || r->nchannel != s->nchannel)) {
      app_record_free(r);
      snprintf(r->message, sizeof r->message, "result.json does not belong to this case of the sweep");
      r->ok = 0;
      sm->status[i] = ST_FAILED;
    } else {
      sm->status[i] = r->ok ? ST_OK : ST_FAILED;
    }
  }
  for (int i = 0; i < s->ncase; i++) {
    sm->nok += sm->status[i] == ST_OK;
    sm->nfailed += sm->status[i] == ST_FAILED;
    sm->nmissing += sm->status[i] == ST_MISSING;
  }
  for (int c = 0; c < s->nchannel; c++) {
    sm->unit[c] = "";
    for (int i = 0; i < s->ncase; i++)
      if (sm->status[i] == ST_OK) {
        sm->unit[c] = sm->res[i].channel[c].unit;
        break;
      }
  }
}

/* Lifetime DEL over the cases [first, first + n) (all of them, or a group's). */
static double lifetime_del(const summary *sm, int first, int n, int ch, int j, double *del, double *neq,
                           double *w) {
  const app_sweep *s = sm->s;
  double life = app_sweep_lifetime_seconds(s);
  int k = 0;
  for (int i = first; i < first + n; i++) {
    if (!(sm->p[i] > 0)) continue;
    const app_case_result *r = &sm->res[i];
    del[k] = r->channel[ch].del[j];
    neq[k] = r->neq;
    w[k] = sm->p[i] * life / r->window; /* times the case's window occurs in the lifetime */
    k++;
  }
  return app_fatigue_del_lifetime(del, neq, w, k, s->channel[ch].wohler[j], sm->neq_life);
}

/* Mean power in W of the named channel's unit, or NaN. */
static double to_watts(const char *unit) {
  if (!strcmp(unit, "W")) return 1.0;
  if (!strcmp(unit, "kW")) return 1e3;
  if (!strcmp(unit, "MW")) return 1e6;
  return NAN;
}

static int lifetime(summary *sm) {
  const app_sweep *s = sm->s;
  int n = s->ncase;
  sm->complete = 1;
  sm->pcover = 0;
  for (int i = 0; i < n; i++) {
    sm->pcover += sm->p[i];
    if (sm->p[i] > 0 && sm->status[i] != ST_OK) sm->complete = 0;
  }
  sm->neq_life = s->neq_life > 0 ? s->neq_life : s->neq_frequency * app_sweep_lifetime_seconds(s);
  sm->aep = NAN;
  int nd = s->nchannel * APP_SWEEP_MAX_WOHLER;
  sm->life_del = malloc((size_t)(nd ? nd : 1) * sizeof *sm->life_del);
  sm->group_del = malloc((size_t)(nd ? nd : 1) * (size_t)s->ngroup * sizeof *sm->group_del);
  double *del = malloc((size_t)(n ? n : 1) * 3 * sizeof *del);
  if (!sm->life_del || !sm->group_del || !del) {
    free(del);
    return -1;
  }
  for (int i = 0; i < nd; i++) sm->life_del[i] = NAN;
  for (int i = 0; i < nd * s->ngroup; i++) sm->group_del[i] = NAN;
  if (sm->complete) {
    for (int c = 0; c < s->nchannel; c++)
      for (int j = 0; j < s->channel[c].nwohler; j++) {
        sm->life_del[DEL_AT(sm, c, j)] = lifetime_del(sm, 0, n, c, j, del, del + n, del + 2 * n);
        for (int g = 0; g < s->ngroup; g++)
          sm->group_del[g * nd + DEL_AT(sm, c, j)] =
              lifetime_del(sm, s->group[g].first, s->group[g].ncase, c, j, del, del + n, del + 2 * n);
      }
    if (s->power >= 0) {
      double watts = to_watts(sm->unit[s->power]), sum = 0;
      for (int i = 0; i < n; i++)
        if (sm->p[i] > 0) sum += sm->p[i] * sm->res[i].channel[s->power].st.mean;
      sm->aep = APP_HOURS_PER_YEAR * sum * watts / 1e6;
      if (isnan(watts))
        snprintf(sm->aep_note, sizeof sm->aep_note, "unit '%s' of %s is not W, kW or MW", sm->unit[s->power],
                 s->channel[s->power].name);
    }
  }
  free(del);
  return 0;
}

/* ---- CSV ------------------------------------------------------------------------- */

static void csv_text(FILE *f, const char *t) {
  if (!strpbrk(t, ",\"\n\r")) {
    fputs(t, f);
    return;
  }
  fputc('"', f);
  for (; *t; t++) {
    if (*t == '"') fputc('"', f);
    fputc(*t, f);
  }
  fputc('"', f);
}

static void csv_number(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.10g", v);
}

static double stat_value(const app_stats_result *st, int k) {
  const double v[APP_STAT_COUNT] = {st->mean, st->std, st->min, st->max, st->skewness, st->kurtosis,
                                    st->tmin, st->tmax};
  return v[k];
}

static const char *stat_unit(const char *unit, int k) {
  if (k == 4 || k == 5) return "-";
  if (k >= 6) return "s";
  return unit[0] ? unit : "-";
}

static void csv_header(FILE *f, const summary *sm) {
  const app_sweep *s = sm->s;
  fputs("id,group,status,probability", f);
  for (int k = 0; k < sm->nkey; k++) {
    fputc(',', f);
    csv_text(f, sm->keys[k]);
  }
  for (int c = 0; c < s->nchannel; c++) {
    for (int k = 0; k < APP_STAT_COUNT; k++)
      if (s->keep & (1u << k))
        fprintf(f, ",%s.%s [%s]", s->channel[c].name, app_stat_names[k], stat_unit(sm->unit[c], k));
    for (int j = 0; j < s->channel[c].nwohler; j++)
      fprintf(f, ",%s.DEL_m%g [%s]", s->channel[c].name, s->channel[c].wohler[j],
              sm->unit[c][0] ? sm->unit[c] : "-");
  }
  fputs(",message\n", f);
}

static void csv_case(FILE *f, const summary *sm, int i) {
  const app_sweep *s = sm->s;
  const app_sweep_case *c = &s->cases[i];
  const app_case_result *r = &sm->res[i];
  fprintf(f, "%d,%s,%s,", c->id, s->group[c->group].name, status_name[sm->status[i]]);
  csv_number(f, sm->p[i]);
  for (int k = 0; k < sm->nkey; k++) {
    fputc(',', f);
    const char *v = value_of(c, sm->keys[k]);
    if (v) csv_text(f, v);
  }
  for (int ch = 0; ch < s->nchannel; ch++) {
    int ok = sm->status[i] == ST_OK;
    for (int k = 0; k < APP_STAT_COUNT; k++)
      if (s->keep & (1u << k)) {
        fputc(',', f);
        if (ok) csv_number(f, stat_value(&r->channel[ch].st, k));
      }
    for (int j = 0; j < s->channel[ch].nwohler; j++) {
      fputc(',', f);
      if (ok) csv_number(f, r->channel[ch].del[j]);
    }
  }
  fputc(',', f);
  csv_text(f, sm->status[i] == ST_OK ? "" : sm->status[i] == ST_FAILED ? r->message : "not run yet");
  fputc('\n', f);
}

/* Extremes of channel ch over the finished cases of group g. */
typedef struct extremes {
  double max, tmax, min, tmin, mean_max, mean_min;
  int max_case, min_case, n;
} extremes;

static extremes group_extremes(const summary *sm, int g, int ch) {
  const app_sweep_group *grp = &sm->s->group[g];
  extremes e = {NAN, NAN, NAN, NAN, NAN, NAN, 0, 0, 0};
  double smax = 0, smin = 0;
  for (int i = grp->first; i < grp->first + grp->ncase; i++) {
    if (sm->status[i] != ST_OK) continue;
    const app_stats_result *st = &sm->res[i].channel[ch].st;
    if (e.n == 0 || st->max > e.max) e.max = st->max, e.tmax = st->tmax, e.max_case = sm->s->cases[i].id;
    if (e.n == 0 || st->min < e.min) e.min = st->min, e.tmin = st->tmin, e.min_case = sm->s->cases[i].id;
    smax += st->max;
    smin += st->min;
    e.n++;
  }
  if (e.n) e.mean_max = smax / e.n, e.mean_min = smin / e.n;
  return e;
}

static void write_groups_csv(FILE *f, const summary *sm) {
  const app_sweep *s = sm->s;
  int nd = s->nchannel * APP_SWEEP_MAX_WOHLER;
  fputs("group,cases,finished,probability,channel,unit,max,max_case,max_time,min,min_case,min_time,"
        "mean_of_max,mean_of_min,lifetime_DELs\n", f);
  for (int g = 0; g < s->ngroup; g++) {
    const app_sweep_group *grp = &s->group[g];
    int nok = 0;
    double pg = 0;
    for (int i = grp->first; i < grp->first + grp->ncase; i++) {
      nok += sm->status[i] == ST_OK;
      pg += sm->p[i];
    }
    for (int c = 0; c < s->nchannel; c++) {
      extremes e = group_extremes(sm, g, c);
      fprintf(f, "%s,%d,%d,", grp->name, grp->ncase, nok);
      csv_number(f, pg);
      fprintf(f, ",%s,%s,", s->channel[c].name, sm->unit[c][0] ? sm->unit[c] : "-");
      /* case ids as numbers too: empty without a finished case, like the rest */
      const double v[8] = {e.max, e.n ? e.max_case : NAN, e.tmax, e.min, e.n ? e.min_case : NAN,
                           e.tmin, e.mean_max, e.mean_min};
      for (int k = 0; k < 8; k++) {
        csv_number(f, v[k]);
        fputc(',', f);
      }
      /* "m4=1.23e5 m10=..." in one field: the DELs' count varies per channel */
      for (int j = 0; j < s->channel[c].nwohler; j++) {
        double d = sm->group_del[g * nd + DEL_AT(sm, c, j)];
        fprintf(f, "%sm%g=", j ? " " : "", s->channel[c].wohler[j]);
        if (isfinite(d)) fprintf(f, "%.10g", d);
      }
      fputc('\n', f);
    }
  }
}

static void write_lifetime_csv(FILE *f, const summary *sm) {
  const app_sweep *s = sm->s;
  fputs("quantity,channel,wohler,value,unit\n", f);
  fputs("AEP,", f);
  if (s->power >= 0) fputs(s->channel[s->power].name, f);
  fputs(",,", f);
  csv_number(f, sm->aep);
  fputs(",MWh\n", f);
  for (int c = 0; c < s->nchannel; c++)
    for (int j = 0; j < s->channel[c].nwohler; j++) {
      fprintf(f, "DEL,%s,%g,", s->channel[c].name, s->channel[c].wohler[j]);
      csv_number(f, sm->life_del[DEL_AT(sm, c, j)]);
      fprintf(f, ",%s\n", sm->unit[c][0] ? sm->unit[c] : "-");
    }
}

/* ---- JSON ------------------------------------------------------------------------- */

static void jkey(FILE *f, const char *k) {
  app_json_string(f, k);
  fputs(": ", f);
}

static void jnum(FILE *f, const char *k, double v, int comma) {
  jkey(f, k);
  app_json_number(f, v);
  if (comma) fputs(", ", f);
}

static void json_case(FILE *f, const summary *sm, int i) {
  const app_sweep *s = sm->s;
  const app_sweep_case *c = &s->cases[i];
  const app_case_result *r = &sm->res[i];
  fprintf(f, "    {\"id\": %d, \"group\": ", c->id);
  app_json_string(f, s->group[c->group].name);
  fprintf(f, ", \"status\": \"%s\", ", status_name[sm->status[i]]);
  jnum(f, "probability", sm->p[i], 1);
  fputs("\"set\": {", f);
  int first = 1;
  for (int k = 0; k < sm->nkey; k++) {
    const char *v = value_of(c, sm->keys[k]);
    if (!v) continue;
    if (!first) fputs(", ", f);
    first = 0;
    jkey(f, sm->keys[k]);
    app_json_string(f, v);
  }
  fputs("}, ", f);
  jkey(f, "message");
  app_json_string(f, sm->status[i] == ST_FAILED ? r->message : "");
  if (sm->status[i] != ST_OK) {
    fputs("}", f);
    return;
  }
  fputs(", ", f);
  jnum(f, "window", r->window, 1);
  jnum(f, "neq", r->neq, 0);
  fputs(",\n     \"channels\": {", f);
  for (int ch = 0; ch < s->nchannel; ch++) {
    const app_channel_result *cr = &r->channel[ch];
    fputs(ch ? ",\n       " : "\n       ", f);
    jkey(f, s->channel[ch].name);
    fputs("{", f);
    jkey(f, "unit");
    app_json_string(f, cr->unit);
    for (int k = 0; k < APP_STAT_COUNT; k++)
      if (s->keep & (1u << k)) {
        fputs(", ", f);
        jnum(f, app_stat_names[k], stat_value(&cr->st, k), 0);
      }
    if (cr->ndel) {
      fputs(", \"del\": {", f);
      for (int j = 0; j < cr->ndel; j++) {
        char m[32];
        snprintf(m, sizeof m, "m%g", cr->wohler[j]);
        jnum(f, m, cr->del[j], j + 1 < cr->ndel);
      }
      fputs("}", f);
    }
    fputs("}", f);
  }
  fputs("}}", f);
}

static void json_dels(FILE *f, const summary *sm, const double *del) {
  const app_sweep *s = sm->s;
  fputs("{", f);
  int first = 1;
  for (int c = 0; c < s->nchannel; c++) {
    if (!s->channel[c].nwohler) continue;
    if (!first) fputs(", ", f);
    first = 0;
    jkey(f, s->channel[c].name);
    fputs("{", f);
    for (int j = 0; j < s->channel[c].nwohler; j++) {
      char m[32];
      snprintf(m, sizeof m, "m%g", s->channel[c].wohler[j]);
      jnum(f, m, del[DEL_AT(sm, c, j)], j + 1 < s->channel[c].nwohler);
    }
    fputs("}", f);
  }
  fputs("}", f);
}

static void json_group(FILE *f, const summary *sm, int g) {
  const app_sweep *s = sm->s;
  const app_sweep_group *grp = &s->group[g];
  int nok = 0, nfail = 0;
  double pg = 0;
  for (int i = grp->first; i < grp->first + grp->ncase; i++) {
    nok += sm->status[i] == ST_OK;
    nfail += sm->status[i] == ST_FAILED;
    pg += sm->p[i];
  }
  fputs("    {\"name\": ", f);
  app_json_string(f, grp->name);
  fprintf(f, ", \"cases\": %d, \"finished\": %d, \"failed\": %d, ", grp->ncase, nok, nfail);
  jnum(f, "fraction", grp->fraction, 1);
  jnum(f, "probability", pg, 0);
  fputs(",\n     \"extremes\": {", f);
  for (int c = 0; c < s->nchannel; c++) {
    extremes e = group_extremes(sm, g, c);
    fputs(c ? ",\n       " : "\n       ", f);
    jkey(f, s->channel[c].name);
    fputs("{", f);
    jnum(f, "max", e.max, 1);
    fprintf(f, "\"max_case\": %d, ", e.max_case);
    jnum(f, "max_time", e.tmax, 1);
    jnum(f, "min", e.min, 1);
    fprintf(f, "\"min_case\": %d, ", e.min_case);
    jnum(f, "min_time", e.tmin, 1);
    jnum(f, "mean_of_max", e.mean_max, 1);
    jnum(f, "mean_of_min", e.mean_min, 0);
    fputs("}", f);
  }
  fputs("},\n     \"lifetime_del\": ", f);
  json_dels(f, sm, sm->group_del + (size_t)g * s->nchannel * APP_SWEEP_MAX_WOHLER);
  fputs("}", f);
}

static void write_json(FILE *f, const summary *sm) {
  const app_sweep *s = sm->s;
  fputs("{\"sweep\": ", f);
  app_json_string(f, s->name);
  fprintf(f, ", \"cases\": %d, \"finished\": %d, \"failed\": %d, \"missing\": %d,\n", s->ncase, sm->nok,
          sm->nfailed, sm->nmissing);
  fprintf(f, " \"statistics\": {");
  jnum(f, "start", s->start, 0);
  fprintf(f, ", \"rainflow\": \"%s\", \"residuals\": \"%s\"},\n",
          s->method == APP_RF_THREE_POINT ? "three-point" : "four-point",
          s->residue == APP_RF_HALF ? "half" : s->residue == APP_RF_FULL ? "full" : "repeated");
  fputs(" \"case_list\": [\n", f);
  for (int i = 0; i < s->ncase; i++) {
    json_case(f, sm, i);
    fputs(i + 1 < s->ncase ? ",\n" : "\n", f);
  }
  fputs(" ],\n \"groups\": [\n", f);
  for (int g = 0; g < s->ngroup; g++) {
    json_group(f, sm, g);
    fputs(g + 1 < s->ngroup ? ",\n" : "\n", f);
  }
  fputs(" ]", f);
  if (s->lifetime) {
    fprintf(f, ",\n \"lifetime\": {\"complete\": %s, ", sm->complete ? "true" : "false");
    jnum(f, "years", s->years, 1);
    jnum(f, "seconds", app_sweep_lifetime_seconds(s), 1);
    if (s->weibull) {
      fputs("\"weibull\": {", f);
      jnum(f, "k", s->weibull_k, 1);
      jnum(f, "mean", s->weibull_mean, 1);
      jnum(f, "scale", s->weibull_c, 0);
      fputs("}, ", f);
    }
    jnum(f, "probability", sm->pcover, 1);
    jnum(f, "equivalent_cycles", sm->neq_life, 1);
    jkey(f, "power");
    app_json_string(f, s->power >= 0 ? s->channel[s->power].name : "");
    fputs(", ", f);
    jnum(f, "aep_MWh", sm->aep, 0);
    fputs(",\n  \"del\": ", f);
    json_dels(f, sm, sm->life_del);
    fputs("}", f);
  }
  fputs("\n}\n", f);
}

/* ---- files and the report ---------------------------------------------------------- */

typedef void (*writer_fn)(FILE *f, const summary *sm);

static void write_summary_csv(FILE *f, const summary *sm) {
  csv_header(f, sm);
  for (int i = 0; i < sm->s->ncase; i++) csv_case(f, sm, i);
}

typedef struct job {
  writer_fn fn;
  const summary *sm;
} job;

static void fill(FILE *f, const void *user) {
  const job *j = user;
  j->fn(f, j->sm);
}

static int write_file(const char *dir, const char *name, writer_fn fn, const summary *sm, char *err,
                      size_t errlen) {
  char path[HD_PATH_MAX * 2];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  job j = {fn, sm};
  if (app_replace_file(path, fill, &j) == 0) return 0;
  snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
  return -1;
}

static void report(FILE *f, const summary *sm) {
  const app_sweep *s = sm->s;
  fprintf(f, "sweep %s: %d cases: %d finished, %d failed, %d not run\n", s->name, s->ncase, sm->nok,
          sm->nfailed, sm->nmissing);
  for (int i = 0; i < s->ncase; i++) {
    if (sm->status[i] == ST_OK) continue;
    char label[512];
    app_sweep_case_label(&s->cases[i], label, sizeof label);
    fprintf(f, "  case %d (%s): %s\n", s->cases[i].id, label,
            sm->status[i] == ST_FAILED ? sm->res[i].message : "not run yet");
  }
  if (!s->lifetime) return;
  if (!sm->complete) {
    fprintf(f, "lifetime: not computed: cases of non-zero probability did not finish\n");
    return;
  }
  fprintf(f, "lifetime %g years", s->years);
  if (s->weibull)
    fprintf(f, ", Weibull k %g, mean %g m/s (scale %.4f m/s)", s->weibull_k, s->weibull_mean, s->weibull_c);
  fprintf(f, "; the cases cover %.2f %% of the time\n", 100 * sm->pcover);
  if (s->power >= 0) {
    if (sm->aep_note[0]) fprintf(f, "  AEP: not computed: %s\n", sm->aep_note);
    else fprintf(f, "  AEP %.6g MWh (mean %s)\n", sm->aep, s->channel[s->power].name);
  }
  for (int c = 0; c < s->nchannel; c++)
    for (int j = 0; j < s->channel[c].nwohler; j++)
      fprintf(f, "  %s DEL m=%g: %.6g %s over %.4g equivalent cycles\n", s->channel[c].name,
              s->channel[c].wohler[j], sm->life_del[DEL_AT(sm, c, j)], sm->unit[c], sm->neq_life);
}

static void summary_free(summary *sm) {
  for (int i = 0; sm->res && i < sm->s->ncase; i++) app_record_free(&sm->res[i]);
  free(sm->res);
  free(sm->status);
  free(sm->p);
  free(sm->keys);
  free(sm->unit);
  free(sm->life_del);
  free(sm->group_del);
}

int app_sweep_summary(const app_sweep *s, char *const *records, const char *outdir, FILE *out, char *err,
                      size_t errlen) {
  summary sm;
  memset(&sm, 0, sizeof sm);
  sm.s = s;
  int n = s->ncase ? s->ncase : 1;
  sm.res = calloc((size_t)n, sizeof *sm.res);
  sm.status = calloc((size_t)n, sizeof *sm.status);
  sm.p = calloc((size_t)n, sizeof *sm.p);
  sm.unit = calloc((size_t)(s->nchannel ? s->nchannel : 1), sizeof *sm.unit);
  int rc = (!sm.res || !sm.status || !sm.p || !sm.unit || collect_keys(&sm)) ? -1 : 0;
  if (rc) snprintf(err, errlen, "out of memory");
  if (!rc) rc = app_sweep_probabilities(s, sm.p, err, errlen);
  if (!rc) {
    read_records(&sm, records);
    if ((rc = lifetime(&sm))) snprintf(err, errlen, "out of memory");
  }
  if (!rc) rc = write_file(outdir, "summary.csv", write_summary_csv, &sm, err, errlen);
  if (!rc) rc = write_file(outdir, "summary.json", write_json, &sm, err, errlen);
  if (!rc) rc = write_file(outdir, "groups.csv", write_groups_csv, &sm, err, errlen);
  if (!rc && s->lifetime) rc = write_file(outdir, "lifetime.csv", write_lifetime_csv, &sm, err, errlen);
  if (!rc && out) report(out, &sm);
  int unfinished = sm.nfailed + sm.nmissing;
  summary_free(&sm);
  return rc ? -1 : unfinished;
}
