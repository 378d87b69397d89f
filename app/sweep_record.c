/* Case records (see sweep_record.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep_record.h"

#include "app/fileio.h"
#include "app/json.h"
#include "plugin/scene_yaml.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void number_field(FILE *f, const char *key, double v) {
  fprintf(f, ", \"%s\": ", key);
  app_json_number(f, v);
}

static void write_channel(FILE *f, const app_channel_result *c) {
  fputs("    {\"name\": ", f);
  app_json_string(f, c->name);
  fputs(", \"unit\": ", f);
  app_json_string(f, c->unit);
  fprintf(f, ", \"n\": %ld", c->st.n);
  number_field(f, "mean", c->st.mean);
  number_field(f, "std", c->st.std);
  number_field(f, "min", c->st.min);
  number_field(f, "max", c->st.max);
  number_field(f, "skewness", c->st.skewness);
  number_field(f, "kurtosis", c->st.kurtosis);
  number_field(f, "tmin", c->st.tmin);
  number_field(f, "tmax", c->st.tmax);
  fputs(", \"wohler\": [", f);
  for (int i = 0; i < c->ndel; i++) {
    if (i) fputs(", ", f);
    app_json_number(f, c->wohler[i]);
  }
  fputs("], \"del\": [", f);
  for (int i = 0; i < c->ndel; i++) {
    if (i) fputs(", ", f);
    app_json_number(f, c->del[i]);
  }
  fputs("]}", f);
}

static void fill_record(FILE *f, const void *user) {
  const app_case_result *r = user;
  fprintf(f, "{\"id\": %d, \"hash\": \"%s\", \"status\": \"%s\", \"message\": ", r->id, r->hash,
          r->ok ? "ok" : "failed");
  app_json_string(f, r->message);
  number_field(f, "window", r->window);
  number_field(f, "neq", r->neq);
  fputs(",\n  \"channels\": [", f);
  for (int i = 0; i < r->nchannel; i++) {
    fputs(i ? ",\n" : "\n", f);
    write_channel(f, &r->channel[i]);
  }
  fputs("]}\n", f);
}

int app_record_write(const char *path, const app_case_result *r) {
  return app_replace_file(path, fill_record, r);
}

/* ---- reading ------------------------------------------------------------- */

typedef struct rd {
  const char *name;
  char *err;
  size_t errlen;
} rd;

static int fail(const rd *c, const hd_ynode *at, const char *what, const char *key) {
  snprintf(c->err, c->errlen, "%s:%d:%d: %s: %s", c->name, at ? at->line : 1, at ? at->col : 1, key, what);
  return -1;
}

static int get_number(const rd *c, const hd_ynode *map, const char *key, double *v) {
  const hd_ynode *n = hd_ynode_get(map, key);
  if (!n || n->kind != HD_YNODE_SCALAR) return fail(c, n ? n : map, "missing or not a number", key);
  if (!strcmp(n->text, "null")) {
    *v = NAN;
    return 0;
  }
  char *end;
  *v = strtod(n->text, &end);
  return *end || end == n->text ? fail(c, n, "not a number", key) : 0;
}

static int get_string(const rd *c, const hd_ynode *map, const char *key, char *out, size_t cap) {
  const hd_ynode *n = hd_ynode_get(map, key);
  if (!n || n->kind != HD_YNODE_SCALAR) return fail(c, n ? n : map, "missing or not a string", key);
  snprintf(out, cap, "%s", n->text);
  return 0;
}

static int get_numbers(const rd *c, const hd_ynode *map, const char *key, double *out, int *n) {
  const hd_ynode *l = hd_ynode_get(map, key);
  if (!l || l->kind != HD_YNODE_SEQ || l->n > APP_SWEEP_MAX_WOHLER)
    return fail(c, l ? l : map, "missing or not a short list", key);
  for (int i = 0; i < l->n; i++) {
    const hd_ynode *it = l->item[i];
    char *end;
    out[i] = it->kind == HD_YNODE_SCALAR && strcmp(it->text, "null") ? strtod(it->text, &end) : NAN;
    if (it->kind != HD_YNODE_SCALAR || (strcmp(it->text, "null") && (*end || end == it->text)))
      return fail(c, it, "not a number", key);
  }
  *n = l->n;
  return 0;
}

