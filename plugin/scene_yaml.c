/* YAML text -> hd_ynode tree (libyaml event API), and --set overrides. */
#include "plugin/scene_yaml.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "hydrode/hd_error.h"

/* Deeper nesting than any scene needs; the limit keeps hostile input from
 * exhausting the stack of the recursive builder. */
#define YB_MAX_DEPTH 64

/* Result of parsing a text: a message without the file prefix, so the file
 * parser and the override parser can each put their own prefix in front. */
typedef struct yb_status {
  char msg[512];
  char where[64]; /* " (started at line L, column C)" for syntax errors, else "" */
  int line;
  int col;
} yb_status;

typedef struct yb {
  yaml_parser_t parser;
  yb_status *st;
} yb;

static void yb_fail(yb_status *st, int line, int col, const char *fmt, ...) {
  va_list ap;
  st->line = line;
  st->col = col;
  va_start(ap, fmt);
  vsnprintf(st->msg, sizeof st->msg, fmt, ap);
  va_end(ap);
}

static hd_ynode *node_new(hd_ynode_kind kind, int line, int col) {
  hd_ynode *n = calloc(1, sizeof *n);
  if (n) {
    n->kind = kind;
    n->line = line;
    n->col = col;
  }
  return n;
}

void hd_ynode_free(hd_ynode *n) {
  if (!n) return;
  for (int i = 0; i < n->n; i++) {
    if (n->key) hd_ynode_free(n->key[i]);
    hd_ynode_free(n->item[i]);
  }
  free(n->key);
  free(n->item);
  free(n->text);
  free(n);
}

/* Takes ownership of key and value (key NULL for a sequence), also on failure. */
static int node_append(hd_ynode *parent, hd_ynode *key, hd_ynode *value) {
  if (parent->n == parent->cap) {
    int cap = parent->cap ? 2 * parent->cap : 4;
    hd_ynode **item = realloc(parent->item, (size_t)cap * sizeof *item);
    if (!item) goto fail;
    parent->item = item;
    if (parent->kind == HD_YNODE_MAP) {
      hd_ynode **keys = realloc(parent->key, (size_t)cap * sizeof *keys);
      if (!keys) goto fail;
      parent->key = keys;
    }
    parent->cap = cap;
  }
  if (parent->kind == HD_YNODE_MAP) parent->key[parent->n] = key;
  parent->item[parent->n++] = value;
  return 0;
fail:
  hd_ynode_free(key);
  hd_ynode_free(value);
  return HD_ENOMEM;
}

int hd_ynode_find(const hd_ynode *map, const char *key) {
  if (!map || !key || map->kind != HD_YNODE_MAP) return -1;
  for (int i = 0; i < map->n; i++)
    if (strcmp(map->key[i]->text, key) == 0) return i;
  return -1;
}

const hd_ynode *hd_ynode_get(const hd_ynode *map, const char *key) {
  int i = hd_ynode_find(map, key);
  return i < 0 ? NULL : map->item[i];
}

/* ---- building the tree from events -------------------------------------- */

static int yb_next(yb *b, yaml_event_t *ev) {
  if (yaml_parser_parse(&b->parser, ev)) return 0;
  const yaml_parser_t *p = &b->parser;
  if (p->error == YAML_MEMORY_ERROR) {
    yb_fail(b->st, 1, 1, "out of memory");
    return HD_ENOMEM;
  }
  yb_fail(b->st, (int)p->problem_mark.line + 1, (int)p->problem_mark.column + 1,
          "YAML syntax error: %s%s%s", p->problem ? p->problem : "malformed text",
          p->context ? " " : "", p->context ? p->context : "");
  /* libyaml notices an unclosed bracket only where the text goes wrong, often
   * lines later; the context mark says where the construct began. */
  if (p->context)
    snprintf(b->st->where, sizeof b->st->where, " (started at line %d, column %d)",
             (int)p->context_mark.line + 1, (int)p->context_mark.column + 1);
  return HD_ESCENE;
}

static int yb_node(yb *b, yaml_event_t *ev, int depth, hd_ynode **out);

