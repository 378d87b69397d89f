/* A sweep across MPI ranks (see sweep_run.h). Built with MPI when CMake
 * finds it (HD_HAVE_MPI); without, a launch under mpirun is refused, since
 * every rank would run the whole sweep into the same folder.
 *
 * Rank 0 hands out cases one at a time: a rank asks with the record of the
 * case it finished (the text of its result.json, so rank 0 summarises the
 * same bytes a local run reads from the files), and gets the next case or
 * -1. Rank 0 runs `jobs` cases of its own between messages. A rank runs its
 * case as a child process like the local pool (app/sweep_pool.c), so a case
 * that crashes takes only itself down, not the rank and the whole job.
 * Waiting is done by polling with short sleeps: OpenMPI's blocking calls
 * spin, and a spinning rank would take a core from the cases. */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep_run.h"

#include "app/sweep_record.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static long env_long(const char *name) {
  const char *v = getenv(name);
  return v ? strtol(v, NULL, 10) : 0;
}

/* The number of tasks the launcher started, from the environment it sets
 * before main (OpenMPI's mpirun, MPICH's Hydra and PMI-1/2 launchers such
 * as srun --mpi=pmi2); 0 when it says nothing. */
static long launched_tasks(void) {
  long n = env_long("OMPI_COMM_WORLD_SIZE");
  return n > 0 ? n : env_long("PMI_SIZE");
}

/* A PMIx launcher (srun --mpi=pmix, OpenMPI's own mpirun) sets PMIX_RANK
 * but not always a size: MPI_Comm_size tells, after MPI_Init. */
int app_sweep_mpi_launched(void) { return launched_tasks() > 1 || getenv("PMIX_RANK") != NULL; }

#ifndef HD_HAVE_MPI

int app_sweep_run_mpi(const app_sweep *s, const char *outdir, const char *const *sets, int nset, int jobs,
                      int quiet, int force) {
  (void)outdir, (void)sets, (void)nset, (void)jobs, (void)quiet, (void)force;
  long rank = env_long("OMPI_COMM_WORLD_RANK");
  if (rank <= 0) rank = env_long("PMI_RANK");
  if (rank <= 0) rank = env_long("PMIX_RANK");
  if (rank == 0)
    fprintf(stderr, "hydrode: %s: this hydrode was built without MPI (install libopenmpi-dev and "
            "rebuild), so it cannot share a sweep among ranks; run it without mpirun (--jobs N), or "
            "as a batch array (--case ID)\n", s->path);
  return -1;
}

#else

#include <mpi.h>

enum { TAG_ASK = 1, TAG_WORK = 2 };

static void nap(void) {
  struct timespec ts = {0, 5 * 1000 * 1000};
  nanosleep(&ts, NULL);
}

/* A barrier that sleeps while it waits (see the top of the file). */
static void quiet_barrier(void) {
  MPI_Request rq;
  int done = 0;
  MPI_Ibarrier(MPI_COMM_WORLD, &rq);
  for (MPI_Test(&rq, &done, MPI_STATUS_IGNORE); !done; MPI_Test(&rq, &done, MPI_STATUS_IGNORE)) nap();
}

/* "INDEX\n" followed by the record text (or nothing). */
static void ask(int index, const char *record) {
  size_t n = record ? strlen(record) : 0;
  char *buf = malloc(n + 32);
  if (!buf) MPI_Abort(MPI_COMM_WORLD, 1);
  int len = snprintf(buf, 32, "%d\n", index);
  if (n) memcpy(buf + len, record, n);
  MPI_Send(buf, len + (int)n, MPI_CHAR, 0, TAG_ASK, MPI_COMM_WORLD);
  free(buf);
}

