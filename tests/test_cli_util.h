/* Running the hydrode binary (macro HD_CLI) from a test with both output
 * streams captured. Header-only, static. */
#ifndef HYDRODE_TESTS_TEST_CLI_UTIL_H
#define HYDRODE_TESTS_TEST_CLI_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

typedef struct cli_result {
  int code;  /* exit status, -1 if the binary did not exit normally */
  char *out; /* captured stdout, NUL-terminated, never NULL */
  char *err; /* captured stderr, never NULL */
} cli_result;

/* Whole file as a NUL-terminated string ("" when it cannot be read). */
static __attribute__((unused)) char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return calloc(1, 1);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc(n > 0 ? (size_t)n + 1 : 1);
  size_t got = (buf && n > 0) ? fread(buf, 1, (size_t)n, f) : 0;
  if (buf) buf[got] = '\0';
  fclose(f);
  return buf;
}

/* Runs `HD_CLI args` (args already quoted for the shell), capturing the
 * streams into files in `dir`. */
static __attribute__((unused)) cli_result run_cli(const char *dir, const char *args) {
  char cmd[16384], out[4200], err[4200];
  snprintf(out, sizeof out, "%s/stdout.txt", dir);
  snprintf(err, sizeof err, "%s/stderr.txt", dir);
  snprintf(cmd, sizeof cmd, "'%s' %s >'%s' 2>'%s'", HD_CLI, args, out, err);
  int st = system(cmd);
  cli_result r;
  r.code = (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

static __attribute__((unused)) void result_free(cli_result *r) {
  free(r->out);
  free(r->err);
}

#endif
