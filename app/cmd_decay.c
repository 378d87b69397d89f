/* `hydrode decay FILE.out --channel NAME`: read one channel of a .out file
 * (hydrode's tab-separated layout or OpenFAST's space-padded one) and report
 * the free-decay analysis of app/decay.h. */
#define _POSIX_C_SOURCE 200809L

#include "app/cli.h"
#include "app/decay.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The channel header must appear within this many lines (OpenFAST and
 * hydrode both put it on line 7). */
#define HEADER_SEARCH_LINES 64
#define LIST_MAX 12 /* channel names quoted in an "unknown channel" message */

typedef struct decay_cli {
  const char *file;
  const char *channel;
  int json;
  const char *k, *m, *cycles, *start, *offset; /* raw values, parsed once FILE is known */
} decay_cli;

typedef struct series {
  double *t, *x; /* s; unit of the channel */
  int n, cap;
  char name[128]; /* the channel's name as the file spells it */
  char unit[64];  /* its unit without the parentheses, "" if none */
} series;

static void decay_usage(FILE *f) {
  fprintf(f, "usage: hydrode decay FILE.out --channel NAME [--json] [--k K --m M]\n"
             "                     [--cycles N] [--start T] [--offset X]\n");
}

static int report(const char *file, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  app_report(file, msg);
  return APP_EXIT_INPUT;
}

static int ieq(const char *a, const char *b) {
  for (; *a && *b; a++, b++)
    if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
      return 0;
  return *a == *b;
}

/* Splits `line` in place: on tabs when it holds one (fields trimmed of
 * spaces, a trailing empty field dropped), otherwise on runs of blanks.
 * Returns the number of fields stored in *fields (grown as needed), or -1
 * when out of memory. */
static int split(char *line, char ***fields, int *cap) {
  size_t len = strlen(line);
  while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r'))
    line[--len] = '\0';
  int tabbed = strchr(line, '\t') != NULL;
  int n = 0;
  char *p = line;
  while (*p) {
    char *start, *end;
    if (tabbed) {
      /* the loop condition drops the empty field after a trailing tab */
      start = p;
      end = strchr(p, '\t');
      if (!end)
        end = p + strlen(p);
      p = *end ? end + 1 : end;
      while (start < end && isspace((unsigned char)*start))
        start++;
      while (end > start && isspace((unsigned char)end[-1]))
        end--;
      *end = '\0';
    } else {
      while (*p && isspace((unsigned char)*p))
        p++;
      if (!*p)
        break;
      start = p;
      while (*p && !isspace((unsigned char)*p))
        p++;
      end = p;
      if (*p)
        p++;
      *end = '\0';
    }
    if (n == *cap) {
      int nc = *cap ? 2 * *cap : 16;
      char **g = realloc(*fields, (size_t)nc * sizeof *g);
      if (!g)
        return -1;
      *fields = g;
      *cap = nc;
    }
    (*fields)[n++] = start;
  }
  return n;
}

static int push(series *s, double t, double x) {
  if (s->n == s->cap) {
    int nc = s->cap ? 2 * s->cap : 1024;
    double *t2 = realloc(s->t, (size_t)nc * sizeof *t2);
    if (!t2)
      return -1;
    s->t = t2;
    double *x2 = realloc(s->x, (size_t)nc * sizeof *x2);
    if (!x2)
      return -1;
    s->x = x2;
    s->cap = nc;
  }
  s->t[s->n] = t;
  s->x[s->n] = x;
  s->n++;
  return 0;
}

/* Lists the channel names after "unknown channel" so a typo is easy to fix. */
static int unknown_channel(const char *file, const char *name, char **names, int nname) {
  char list[1024] = "";
  size_t used = 0;
  int shown = 0;
  for (int i = 1; i < nname && shown < LIST_MAX; i++, shown++) {
    int w = snprintf(list + used, sizeof list - used, "%s%s", shown ? ", " : "", names[i]);
    if (w < 0 || (size_t)w >= sizeof list - used)
      break;
    used += (size_t)w;
  }
  if (nname - 1 > shown && used + 32 < sizeof list)
    snprintf(list + used, sizeof list - used, ", ... (%d in all)", nname - 1);
  return report(file, "unknown channel '%s'; available: %s", name, nname > 1 ? list : "(none)");
}