static int yb_scalar(yb *b, yaml_event_t *ev, hd_ynode **out) {
  hd_ynode *n = node_new(HD_YNODE_SCALAR, (int)ev->start_mark.line + 1,
                         (int)ev->start_mark.column + 1);
  if (!n) goto nomem;
  size_t len = ev->data.scalar.length;
  n->text = malloc(len + 1);
  if (!n->text) goto nomem;
  memcpy(n->text, ev->data.scalar.value, len);
  n->text[len] = '\0';
  const char *tag = (const char *)ev->data.scalar.tag;
  n->quoted = ev->data.scalar.style != YAML_PLAIN_SCALAR_STYLE ||
              (tag && strcmp(tag, YAML_STR_TAG) == 0);
  *out = n;
  return 0;
nomem:
  hd_ynode_free(n);
  yb_fail(b->st, 1, 1, "out of memory");
  return HD_ENOMEM;
}

/* Reads items (and keys, for a mapping) until the matching end event. */
static int yb_collection(yb *b, hd_ynode *n, yaml_event_type_t end, int depth) {
  for (;;) {
    yaml_event_t ev;
    int rc = yb_next(b, &ev);
    if (rc) return rc;
    if (ev.type == end) {
      yaml_event_delete(&ev);
      return 0;
    }
    hd_ynode *key = NULL, *value = NULL;
    if (n->kind == HD_YNODE_MAP) {
      if (ev.type != YAML_SCALAR_EVENT) {
        yb_fail(b->st, (int)ev.start_mark.line + 1, (int)ev.start_mark.column + 1,
                "mapping keys must be plain words, not lists or mappings");
        yaml_event_delete(&ev);
        return HD_ESCENE;
      }
      rc = yb_scalar(b, &ev, &key);
      yaml_event_delete(&ev);
      if (rc) return rc;
      rc = yb_next(b, &ev);
      if (rc) {
        hd_ynode_free(key);
        return rc;
      }
    }
    rc = yb_node(b, &ev, depth + 1, &value);
    yaml_event_delete(&ev);
    if (rc) {
      hd_ynode_free(key);
      return rc;
    }
    if (node_append(n, key, value)) {
      yb_fail(b->st, 1, 1, "out of memory");
      return HD_ENOMEM;
    }
  }
}

/* Builds the node that starts with event *ev (owned by the caller). */
static int yb_node(yb *b, yaml_event_t *ev, int depth, hd_ynode **out) {
  int line = (int)ev->start_mark.line + 1, col = (int)ev->start_mark.column + 1;
  *out = NULL;
  if (depth > YB_MAX_DEPTH) {
    yb_fail(b->st, line, col, "nesting deeper than %d levels", YB_MAX_DEPTH);
    return HD_ESCENE;
  }
  switch (ev->type) {
  case YAML_SCALAR_EVENT:
    return yb_scalar(b, ev, out);
  case YAML_ALIAS_EVENT:
    yb_fail(b->st, line, col, "YAML aliases (*%s) are not supported in scenes",
            (const char *)ev->data.alias.anchor);
    return HD_ESCENE;
  case YAML_SEQUENCE_START_EVENT:
  case YAML_MAPPING_START_EVENT: {
    int seq = ev->type == YAML_SEQUENCE_START_EVENT;
    hd_ynode *n = node_new(seq ? HD_YNODE_SEQ : HD_YNODE_MAP, line, col);
    if (!n) {
      yb_fail(b->st, line, col, "out of memory");
      return HD_ENOMEM;
    }
    int rc = yb_collection(b, n, seq ? YAML_SEQUENCE_END_EVENT : YAML_MAPPING_END_EVENT, depth);
    if (rc) {
      hd_ynode_free(n);
      return rc;
    }
    *out = n;
    return 0;
  }
  default:
    yb_fail(b->st, line, col, "unexpected YAML event");
    return HD_ESCENE;
  }
}

/* Parses a whole stream holding at most one document. An empty stream gives
 * *root = NULL and success: the caller decides what emptiness means. */
