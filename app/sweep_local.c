/* A sweep's cases on this machine's cores (see sweep_run.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep_run.h"

#include "app/sweep_summary.h"
#include "app/sweep_record.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int app_sweep_plan(const app_sweep *s, const char *outdir, int force, char *hashes, char **records,
                   int *npending, char *err, size_t errlen) {
  *npending = 0;
  for (int i = 0; i < s->ncase; i++) {
    char casedir[HD_PATH_MAX * 2], *hash = hashes + 17 * i;
    records[i] = NULL;
    if (app_sweep_case_hash(s, i, hash, err, errlen)) return -1;
    app_sweep_case_dir(s, outdir, i, casedir, sizeof casedir);
    if (!force && app_sweep_case_is_done(casedir, hash)) {
      /* the outcome of a finished case is its result.json */
      records[i] = app_sweep_case_outcome(s, i, outdir, hash, "");
      if (records[i]) continue;
    }
    (*npending)++;
  }
  return 0;
}

/* Ends the run: the summary from every case's record, and what it says. */
int app_sweep_finish(const app_sweep *s, const char *outdir, char *const *records) {
  char err[1024];
  int left = app_sweep_summary(s, records, outdir, stdout, err, sizeof err);
  if (left < 0) fprintf(stderr, "hydrode: %s\n", err);
  else fprintf(stderr, "hydrode: summary in %s/summary.csv and summary.json\n", outdir);
  return left;
}

int app_sweep_run_local(const app_sweep *s, const char *outdir, const char *const *sets, int nset, int jobs,
                        int quiet, int force) {
  char err[1024];
  char *hashes = malloc((size_t)(s->ncase ? s->ncase : 1) * 17);
  char **records = calloc((size_t)(s->ncase ? s->ncase : 1), sizeof *records);
  app_pool pool;
  int pending = 0, rc = 0;
  if (!hashes || !records) {
    fprintf(stderr, "hydrode: out of memory\n");
    free(hashes);
    free(records);
    return -1;
  }
  if (app_sweep_plan(s, outdir, force, hashes, records, &pending, err, sizeof err) ||
      app_pool_init(&pool, s, outdir, sets, nset, jobs, err, sizeof err)) {
    fprintf(stderr, "hydrode: %s\n", err);
    rc = -1;
  }
  if (rc == 0) {
    app_case_progress g;
    app_case_progress_begin(&g, s->ncase, s->ncase - pending, quiet);
    int next = 0;
    for (;;) {
      while (pool.nrunning < pool.nslot && next < s->ncase) {
        int i = next++;
        if (records[i]) continue; /* finished before */
        if (app_pool_start(&pool, i, err, sizeof err)) {
          records[i] = app_sweep_case_outcome(s, i, outdir, hashes + 17 * i, err);
          app_case_progress_case(&g, s, i, err);
          continue;
        }
        g.running = pool.nrunning;
        app_case_progress_draw(&g);
      }
      int i;
      char why[256], msg[1024];
      if (!app_pool_reap(&pool, 0, &i, why, sizeof why)) {
        if (pool.nrunning == 0) break;
        /* nothing ended: the bar's clock goes on while long cases run */
        struct timespec ts = {0, 50 * 1000 * 1000};
        nanosleep(&ts, NULL);
        app_case_progress_tick(&g);
        continue;
      }
      records[i] = app_sweep_case_outcome(s, i, outdir, hashes + 17 * i, why);
      g.running = pool.nrunning;
      app_record_message(records[i], msg, sizeof msg);
      app_case_progress_case(&g, s, i, msg);
    }
    app_case_progress_end(&g);
    app_pool_free(&pool);
    rc = app_sweep_finish(s, outdir, records);
  }
  for (int i = 0; i < s->ncase; i++) free(records[i]);
  free(records);
  free(hashes);
  return rc;
}
