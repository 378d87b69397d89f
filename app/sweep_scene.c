/* A sweep case's model: the base scene with the case's overrides, null
 * ones removing blocks (see sweep_case.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep_case.h"

#include "app/fileio.h"
#include "plugin/scene_yaml.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Element of a sequence whose name is `name`. */
static int seq_named(const hd_ynode *seq, const char *name) {
  for (int i = 0; i < seq->n; i++) {
    const hd_ynode *v = hd_ynode_get(seq->item[i], "name");
    if (v && v->kind == HD_YNODE_SCALAR && !strcmp(v->text, name)) return i;
  }
  return -1;
}

static int drop_fail(const app_sweep *s, const app_override *o, char *err, size_t errlen, const char *what) {
  if (o->line > 0)
    snprintf(err, errlen, "%s:%d:%d: %s: null removes a block of the scene, but %s", s->path, o->line, o->col,
             o->key, what);
  else
    snprintf(err, errlen, "--set '%s': null removes a block of the scene, but %s", o->text, what);
  return -1;
}

/* Blanks the lines of the block that override o removes (a mapping key
 * written on lines of its own, down to the line before whatever follows it
 * at its level or above). Blanking keeps every other line where it was, so
 * the loader's messages still point into the scene file. */
static int drop_block(const app_sweep *s, const app_override *o, const hd_ynode *root, char *text,
                      char *err, size_t errlen) {
  char path[512];
  if (snprintf(path, sizeof path, "%s", o->key) >= (int)sizeof path || strchr(path, '['))
    return drop_fail(s, o, err, errlen, "only key paths of names (a.b.c) can be removed");
  const hd_ynode *node = root, *key = NULL;
  int end = -1; /* first line after the block; -1: the end of the file */
  char *rest = path;
  for (char *comp = rest; comp; comp = rest) {
    char *dot = strchr(comp, '.');
    rest = dot ? dot + 1 : NULL;
    if (dot) *dot = '\0';
    int i;
    if (node->kind == HD_YNODE_MAP && (i = hd_ynode_find(node, comp)) >= 0) {
      key = node->key[i];
      if (i + 1 < node->n) end = node->key[i + 1]->line;
    } else if (node->kind == HD_YNODE_SEQ && !rest) {
      return drop_fail(s, o, err, errlen, "only mapping keys can be removed, not list entries");
    } else if (node->kind == HD_YNODE_SEQ && (i = seq_named(node, comp)) >= 0) {
      key = NULL;
      if (i + 1 < node->n) end = node->item[i + 1]->line;
    } else {
      char what[600];
      snprintf(what, sizeof what, "%s has no '%s' there", s->scene, comp);
      return drop_fail(s, o, err, errlen, what);
    }
    node = node->item[i];
  }
  if (!key) return drop_fail(s, o, err, errlen, "only mapping keys can be removed");
  /* the key must start its line, the block end before what follows */
  char *line = text;
  for (int l = 1; l < key->line && line; l++) line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL;
  int starts = line != NULL;
  for (int c = 1; starts && c < key->col; c++) starts = line[c - 1] == ' ';
  if (!starts || (end >= 0 && end <= key->line))
    return drop_fail(s, o, err, errlen, "it shares its line with other keys (write it as a block of its own)");
  for (int l = key->line; line && *line && (end < 0 || l < end); l++) {
    while (*line && *line != '\n') *line++ = ' ';
    if (*line == '\n') line++;
  }
  return 0;
}

/* The override of case c that the loader's message is about, for a
 * pointer into the sweep file: the message names the key path after the
 * scene's position ("scene:L:C: wind.speed: ...") or, for a malformed
 * override, quotes its text. */
static void point_into_sweep(const app_sweep *s, const app_sweep_case *c, char *msg, size_t cap) {
  if (!strstr(msg, "(value from --set)") && !strstr(msg, "--set '")) return;
  for (int i = c->nov - 1; i >= 0; i--) {
    const app_override *o = &c->ov[i];
    char quoted[1100], keyed[300];
    snprintf(quoted, sizeof quoted, "--set '%s'", o->text);
    snprintf(keyed, sizeof keyed, ": %s", o->key);
    const char *at = strstr(msg, keyed);
    char next = at ? at[strlen(keyed)] : 0;
    if (!strstr(msg, quoted) && !(at && (next == ':' || next == '.' || next == '['))) continue;
    size_t n = strlen(msg);
    if (o->line > 0)
      snprintf(msg + n, cap - n, " [%s:%d:%d: set by the sweep]", s->path, o->line, o->col);
    else
      snprintf(msg + n, cap - n, " [set by the sweep's --set '%s']", o->text);
    return;
  }
}

hd_model *app_sweep_case_model(const app_sweep *s, int index, char *err, size_t errlen) {
  const app_sweep_case *c = &s->cases[index];
  const char **sets = malloc(((size_t)c->nov + 1) * sizeof *sets);
  if (!sets) {
    snprintf(err, errlen, "out of memory");
    return NULL;
  }
  int nset = 0, ndrop = 0;
  for (int i = 0; i < c->nov; i++) {
    if (c->ov[i].drop) ndrop++;
    else sets[nset++] = c->ov[i].text;
  }
  hd_model *m = NULL;
  if (ndrop == 0) {
    m = hd_model_load(s->scene, sets, nset, err, errlen);
  } else {
    size_t len = 0;
    char *text = app_read_file(s->scene, &len);
    hd_ynode *root = text ? hd_yaml_parse(text, len, s->scene, err, errlen) : NULL;
    if (!text) snprintf(err, errlen, "%s: cannot read: %s", s->scene, strerror(errno));
    int rc = root ? 0 : -1;
    for (int i = 0; !rc && i < c->nov; i++)
      if (c->ov[i].drop) rc = drop_block(s, &c->ov[i], root, text, err, errlen);
    if (!rc) m = hd_model_parse(text, len, s->scene, sets, nset, err, errlen);
    hd_ynode_free(root);
    free(text);
  }
  free(sets);
  if (!m) point_into_sweep(s, c, err, errlen);
  return m;
}
