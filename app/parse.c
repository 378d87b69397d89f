/* hydrode CLI — the number and list arguments every subcommand parses the
 * same way. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "app/cli.h"

int app_parse_number(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && errno != ERANGE && isfinite(*v);
}

/* One "start:step:end" range into out[cap]: its count or -1. */
static int parse_range(char *a, double *out, int cap) {
  char *b = strchr(a, ':'), *c;
  *b++ = '\0';
  if (!(c = strchr(b, ':'))) return -1;
  *c++ = '\0';
  double t0, dt, t1;
  if (!app_parse_number(a, &t0) || !app_parse_number(b, &dt) || !app_parse_number(c, &t1) ||
      !(dt > 0) || t1 < t0)
    return -1;
  double n = floor((t1 - t0) / dt + 1e-3) + 1;
  if (n > cap) return -1;
  for (int k = 0; k < (int)n; k++) out[k] = t0 + k * dt;
  return (int)n;
}

int app_parse_list(const char *text, double *out, int cap) {
  char buf[4096];
  if (strlen(text) >= sizeof buf) return -1;
  strcpy(buf, text);
  int n = 0;
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    if (strchr(tok, ':')) {
      int m = parse_range(tok, out + n, cap - n);
      if (m < 0) return -1;
      n += m;
      continue;
    }
    double v;
    if (n == cap || !app_parse_number(tok, &v)) return -1;
    out[n++] = v;
  }
  return n > 0 ? n : -1;
}

int app_is_mesh_file(const char *path) {
  size_t n = strlen(path);
  return n > 4 && (strcasecmp(path + n - 4, ".gdf") == 0 || strcasecmp(path + n - 4, ".stl") == 0);
}
