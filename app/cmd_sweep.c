/* `hydrode sweep`: load-case sweeps (docs/sweeps.md).
 *
 *   hydrode sweep SWEEP.yaml -o DIR [--jobs N]    the cases on this machine
 *   mpirun -n N hydrode sweep SWEEP.yaml -o DIR   across MPI ranks
 *   hydrode sweep SWEEP.yaml --list [-o DIR]      the cases, one a line
 *   hydrode sweep SWEEP.yaml --case ID -o DIR     one case (batch job arrays)
 *   hydrode sweep --collect DIR [SWEEP.yaml]      the summary of what finished */
#define _XOPEN_SOURCE 700 /* realpath */

#include "app/cli.h"
#include "app/fileio.h"
#include "app/sweep.h"
#include "app/sweep_record.h"
#include "app/sweep_run.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <signal.h>
#include <unistd.h>

static void usage(FILE *f) {
  fprintf(f,
          "usage: hydrode sweep SWEEP.yaml -o DIR [--jobs N] [--set KEY=VALUE]... [--force] [-q]\n"
          "       mpirun -n N hydrode sweep SWEEP.yaml -o DIR [...]\n"
          "       hydrode sweep SWEEP.yaml --list [-o DIR]\n"
          "       hydrode sweep SWEEP.yaml --case ID -o DIR [--set KEY=VALUE]... [--force]\n"
          "       hydrode sweep --collect DIR [SWEEP.yaml]\n"
          "\n"
          "Runs the load cases of a sweep file (docs/sweeps.md): each case is the base scene with\n"
          "its overrides, its outputs in DIR/cases/ID/; statistics, DELs and lifetime loads in\n"
          "DIR/summary.csv, summary.json, groups.csv and lifetime.csv. A finished case is skipped\n"
          "when the sweep runs again; a failed one does not stop the others.\n"
          "  -o, --output DIR  the sweep's folder (required to run)\n"
          "  -j, --jobs N      cases at a time (default: the machine's cores; under MPI: per rank, 1)\n"
          "  --set KEY=VALUE   one more override for every case (after the sweep file's)\n"
          "  --list            print the cases: id, group, overrides (and their state with -o)\n"
          "  --case ID         run that case alone (e.g. sbatch --array) and stop\n"
          "  --collect DIR     build DIR's summary from the cases that finished\n"
          "  --force           run finished cases again\n"
          "  -q, --quiet       no progress, only failures and the summary\n"
          "exit status: 0 every case finished, 1 bad input, 3 some cases failed or did not run\n");
}

typedef struct opts {
  const char *sweep;
  const char *outdir;
  const char *collect;
  const char **sets;
  int nset;
  int jobs;       /* 0: default */
  int list, quiet, force;
  long case_id;   /* 0: all */
} opts;

static int bad(const char *what, const char *arg) {
  fprintf(stderr, "hydrode: sweep: %s '%s'\n\n", what, arg);
  usage(stderr);
  return APP_EXIT_INPUT;
}

static const char *value(int argc, char **argv, int *i) {
  const char *eq = strchr(argv[*i], '=');
  if (argv[*i][1] == '-' && eq) return eq + 1;
  return *i + 1 < argc ? argv[++*i] : NULL;
}

static int is_opt(const char *arg, const char *name) {
  size_t n = strlen(name);
  return !strncmp(arg, name, n) && (arg[n] == '\0' || arg[n] == '=');
}

static int parse(int argc, char **argv, opts *o) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v;
    char *end;
    if (!strcmp(a, "-o") || is_opt(a, "--output")) {
      if (!(v = value(argc, argv, &i))) return bad("option needs a directory:", a);
      o->outdir = v;
    } else if (!strcmp(a, "-j") || is_opt(a, "--jobs")) {
      if (!(v = value(argc, argv, &i))) return bad("option needs a number:", a);
      long n = strtol(v, &end, 10);
      if (*end || end == v || n < 1 || n > 4096) return bad("--jobs needs a count from 1 to 4096, got", v);
      o->jobs = (int)n;
    } else if (is_opt(a, "--set")) {
      if (!(v = value(argc, argv, &i)) || !strchr(v, '=')) return bad("--set needs KEY=VALUE, got", v ? v : a);
      o->sets[o->nset++] = v;
    } else if (is_opt(a, "--case")) {
      if (!(v = value(argc, argv, &i))) return bad("option needs a case id:", a);
      o->case_id = strtol(v, &end, 10);
      if (*end || end == v || o->case_id < 1) return bad("--case needs a case id (1, 2, ...), got", v);
    } else if (is_opt(a, "--collect")) {
      if (!(v = value(argc, argv, &i))) return bad("option needs a directory:", a);
      o->collect = v;
    } else if (!strcmp(a, "--list")) {
      o->list = 1;
    } else if (!strcmp(a, "--force")) {
      o->force = 1;
    } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
      o->quiet = 1;
    } else if (a[0] == '-' && a[1]) {
      return bad("unknown option", a);
    } else if (!o->sweep) {
      o->sweep = a;
    } else {
      return bad("unexpected argument", a);
    }
  }
  if ((o->list != 0) + (o->case_id != 0) + (o->collect != NULL) > 1)
    return bad("give one of --list, --case and --collect, got", o->list ? "--list" : "--case");
  if (!o->sweep && !o->collect) return bad("missing", "SWEEP.yaml");
  if (!o->list && !o->collect && !o->outdir) return bad("missing the output folder", "-o DIR");
  return APP_EXIT_OK;
}