static int yb_parse(const char *text, size_t len, hd_ynode **root, yb_status *st) {
  yb b;
  yaml_event_t ev;
  hd_ynode *doc = NULL;
  int rc = 0, ndoc = 0;
  *root = NULL;
  b.st = st;
  if (!yaml_parser_initialize(&b.parser)) {
    yb_fail(st, 1, 1, "out of memory");
    return HD_ENOMEM;
  }
  yaml_parser_set_input_string(&b.parser, (const unsigned char *)text, len);
  for (;;) {
    rc = yb_next(&b, &ev);
    if (rc) break;
    yaml_event_type_t type = ev.type;
    int line = (int)ev.start_mark.line + 1, col = (int)ev.start_mark.column + 1;
    if (type == YAML_DOCUMENT_START_EVENT && ++ndoc > 1) {
      yb_fail(st, line, col, "a scene holds one YAML document; found a second '---'");
      rc = HD_ESCENE;
    } else if (type == YAML_SCALAR_EVENT || type == YAML_ALIAS_EVENT ||
               type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT) {
      rc = yb_node(&b, &ev, 0, &doc);
    }
    yaml_event_delete(&ev);
    if (rc || type == YAML_STREAM_END_EVENT) break;
  }
  yaml_parser_delete(&b.parser);
  if (rc) {
    hd_ynode_free(doc);
    return rc;
  }
  *root = doc;
  return 0;
}

hd_ynode *hd_yaml_parse(const char *text, size_t len, const char *file, char *err,
                        size_t errlen) {
  yb_status st = {"", "", 1, 1};
  hd_ynode *root = NULL;
  if (!file) file = "<scene>";
  if (!text) {
    if (err && errlen) snprintf(err, errlen, "%s: no scene text", file);
    return NULL;
  }
  int rc = yb_parse(text, len, &root, &st);
  if (!rc && !root) {
    yb_fail(&st, 1, 1, "empty scene (no YAML document)");
    rc = HD_ESCENE;
  }
  if (rc) {
    if (err && errlen) snprintf(err, errlen, "%s:%d:%d: %s%s", file, st.line, st.col, st.msg, st.where);
    return NULL;
  }
  return root;
}

/* ---- overrides ----------------------------------------------------------- */

typedef struct ov {
  const char *text; /* the whole override, for messages */
  char *err;
  size_t errlen;
} ov;

