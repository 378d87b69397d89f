/* hydrode CLI — running sweep cases: one case in this process (the
 * `--case ID` path, which every runner ends in), its folder, hash and
 * completion marker; the pool of case processes on this machine; MPI.
 *
 * Every case runs as `hydrode sweep SWEEP --case ID -o DIR` — typed by a
 * batch scheduler, or started as a child process by the local pool or by
 * an MPI rank. A case that crashes, aborts, leaks or loads a DISCON library
 * with global state takes only its own process down, and every way of
 * running a sweep executes the same code for a case, so their results
 * agree bit for bit.
 *
 * DIR/cases/NNNN/ holds the scene's output files, log.txt (the case's
 * messages, from a pool), overrides.txt, result.json (app/sweep_record.h)
 * and `done`: "hydrode sweep case ID\nhash HASH\n", written last. A case
 * counts as finished when `done` and result.json carry the hash the sweep
 * computes for it now (scene file text, overrides, statistics settings). */
#ifndef HYDRODE_APP_SWEEP_RUN_H
#define HYDRODE_APP_SWEEP_RUN_H

#include <stddef.h>

#include "app/fileio.h"
#include "app/sweep.h"

/* DIR/cases/NNNN for case `index` (0-based), NNNN its id (at least 4 digits). */
void app_sweep_case_dir(const app_sweep *s, const char *outdir, int index, char *buf, size_t cap);

/* The case's hash as 16 hex digits (FNV-1a 64 over the hydrode version, the
 * scene file's bytes, the overrides in order and the statistics settings).
 * 0, or -1 with a message when the scene cannot be read. */
int app_sweep_case_hash(const app_sweep *s, int index, char hex[17], char *err, size_t errlen);

/* 1 when casedir holds a completion marker and an ok result for this hash. */
int app_sweep_case_is_done(const char *casedir, const char *hash);

/* Run case `index` here: outputs into its folder, then result.json and the
 * marker (a failure writes a failed result.json and no marker). A case
 * already finished is skipped unless `force`. An APP_EXIT_* code. */
int app_sweep_case_run(const app_sweep *s, int index, const char *outdir, int quiet, int force);

/* The record text of a case whose process has ended: its result.json when
 * it parses and carries `hash`, otherwise a failed record that says `why`
 * (the process's end: "killed by signal 9", ...) and is written to
 * result.json too. Caller frees. NULL when out of memory. */
char *app_sweep_case_outcome(const app_sweep *s, int index, const char *outdir, const char *hash,
                             const char *why);

/* ---- case processes (sweep_pool.c) ---- */

/* Child processes running `hydrode sweep SWEEP --case ID -o DIR [--set ...]`,
 * each with stdout and stderr in its case folder's log.txt and the
 * environment variable HYDRODE_SWEEP_PARENT naming this process (the child
 * then dies with it: killing a sweep kills its cases). */
typedef struct app_pool {
  const app_sweep *s;
  const char *outdir;
  const char *const *sets;   /* the command line's --set, passed on */
  int nset;
  int nslot;                 /* processes at a time */
  int *pid;                  /* per slot, 0 when free */
  int *index;                /* case of each slot */
  int nrunning;
  char exe[HD_PATH_MAX];     /* this program (/proc/self/exe) */
  char **envp;               /* environ + HYDRODE_SWEEP_PARENT (owned) */
} app_pool;

/* 0, or -1 with a message. */
int app_pool_init(app_pool *p, const app_sweep *s, const char *outdir, const char *const *sets, int nset,
                  int nslot, char *err, size_t errlen);

/* Start case `index` in a free slot (the caller checks nrunning < nslot).
 * 0, or -1 with a message. */
int app_pool_start(app_pool *p, int index, char *err, size_t errlen);

/* A case process that ended: 1 with its case in *index and how it ended in
 * why ("" for exit 0, else "exited with status N", "killed by signal N
 * (NAME)"); 0 when none has (block = 0) or none runs. block = 1 waits. */
int app_pool_reap(app_pool *p, int block, int *index, char *why, size_t cap);

void app_pool_free(app_pool *p);

/* One line on stderr across a sweep's cases: a bar redrawn in place on a
 * terminal, else a line per finished case. */
typedef struct app_case_progress {
  int tty;          /* 1: redraw a bar on stderr */
  int quiet;        /* 1: nothing but failures */
  int total;        /* cases in the sweep */
  int skipped;      /* finished before this run */
  int done, failed, running;
  double t0;        /* s, monotonic clock at the start */
  double drawn;     /* s, monotonic clock at the last redraw */
} app_case_progress;

void app_case_progress_begin(app_case_progress *g, int total, int skipped, int quiet);
/* A case ended; msg is its failure ("" when it finished). */
void app_case_progress_case(app_case_progress *g, const app_sweep *s, int index, const char *msg);
void app_case_progress_draw(app_case_progress *g);
/* Redraw when a second has passed since the last time (the clock moves). */
void app_case_progress_tick(app_case_progress *g);
void app_case_progress_end(app_case_progress *g);

/* ---- the runs (sweep_local.c, sweep_mpi.c) ---- */

/* For every case: its hash (hashes[17 * i]) and, when it finished before,
 * its record text (records[i], else NULL); *npending the rest. 0, or -1
 * with a message (the scene cannot be read). */
int app_sweep_plan(const app_sweep *s, const char *outdir, int force, char *hashes, char **records,
                   int *npending, char *err, size_t errlen);

/* Run the cases not finished yet on this machine, `jobs` at a time; then
 * the summary. The count of cases not finished, or -1 (reported). */
int app_sweep_run_local(const app_sweep *s, const char *outdir, const char *const *sets, int nset, int jobs,
                        int quiet, int force);

/* The summary from every case's record (records[i], NULL when none),
 * written into outdir and reported on stdout: the count of cases not
 * finished, or -1 (reported). */
int app_sweep_finish(const app_sweep *s, const char *outdir, char *const *records);

/* 1 when an MPI launcher started this process as one of several ranks. */
int app_sweep_mpi_launched(void);

/* The same across MPI ranks: rank 0 hands out the cases one at a time as
 * ranks ask (running `jobs` of them itself too), gathers the records and
 * writes the summary. The count of cases not finished on rank 0, 0 on the
 * other ranks, or -1 (reported). */
int app_sweep_run_mpi(const app_sweep *s, const char *outdir, const char *const *sets, int nset, int jobs,
                      int quiet, int force);

#endif