static int worker(const app_sweep *s, const char *outdir, const char *const *sets, int nset) {
  app_pool pool;
  char err[1024];
  if (app_pool_init(&pool, s, outdir, sets, nset, 1, err, sizeof err)) {
    fprintf(stderr, "hydrode: %s\n", err);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  int last = -1;
  char *record = NULL;
  for (;;) {
    ask(last, record);
    free(record);
    record = NULL;
    int index = -1;
    MPI_Recv(&index, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) break;
    char hash[17] = "0000000000000000", why[256] = "";
    if (app_sweep_case_hash(s, index, hash, err, sizeof err)) snprintf(why, sizeof why, "%s", err);
    else if (app_pool_start(&pool, index, err, sizeof err)) snprintf(why, sizeof why, "%s", err);
    else {
      int i;
      app_pool_reap(&pool, 1, &i, why, sizeof why);
    }
    record = app_sweep_case_outcome(s, index, outdir, hash, why);
    last = index;
  }
  app_pool_free(&pool);
  return 0;
}

typedef struct coordinator {
  const app_sweep *s;
  const char *outdir;
  char *hashes;
  char **records;
  int next;           /* next case index to look at */
  app_case_progress g;
} coordinator;

/* The next case that has no record yet, or -1. */
static int next_case(coordinator *c) {
  while (c->next < c->s->ncase && c->records[c->next]) c->next++;
  return c->next < c->s->ncase ? c->next++ : -1;
}

static void take(coordinator *c, int index, char *record) {
  char msg[1024];
  free(c->records[index]);
  c->records[index] = record;
  app_record_message(record, msg, sizeof msg);
  app_case_progress_case(&c->g, c->s, index, msg);
}

/* One message of a rank: the record of what it ran, then its next case. */
static int serve(coordinator *c, int *active) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, TAG_ASK, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return 0;
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  char *buf = malloc((size_t)n + 1);
  if (!buf) MPI_Abort(MPI_COMM_WORLD, 1);
  MPI_Recv(buf, n, MPI_CHAR, st.MPI_SOURCE, TAG_ASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  buf[n] = '\0';
  char *text = strchr(buf, '\n');
  int index = (int)strtol(buf, NULL, 10);
  if (index >= 0 && index < c->s->ncase && text) {
    c->g.running--;
    take(c, index, strdup(text + 1));
  }
  free(buf);
  int work = next_case(c);
  MPI_Send(&work, 1, MPI_INT, st.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
  if (work < 0) (*active)--;
  else c->g.running++;
  app_case_progress_draw(&c->g);
  return 1;
}

static int coordinate(const app_sweep *s, const char *outdir, const char *const *sets, int nset, int jobs,
                      int quiet, int force, int size) {
  char err[1024];
  coordinator c = {s, outdir, NULL, NULL, 0, {0}};
  c.hashes = malloc((size_t)(s->ncase ? s->ncase : 1) * 17);
  c.records = calloc((size_t)(s->ncase ? s->ncase : 1), sizeof *c.records);
  if (!c.hashes || !c.records) MPI_Abort(MPI_COMM_WORLD, 1);
  int pending = 0;
  app_pool pool;
  if (app_sweep_plan(s, outdir, force, c.hashes, c.records, &pending, err, sizeof err) ||
      app_pool_init(&pool, s, outdir, sets, nset, jobs, err, sizeof err)) {
    fprintf(stderr, "hydrode: %s\n", err);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  app_case_progress_begin(&c.g, s->ncase, s->ncase - pending, quiet);
  if (!quiet) fprintf(stderr, "hydrode: sweep: %d MPI ranks, %d case%s at a time on rank 0\n", size, jobs,
                      jobs == 1 ? "" : "s");
  int active = size - 1, local_done = 0;
  while (active > 0 || !local_done) {
    int busy = 0;
    while (!local_done && pool.nrunning < pool.nslot) {
      int i = next_case(&c);
      if (i < 0) break;
      if (app_pool_start(&pool, i, err, sizeof err)) take(&c, i, app_sweep_case_outcome(s, i, outdir, c.hashes + 17 * i, err));
      else c.g.running++;
      busy = 1;
    }
    int i;
    char why[256];
    while (app_pool_reap(&pool, 0, &i, why, sizeof why)) {
      c.g.running--;
      take(&c, i, app_sweep_case_outcome(s, i, outdir, c.hashes + 17 * i, why));
      busy = 1;
    }
    while (serve(&c, &active)) busy = 1;
    local_done = pool.nrunning == 0 && c.next >= s->ncase;
    if (!busy) {
      nap();
      app_case_progress_tick(&c.g);
    }
  }
  app_case_progress_end(&c.g);
  app_pool_free(&pool);
  int left = app_sweep_finish(s, outdir, c.records);
  for (int k = 0; k < s->ncase; k++) free(c.records[k]);
  free(c.records);
  free(c.hashes);
  return left;
}

int app_sweep_run_mpi(const app_sweep *s, const char *outdir, const char *const *sets, int nset, int jobs,
                      int quiet, int force) {
  int rank = 0, size = 1;
  MPI_Init(NULL, NULL);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (launched_tasks() > 0 && size != launched_tasks()) {
    /* N copies that each see a world of one would each run the whole
     * sweep into the same folder. */
    if (rank == 0)
      fprintf(stderr, "hydrode: %s: started as %ld tasks, but MPI sees %d: this MPI library does not "
              "work with the launcher (for srun try --mpi=pmix, or mpirun inside the allocation)\n",
              s->path, launched_tasks(), size);
    MPI_Finalize();
    return -1;
  }
  int left = rank == 0 ? coordinate(s, outdir, sets, nset, jobs, quiet, force, size)
                       : worker(s, outdir, sets, nset);
  quiet_barrier();
  MPI_Finalize();
  return left;
}

#endif