static int ov_fail(const ov *o, const char *fmt, ...) {
  char what[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  if (o->err && o->errlen) {
    snprintf(o->err, o->errlen, "--set '%s': %s", o->text, what);
    /* an argument may hold line breaks; messages stay on one line */
    for (char *s = o->err; *s; s++)
      if ((unsigned char)*s < 0x20) *s = ' ';
  }
  return HD_ESCENE;
}

/* Overridden nodes take the place (line, column) of what they replace so that
 * messages still point into the file; from_set tells the reader why the text
 * there does not match. */
static void mark_from_set(hd_ynode *n, int line, int col) {
  n->line = line;
  n->col = col;
  n->from_set = 1;
  for (int i = 0; i < n->n; i++) {
    if (n->key) mark_from_set(n->key[i], line, col);
    mark_from_set(n->item[i], line, col);
  }
}

static hd_ynode *scalar_new(const char *s, size_t len, int line, int col) {
  hd_ynode *n = node_new(HD_YNODE_SCALAR, line, col);
  if (!n) return NULL;
  n->text = malloc(len + 1);
  if (!n->text) {
    free(n);
    return NULL;
  }
  memcpy(n->text, s, len);
  n->text[len] = '\0';
  return n;
}

/* Element of a sequence whose `name` scalar equals name[0..len). */
static int seq_find_name(const hd_ynode *seq, const char *name, size_t len) {
  for (int i = 0; i < seq->n; i++) {
    const hd_ynode *v = hd_ynode_get(seq->item[i], "name");
    if (v && v->kind == HD_YNODE_SCALAR && strlen(v->text) == len &&
        strncmp(v->text, name, len) == 0)
      return i;
  }
  return -1;
}

static int is_space(char c) { return c == ' ' || c == '\t'; }

/* One component of a path: a name (possibly empty when only an index
 * follows) and the position just after it. */
static size_t name_len(const char *p, const char *end) {
  size_t n = 0;
  while (p + n < end && p[n] != '.' && p[n] != '[' && p[n] != ']') n++;
  return n;
}

/* Walks the path [p, end) from *slot, creating missing mapping keys on the
 * way, and stores `value` in the final slot. Owns value. */
static int ov_walk(const ov *o, hd_ynode **slot, const char *p, const char *end,
                   hd_ynode *value) {
  const char *start = p;
  while (p < end) {
    hd_ynode *cur = *slot;
    int where = (int)(p - start);
    if (*p == '[') {
      char *stop;
      long idx = strtol(p + 1, &stop, 10);
      if (stop == p + 1 || *stop != ']' || stop >= end || p[1] == '-' || p[1] == '+') {
        hd_ynode_free(value);
        return ov_fail(o, "bad index at '%.*s' (expected [N], N >= 0)", (int)(end - p), p);
      }
      if (cur->kind != HD_YNODE_SEQ) {
        hd_ynode_free(value);
        return ov_fail(o, "'%.*s' is not a list, it cannot be indexed", where, start);
      }
      if (idx >= cur->n) {
        hd_ynode_free(value);
        return ov_fail(o, "index %ld out of range ('%.*s' has %d entries)", idx, where, start,
                       cur->n);
      }
      slot = &cur->item[idx];
      p = stop + 1;
      if (p < end && *p != '.' && *p != '[') {
        hd_ynode_free(value);
        return ov_fail(o, "expected '.' or '[' after ']'");
      }
      continue;
    }
    if (*p == '.') {
      if (p == start || p + 1 >= end || p[1] == '.' || p[1] == '[') {
        hd_ynode_free(value);
        return ov_fail(o, "empty path component");
      }
      p++;
      continue;
    }
    size_t len = name_len(p, end);
    if (len == 0) {
      hd_ynode_free(value);
      return ov_fail(o, "unexpected '%c' in the key path", *p);
    }
    const char *next = p + len;
    if (cur->kind == HD_YNODE_SEQ) {
      int i = seq_find_name(cur, p, len);
      if (i < 0) {
        hd_ynode_free(value);
        return ov_fail(o, "'%.*s' has no entry named '%.*s'", where ? where - 1 : 0, start,
                       (int)len, p);
      }
      slot = &cur->item[i];
    } else if (cur->kind == HD_YNODE_MAP) {
      char *key = malloc(len + 1);
      if (!key) goto nomem;
      memcpy(key, p, len);
      key[len] = '\0';
      int i = hd_ynode_find(cur, key);
      free(key);
      if (i < 0) {
        /* A missing key is created so that the compiler, not the override,
         * judges it: a typo then reads "unknown key" like it would in the file. */
        if (next < end && *next == '[') {
          hd_ynode_free(value);
          return ov_fail(o, "'%.*s' does not exist, it cannot be indexed", (int)(next - start),
                         start);
        }
        /* The new value starts as an empty mapping: either the next component
         * continues into it or the final store replaces it. */
        hd_ynode *k = scalar_new(p, len, cur->line, cur->col);
        hd_ynode *v = node_new(HD_YNODE_MAP, cur->line, cur->col);
        if (!k || !v) {
          hd_ynode_free(k);
          hd_ynode_free(v);
          goto nomem;
        }
        k->from_set = 1;
        v->from_set = 1;
        if (node_append(cur, k, v)) goto nomem;
        i = cur->n - 1;
      }
      slot = &cur->item[i];
    } else {
      hd_ynode_free(value);
      return ov_fail(o, "'%.*s' is a value, not a mapping", where ? where - 1 : 0, start);
    }
    p = next;
  }
  mark_from_set(value, (*slot)->line, (*slot)->col);
  hd_ynode_free(*slot);
  *slot = value;
  return 0;
nomem:
  hd_ynode_free(value);
  return ov_fail(o, "out of memory");
}

int hd_yaml_override(hd_ynode *root, const char *text, char *err, size_t errlen) {
  ov o = {text ? text : "(null)", err, errlen};
  if (!root || !text) return ov_fail(&o, "no override text");
  if (root->kind != HD_YNODE_MAP) return ov_fail(&o, "the scene's top level is not a mapping");
  const char *eq = strchr(text, '=');
  if (!eq) return ov_fail(&o, "expected key.path=value");
  const char *p = text, *end = eq;
  while (p < end && is_space(*p)) p++;
  while (end > p && is_space(end[-1])) end--;
  if (p == end) return ov_fail(&o, "empty key path before '='");
  if (*p == '.' || *p == '[') return ov_fail(&o, "the key path must start with a key name");
  if (end[-1] == '.') return ov_fail(&o, "empty path component");

  yb_status st = {"", "", 1, 1};
  hd_ynode *value = NULL;
  const char *v = eq + 1;
  int rc = yb_parse(v, strlen(v), &value, &st);
  if (rc) return ov_fail(&o, "value: %s", st.msg);
  if (!value) {
    value = scalar_new("", 0, 1, 1);
    if (!value) return ov_fail(&o, "out of memory");
  }
  return ov_walk(&o, &root, p, end, value);
}
