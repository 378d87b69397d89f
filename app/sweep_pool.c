/* Case processes and the progress line across cases (see sweep_run.h). */
#define _GNU_SOURCE /* sigabbrev_np */

#include "app/sweep_run.h"

#include "app/progress.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

int app_pool_init(app_pool *p, const app_sweep *s, const char *outdir, const char *const *sets, int nset,
                  int nslot, char *err, size_t errlen) {
  memset(p, 0, sizeof *p);
  p->s = s;
  p->outdir = outdir;
  p->sets = sets;
  p->nset = nset;
  p->nslot = nslot > 0 ? nslot : 1;
  ssize_t n = readlink("/proc/self/exe", p->exe, sizeof p->exe - 1);
  if (n <= 0) {
    snprintf(err, errlen, "cannot find this program's path (/proc/self/exe): %s", strerror(errno));
    return -1;
  }
  p->exe[n] = '\0';
  int nenv = 0;
  while (environ[nenv]) nenv++;
  p->pid = calloc((size_t)p->nslot, sizeof *p->pid);
  p->index = calloc((size_t)p->nslot, sizeof *p->index);
  p->envp = calloc((size_t)nenv + 2, sizeof *p->envp);
  char *parent = malloc(64);
  if (!p->pid || !p->index || !p->envp || !parent) {
    free(parent);
    app_pool_free(p);
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  int k = 0;
  for (int i = 0; i < nenv; i++)
    if (strncmp(environ[i], "HYDRODE_SWEEP_PARENT=", 21)) p->envp[k++] = environ[i];
  snprintf(parent, 64, "HYDRODE_SWEEP_PARENT=%ld", (long)getpid());
  p->envp[k++] = parent; /* the last entry is the one this pool owns */
  p->envp[k] = NULL;
  return 0;
}

void app_pool_free(app_pool *p) {
  if (p->envp) {
    int k = 0;
    while (p->envp[k]) k++;
    if (k > 0) free(p->envp[k - 1]);
  }
  free(p->envp);
  free(p->pid);
  free(p->index);
  p->envp = NULL;
  p->pid = p->index = NULL;
}

int app_pool_start(app_pool *p, int index, char *err, size_t errlen) {
  int slot = 0;
  while (slot < p->nslot && p->pid[slot]) slot++;
  if (slot == p->nslot) {
    snprintf(err, errlen, "no free slot");
    return -1;
  }
  char casedir[HD_PATH_MAX * 2], log[HD_PATH_MAX * 2 + 16], id[32];
  app_sweep_case_dir(p->s, p->outdir, index, casedir, sizeof casedir);
  if (app_mkdirs(casedir)) {
    snprintf(err, errlen, "%s: cannot create: %s", casedir, strerror(errno));
    return -1;
  }
  snprintf(log, sizeof log, "%s/log.txt", casedir);
  snprintf(id, sizeof id, "%d", p->s->cases[index].id);
  int argc = 0;
  char **argv = calloc((size_t)(8 + 2 * p->nset), sizeof *argv);
  if (!argv) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  /* posix_spawn takes char *const argv[]: the strings are not changed. */
  argv[argc++] = p->exe;
  argv[argc++] = (char *)"sweep";
  argv[argc++] = (char *)p->s->path;
  argv[argc++] = (char *)"--case";
  argv[argc++] = id;
  argv[argc++] = (char *)"-o";
  argv[argc++] = (char *)p->outdir;
  for (int i = 0; i < p->nset; i++) {
    argv[argc++] = (char *)"--set";
    argv[argc++] = (char *)p->sets[i];
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid;
  int rc = posix_spawn(&pid, p->exe, &fa, NULL, argv, p->envp);
  posix_spawn_file_actions_destroy(&fa);
  free(argv);
  if (rc != 0) {
    snprintf(err, errlen, "cannot start case %s: %s", id, strerror(rc));
    return -1;
  }
  p->pid[slot] = (int)pid;
  p->index[slot] = index;
  p->nrunning++;
  return 0;
}

static void describe(int st, char *why, size_t cap) {
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0)
    why[0] = '\0';
  else if (WIFEXITED(st))
    snprintf(why, cap, "exited with status %d", WEXITSTATUS(st));
  else if (WIFSIGNALED(st))
    snprintf(why, cap, "killed by signal %d (SIG%s)", WTERMSIG(st),
             sigabbrev_np(WTERMSIG(st)) ? sigabbrev_np(WTERMSIG(st)) : "?");
  else
    snprintf(why, cap, "ended abnormally");
}

int app_pool_reap(app_pool *p, int block, int *index, char *why, size_t cap) {
  while (p->nrunning > 0) {
    for (int slot = 0; slot < p->nslot; slot++) {
      if (!p->pid[slot]) continue;
      int st = 0;
      pid_t r = waitpid((pid_t)p->pid[slot], &st, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) continue;
      if (r < 0) st = 0x7f00; /* lost: counts as exit status 127 */
      describe(st, why, cap);
      *index = p->index[slot];
      p->pid[slot] = 0;
      p->nrunning--;
      return 1;
    }
    if (!block) return 0;
    /* Poll rather than wait(-1): an MPI library may have children of its own. */
    struct timespec ts = {0, 20 * 1000 * 1000};
    nanosleep(&ts, NULL);
  }
  return 0;
}

/* ---- progress ---------------------------------------------------------------- */

void app_case_progress_begin(app_case_progress *g, int total, int skipped, int quiet) {
  memset(g, 0, sizeof *g);
  g->tty = !quiet && isatty(STDERR_FILENO);
  g->quiet = quiet;
  g->total = total;
  g->skipped = skipped;
  g->t0 = app_wall_now();
  if (!quiet)
    fprintf(stderr, "hydrode: sweep: %d cases, %d finished before, %d to run\n", total, skipped, total - skipped);
}

void app_case_progress_tick(app_case_progress *g) {
  if (g->tty && app_wall_now() - g->drawn >= 1.0) app_case_progress_draw(g);
}

void app_case_progress_draw(app_case_progress *g) {
  if (!g->tty) return;
  g->drawn = app_wall_now();
  enum { W = 30 };
  int n = g->skipped + g->done + g->failed;
  int fill = g->total ? (int)((double)n / g->total * W + 0.5) : W;
  char bar[W + 1];
  for (int i = 0; i < W; i++) bar[i] = i < fill ? '#' : '.';
  bar[W] = '\0';
  fprintf(stderr, "\r[%s] %d/%d cases  %d running  %d failed  %.0f s\033[K", bar, n, g->total, g->running,
          g->failed, app_wall_now() - g->t0);
  fflush(stderr);
}

void app_case_progress_case(app_case_progress *g, const app_sweep *s, int index, const char *msg) {
  int failed = msg && msg[0];
  if (failed) g->failed++;
  else g->done++;
  if (g->quiet && !failed) return;
  char label[512];
  app_sweep_case_label(&s->cases[index], label, sizeof label);
  if (g->tty) fputs("\r\033[K", stderr);
  if (failed)
    fprintf(stderr, "hydrode: case %d (%s) failed: %s\n", s->cases[index].id, label, msg);
  else if (!g->tty)
    fprintf(stderr, "hydrode: case %d (%s): finished, %d/%d\n", s->cases[index].id, label,
            g->skipped + g->done + g->failed, g->total);
  app_case_progress_draw(g);
}

void app_case_progress_end(app_case_progress *g) {
  if (g->tty) fputs("\r\033[K", stderr);
  if (!g->quiet)
    fprintf(stderr, "hydrode: sweep: %d cases run in %.1f s wall (%d failed)\n", g->done + g->failed,
            app_wall_now() - g->t0, g->failed);
}