static int read_channel(const rd *c, const hd_ynode *m, app_channel_result *ch) {
  double n = 0;
  int nw = 0, nd = 0;
  int rc = m->kind == HD_YNODE_MAP ? 0 : fail(c, m, "expected a mapping", "channels");
  if (!rc) rc = get_string(c, m, "name", ch->name, sizeof ch->name);
  if (!rc) rc = get_string(c, m, "unit", ch->unit, sizeof ch->unit);
  if (!rc) rc = get_number(c, m, "n", &n);
  if (!rc) rc = get_number(c, m, "mean", &ch->st.mean);
  if (!rc) rc = get_number(c, m, "std", &ch->st.std);
  if (!rc) rc = get_number(c, m, "min", &ch->st.min);
  if (!rc) rc = get_number(c, m, "max", &ch->st.max);
  if (!rc) rc = get_number(c, m, "skewness", &ch->st.skewness);
  if (!rc) rc = get_number(c, m, "kurtosis", &ch->st.kurtosis);
  if (!rc) rc = get_number(c, m, "tmin", &ch->st.tmin);
  if (!rc) rc = get_number(c, m, "tmax", &ch->st.tmax);
  if (!rc) rc = get_numbers(c, m, "wohler", ch->wohler, &nw);
  if (!rc) rc = get_numbers(c, m, "del", ch->del, &nd);
  if (!rc && nw != nd) rc = fail(c, m, "as many DELs as Wohler exponents expected", "del");
  ch->st.n = (long)n;
  ch->ndel = nw;
  return rc;
}

int app_record_parse(const char *text, size_t len, const char *name, app_case_result *r, char *err,
                     size_t errlen) {
  memset(r, 0, sizeof *r);
  rd c = {name, err, errlen};
  hd_ynode *root = hd_yaml_parse(text, len, name, err, errlen);
  if (!root) return -1;
  double id = 0;
  char status[16];
  int rc = root->kind == HD_YNODE_MAP ? 0 : fail(&c, root, "expected a mapping", "(top level)");
  if (!rc) rc = get_number(&c, root, "id", &id);
  if (!rc) rc = get_string(&c, root, "hash", r->hash, sizeof r->hash);
  if (!rc) rc = get_string(&c, root, "status", status, sizeof status);
  if (!rc) rc = get_string(&c, root, "message", r->message, sizeof r->message);
  if (!rc) rc = get_number(&c, root, "window", &r->window);
  if (!rc) rc = get_number(&c, root, "neq", &r->neq);
  r->id = (int)id;
  r->ok = !strcmp(status, "ok");
  const hd_ynode *ch = rc ? NULL : hd_ynode_get(root, "channels");
  if (!rc && (!ch || ch->kind != HD_YNODE_SEQ)) rc = fail(&c, root, "missing or not a list", "channels");
  if (!rc && ch->n > 0 && !(r->channel = calloc((size_t)ch->n, sizeof *r->channel))) rc = fail(&c, root, "out of memory", "channels");
  for (int i = 0; !rc && i < ch->n; i++) {
    rc = read_channel(&c, ch->item[i], &r->channel[i]);
    if (!rc) r->nchannel++;
  }
  hd_ynode_free(root);
  if (rc) app_record_free(r);
  return rc;
}

void app_record_free(app_case_result *r) {
  free(r->channel);
  r->channel = NULL;
  r->nchannel = 0;
}

/* A short failure message from a record text ("" when it finished). */
void app_record_message(const char *text, char *msg, size_t cap) {
  app_case_result r;
  char err[256];
  msg[0] = '\0';
  if (!text) {
    snprintf(msg, cap, "no result");
  } else if (app_record_parse(text, strlen(text), "result.json", &r, err, sizeof err)) {
    snprintf(msg, cap, "%s", err);
  } else {
    if (!r.ok) snprintf(msg, cap, "%s", r.message[0] ? r.message : "failed");
    app_record_free(&r);
  }
}