/* Reads Time and the named channel, skipping rows before t_start. */
static int read_series(const char *file, const char *channel, double t_start, series *s) {
  FILE *f = fopen(file, "r");
  if (!f)
    return report(file, "cannot open: %s", strerror(errno));
  int code = APP_EXIT_OK;
  char *line = NULL, *names_line = NULL;
  size_t linecap = 0;
  char **fields = NULL, **names = NULL;
  int fcap = 0, ncap = 0, nname = 0, col = -1;
  long lineno = 0;
  int state = 0; /* 0: looking for the header, 1: expecting units, 2: rows */
  while (getline(&line, &linecap, f) != -1) {
    lineno++;
    if (state == 0) {
      free(names_line);
      names_line = strdup(line);
      if (!names_line) {
        code = report(file, "out of memory");
        break;
      }
      nname = split(names_line, &names, &ncap);
      if (nname > 0 && ieq(names[0], "Time")) {
        state = 1;
        for (int i = 1; i < nname && col < 0; i++)
          if (ieq(names[i], channel)) {
            col = i;
            snprintf(s->name, sizeof s->name, "%s", names[i]);
          }
        if (col < 0) {
          code = unknown_channel(file, channel, names, nname);
          break;
        }
      } else if (lineno >= HEADER_SEARCH_LINES) {
        break;
      }
      continue;
    }
    int nf = split(line, &fields, &fcap);
    if (nf < 0) {
      code = report(file, "out of memory");
      break;
    }
    if (state == 1) {
      state = 2;
      if (nf > 0 && fields[0][0] == '(') {
        if (col < nf) {
          const char *u = fields[col];
          size_t ul = strlen(u);
          if (ul >= 2 && u[0] == '(' && u[ul - 1] == ')')
            snprintf(s->unit, sizeof s->unit, "%.*s", (int)(ul - 2), u + 1);
        }
        continue;
      }
      /* no units line: this is already a row */
    }
    if (nf == 0)
      continue;
    if (nf != nname) {
      code = report(file, "line %ld: %d values, expected %d", lineno, nf, nname);
      break;
    }
    double t, x;
    if (!app_parse_number(fields[0], &t) || !app_parse_number(fields[col], &x)) {
      code = report(file, "line %ld: bad number '%s'", lineno,
                    app_parse_number(fields[0], &t) ? fields[col] : fields[0]);
      break;
    }
    if (t < t_start)
      continue;
    if (push(s, t, x) != 0) {
      code = report(file, "out of memory");
      break;
    }
  }
  if (code == APP_EXIT_OK && ferror(f))
    code = report(file, "read error");
  if (code == APP_EXIT_OK && state == 0)
    code = report(file, "no channel header (a line starting with Time) in the first %d lines",
                  HEADER_SEARCH_LINES);
  free(line);
  free(names_line);
  free(fields);
  free(names);
  fclose(f);
  return code;
}

static int is_opt(const char *arg, const char *name) {
  size_t n = strlen(name);
  return strncmp(arg, name, n) == 0 && (arg[n] == '\0' || arg[n] == '=');
}

/* Parses argv[1..]; every value is kept raw and checked once FILE is known,
 * so that number errors can name the file like every other message. */
static int parse_args(int argc, char **argv, decay_cli *c) {
  static const char *const valued[] = {"--channel", "--k", "--m", "--cycles", "--start", "--offset"};
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (strcmp(arg, "--json") == 0) {
      c->json = 1;
      continue;
    }
    int which = -1;
    for (int j = 0; j < (int)(sizeof valued / sizeof valued[0]); j++)
      if (is_opt(arg, valued[j]))
        which = j;
    if (which >= 0) {
      size_t n = strlen(valued[which]);
      const char *v = arg[n] == '=' ? arg + n + 1 : (i + 1 < argc ? argv[++i] : NULL);
      if (!v) {
        fprintf(stderr, "hydrode: decay: option %s needs a value\n", arg);
        decay_usage(stderr);
        return APP_EXIT_INPUT;
      }
      const char **slot[] = {&c->channel, &c->k, &c->m, &c->cycles, &c->start, &c->offset};
      *slot[which] = v;
    } else if (arg[0] == '-' && arg[1] != '\0') {
      fprintf(stderr, "hydrode: decay: unknown option '%s'\n", arg);
      decay_usage(stderr);
      return APP_EXIT_INPUT;
    } else if (!c->file) {
      c->file = arg;
    } else {
      fprintf(stderr, "hydrode: decay: unexpected argument '%s'\n", arg);
      decay_usage(stderr);
      return APP_EXIT_INPUT;
    }
  }
  if (!c->file) {
    fprintf(stderr, "hydrode: decay: missing FILE.out\n");
    decay_usage(stderr);
    return APP_EXIT_INPUT;
  }
  return APP_EXIT_OK;
}