/* ---- DIR/sweep.txt: which sweep this folder belongs to (for --collect) ---- */

typedef struct origin {
  const char *sweep;
  const char *const *sets;
  int nset;
} origin;

static void fill_origin(FILE *f, const void *user) {
  const origin *o = user;
  fprintf(f, "# hydrode sweep: the sweep file and --set values of this folder (hydrode sweep --collect reads it)\n");
  fprintf(f, "sweep %s\n", o->sweep);
  for (int i = 0; i < o->nset; i++) fprintf(f, "set %s\n", o->sets[i]);
}

/* Array jobs write it at the same time, the same text: any one wins. */
static void write_origin(const char *dir, const char *sweep, const char *const *sets, int nset) {
  char path[PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/sweep.txt", dir);
  origin o = {sweep, sets, nset};
  if (app_replace_file(path, fill_origin, &o))
    fprintf(stderr, "hydrode: %s: cannot write: %s\n", path, strerror(errno));
}

/* Reads DIR/sweep.txt into *sweep (allocated) and sets (allocated strings). */
static int read_origin(const char *dir, char **sweep, opts *o) {
  char path[PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/sweep.txt", dir);
  char *text = app_read_file(path, NULL);
  if (!text) {
    fprintf(stderr, "hydrode: %s: cannot read (%s): is %s a sweep's folder? Name the sweep file too: "
            "hydrode sweep --collect %s SWEEP.yaml\n", path, strerror(errno), dir, dir);
    return -1;
  }
  *sweep = NULL;
  for (char *line = text, *next; line && *line; line = next) {
    next = strchr(line, '\n');
    if (next) *next++ = '\0';
    if (!strncmp(line, "sweep ", 6) && !*sweep) *sweep = strdup(line + 6);
    else if (!strncmp(line, "set ", 4)) o->sets[o->nset++] = strdup(line + 4);
  }
  free(text);
  if (!*sweep) fprintf(stderr, "hydrode: %s: names no sweep file\n", path);
  return *sweep ? 0 : -1;
}

/* ---- the modes ---------------------------------------------------------- */

static int list_cases(const app_sweep *s, const char *outdir) {
  for (int i = 0; i < s->ncase; i++) {
    const app_sweep_case *c = &s->cases[i];
    char label[2048];
    app_sweep_case_label(c, label, sizeof label);
    printf("%d\t%s\t%s", c->id, s->group[c->group].name, label);
    if (outdir) {
      char casedir[HD_PATH_MAX * 2], hash[17], err[512], msg[1024];
      app_sweep_case_dir(s, outdir, i, casedir, sizeof casedir);
      const char *state = "pending";
      if (app_sweep_case_hash(s, i, hash, err, sizeof err) == 0) {
        if (app_sweep_case_is_done(casedir, hash)) {
          state = "finished";
        } else {
          char path[HD_PATH_MAX * 2 + 16];
          snprintf(path, sizeof path, "%s/result.json", casedir);
          char *text = app_read_file(path, NULL);
          app_record_message(text, msg, sizeof msg);
          if (text && strstr(text, hash) && msg[0]) state = "failed";
          free(text);
        }
      }
      printf("\t%s", state);
    }
    printf("\n");
  }
  return APP_EXIT_OK;
}

/* Under a pool, die with the pool: a killed sweep leaves no case running. */
static void follow_parent(void) {
  const char *v = getenv("HYDRODE_SWEEP_PARENT");
  if (!v) return;
  long parent = strtol(v, NULL, 10);
  if (parent <= 1 || (long)getppid() != parent) return;
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if ((long)getppid() != parent) _exit(APP_EXIT_INPUT); /* it died before the call */
}

static int run_one(const app_sweep *s, const opts *o) {
  int index = -1;
  for (int i = 0; i < s->ncase; i++)
    if (s->cases[i].id == o->case_id) index = i;
  if (index < 0) {
    fprintf(stderr, "hydrode: %s: no case %ld (the sweep has cases 1 to %d)\n", s->path, o->case_id, s->ncase);
    return APP_EXIT_INPUT;
  }
  follow_parent();
  if (app_mkdirs(o->outdir)) {
    fprintf(stderr, "hydrode: %s: cannot create: %s\n", o->outdir, strerror(errno));
    return APP_EXIT_INPUT;
  }
  write_origin(o->outdir, s->path, o->sets, o->nset);
  return app_sweep_case_run(s, index, o->outdir, o->quiet, o->force);
}

static int collect(const app_sweep *s, const char *dir) {
  char *hashes = malloc((size_t)(s->ncase ? s->ncase : 1) * 17);
  char **records = calloc((size_t)(s->ncase ? s->ncase : 1), sizeof *records);
  char err[1024];
  int pending = 0, left = -1;
  if (!hashes || !records) {
    fprintf(stderr, "hydrode: out of memory\n");
  } else if (app_sweep_plan(s, dir, 0, hashes, records, &pending, err, sizeof err)) {
    fprintf(stderr, "hydrode: %s\n", err);
  } else {
    /* cases that failed (with this hash) are listed with their message */
    for (int i = 0; i < s->ncase; i++) {
      if (records[i]) continue;
      char casedir[HD_PATH_MAX * 2], path[HD_PATH_MAX * 2 + 16];
      app_sweep_case_dir(s, dir, i, casedir, sizeof casedir);
      snprintf(path, sizeof path, "%s/result.json", casedir);
      char *text = app_read_file(path, NULL);
      char want[40];
      snprintf(want, sizeof want, "\"hash\": \"%s\"", hashes + 17 * i);
      if (text && strstr(text, want)) records[i] = text;
      else free(text);
    }
    left = app_sweep_finish(s, dir, records);
  }
  for (int i = 0; records && i < s->ncase; i++) free(records[i]);
  free(records);
  free(hashes);
  return left;
}

static int run_all(const app_sweep *s, const opts *o) {
  if (app_mkdirs(o->outdir)) {
    fprintf(stderr, "hydrode: %s: cannot create: %s\n", o->outdir, strerror(errno));
    return -1;
  }
  write_origin(o->outdir, s->path, o->sets, o->nset);
  if (app_sweep_mpi_launched()) return app_sweep_run_mpi(s, o->outdir, o->sets, o->nset, o->jobs ? o->jobs : 1, o->quiet, o->force);
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  int jobs = o->jobs ? o->jobs : (ncpu > 0 ? (int)ncpu : 1);
  return app_sweep_run_local(s, o->outdir, o->sets, o->nset, jobs, o->quiet, o->force);
}

int app_cmd_sweep(int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      usage(stdout);
      return APP_EXIT_OK;
    }
  opts o = {0};
  /* argc bounds the --set values; sweep.txt adds at most as many as lines */
  o.sets = calloc((size_t)argc + 4096, sizeof *o.sets);
  if (!o.sets) return APP_EXIT_INPUT;
  int code = parse(argc, argv, &o);
  char *origin = NULL;
  int nset_cmd = o.nset;
  if (code == APP_EXIT_OK && o.collect && !o.sweep) {
    if (read_origin(o.collect, &origin, &o)) code = APP_EXIT_INPUT;
    o.sweep = origin;
  }
  /* The sweep file by its absolute path: children, ranks and --collect then
   * name it, and every message, the same way. */
  char full[PATH_MAX];
  if (code == APP_EXIT_OK && !realpath(o.sweep, full)) {
    fprintf(stderr, "hydrode: %s: cannot open: %s\n", o.sweep, strerror(errno));
    code = APP_EXIT_INPUT;
  }
  app_sweep *s = NULL;
  if (code == APP_EXIT_OK) {
    char err[2048];
    s = app_sweep_load(full, o.sets, o.nset, err, sizeof err);
    if (!s) {
      fprintf(stderr, "hydrode: %s\n", err);
      code = APP_EXIT_INPUT;
    }
  }
  if (code == APP_EXIT_OK) {
    int left = 0;
    if (o.list) code = list_cases(s, o.outdir);
    else if (o.case_id) code = run_one(s, &o);
    else left = o.collect ? collect(s, o.collect) : run_all(s, &o);
    if (left < 0) code = APP_EXIT_INPUT;
    else if (left > 0) code = APP_EXIT_CASES;
  }
  app_sweep_free(s);
  for (int i = nset_cmd; i < o.nset; i++) free((char *)o.sets[i]);
  free(o.sets);
  free(origin);
  return code;
}