/* Parses an optional option value; 1 if given and valid, 0 if absent, -1
 * (reported) if malformed or out of range. */
static int opt_number(const char *file, const char *name, const char *s, double min, double *v) {
  if (!s)
    return 0;
  if (!app_parse_number(s, v)) {
    report(file, "%s: bad number '%s'", name, s);
    return -1;
  }
  if (!(*v >= min)) {
    report(file, "%s: must be >= %g, got '%s'", name, min, s);
    return -1;
  }
  return 1;
}

/* One table row: label, value, then an optional unit and note. */
static void row(const char *label, double v, const char *tail) {
  char num[32];
  snprintf(num, sizeof num, "%.7g", v);
  if (tail && tail[0])
    printf("  %-24s %-13s %s\n", label, num, tail);
  else
    printf("  %-24s %s\n", label, num);
}

static void print_table(const decay_cli *c, const series *s, const app_decay_opts *o,
                        const app_decay_result *r) {
  int has_unit = s->unit[0] && strcmp(s->unit, "-") != 0;
  char tail[160];
  printf("%s: %s%s%s%s, %d cycle%s, peaks from t = %.6g s to %.6g s (%d complete in the record)\n",
         c->file, s->name, has_unit ? " (" : "", has_unit ? s->unit : "", has_unit ? ")" : "",
         r->cycles, r->cycles == 1 ? "" : "s", r->t_first, r->t_last, r->npeak);
  snprintf(tail, sizeof tail, "%s%s(%s)", has_unit ? s->unit : "", has_unit ? "  " : "",
           o->have_offset ? "given" : "mean of the last two cycles");
  row("equilibrium offset", r->offset, tail);
  row("natural period T", r->period, "s  (damped, peak to peak)");
  row("log decrement delta", r->delta, NULL);
  row("damping ratio zeta", r->zeta, NULL);
  if (r->has_c_eq) {
    snprintf(tail, sizeof tail, "(k = %g, m = %g)", o->k, o->m);
    row("c_eq = 2 zeta sqrt(k m)", r->c_eq, tail);
  }
}

int app_cmd_decay(int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
      decay_usage(stdout);
      return APP_EXIT_OK;
    }
  decay_cli c = {0};
  int code = parse_args(argc, argv, &c);
  if (code != APP_EXIT_OK)
    return code;
  if (!c.channel)
    return report(c.file, "missing --channel NAME");

  app_decay_opts o = app_decay_default();
  double cycles = 0.0, start = -INFINITY;
  int has_k = opt_number(c.file, "--k", c.k, 0.0, &o.k);
  int has_m = opt_number(c.file, "--m", c.m, 0.0, &o.m);
  if (has_k < 0 || has_m < 0)
    return APP_EXIT_INPUT;
  if (has_k != has_m)
    return report(c.file, "--k and --m go together (c_eq = 2 zeta sqrt(k m))");
  if ((has_k && !(o.k > 0.0)) || (has_m && !(o.m > 0.0)))
    return report(c.file, "--k and --m must be > 0");
  int has_cycles = opt_number(c.file, "--cycles", c.cycles, 1.0, &cycles);
  if (has_cycles < 0)
    return APP_EXIT_INPUT;
  if (has_cycles && (cycles != floor(cycles) || cycles > 1e9))
    return report(c.file, "--cycles: need a whole number, got '%s'", c.cycles);
  o.max_cycles = has_cycles ? (int)cycles : 0;
  if (opt_number(c.file, "--start", c.start, -INFINITY, &start) < 0)
    return APP_EXIT_INPUT;
  int has_offset = opt_number(c.file, "--offset", c.offset, -INFINITY, &o.offset);
  if (has_offset < 0)
    return APP_EXIT_INPUT;
  o.have_offset = has_offset;

  series s = {0};
  code = read_series(c.file, c.channel, start, &s);
  if (code == APP_EXIT_OK) {
    app_decay_result r;
    char err[512];
    if (app_decay_analyse(s.t, s.x, s.n, &o, &r, err, sizeof err) != 0) {
      code = report(c.file, "%s: %s", c.channel, err);
    } else if (c.json) {
      printf("{\"period\": %.12g, \"delta\": %.12g, \"zeta\": %.12g, \"cycles\": %d", r.period,
             r.delta, r.zeta, r.cycles);
      if (r.has_c_eq)
        printf(", \"c_eq\": %.12g", r.c_eq);
      printf("}\n");
    } else {
      print_table(&c, &s, &o, &r);
    }
  }
  free(s.t);
  free(s.x);
  return code;
}
