/* Override values of a sweep as `--set` text (see sweep_override.h). */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep_override.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int app_yaml_is_null(const hd_ynode *n) {
  if (!n || n->kind != HD_YNODE_SCALAR || n->quoted) return 0;
  const char *t = n->text;
  return !t[0] || !strcmp(t, "~") || !strcmp(t, "null") || !strcmp(t, "Null") || !strcmp(t, "NULL");
}

/* A growing string; nomem sticks once an allocation failed. */
typedef struct sbuf {
  char *s;
  size_t n, cap;
  int nomem;
} sbuf;

static void sb_add(sbuf *b, const char *s, size_t len) {
  if (b->nomem) return;
  if (b->n + len + 1 > b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 64;
    while (cap < b->n + len + 1) cap *= 2;
    char *p = realloc(b->s, cap);
    if (!p) {
      b->nomem = 1;
      return;
    }
    b->s = p;
    b->cap = cap;
  }
  memcpy(b->s + b->n, s, len);
  b->n += len;
  b->s[b->n] = '\0';
}

static void sb_str(sbuf *b, const char *s) { sb_add(b, s, strlen(s)); }

/* Double-quoted YAML scalar: backslash and quote escaped, control
 * characters as \xNN, so the text parses back to the same string. */
static void emit_quoted(sbuf *b, const char *s) {
  sb_str(b, "\"");
  for (; *s; s++) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\') {
      char e[2] = {'\\', (char)ch};
      sb_add(b, e, 2);
    } else if (ch < 0x20) {
      char e[8];
      snprintf(e, sizeof e, "\\x%02x", ch);
      sb_str(b, e);
    } else {
      sb_add(b, s, 1);
    }
  }
  sb_str(b, "\"");
}

/* Inside [ ] or { } a plain scalar may not hold the flow indicators or
 * the ": " and " #" that would end it; such text is quoted there (numbers
 * never hold them, so no number turns into a string). */
static int needs_quotes_in_flow(const char *s) {
  if (!s[0]) return 0;
  if (strpbrk(s, ",[]{}\"'\n\t")) return 1;
  if (strstr(s, ": ") || strstr(s, " #") || s[strlen(s) - 1] == ':') return 1;
  if (strchr("&*!|>%@`#?:", s[0])) return 1;
  return s[0] == '-' && (s[1] == ' ' || !s[1]);
}

static void emit(sbuf *b, const hd_ynode *n, int in_flow) {
  if (n->kind == HD_YNODE_SCALAR) {
    if (n->quoted || (in_flow && needs_quotes_in_flow(n->text)))
      emit_quoted(b, n->text);
    else
      sb_str(b, n->text);
    return;
  }
  int map = n->kind == HD_YNODE_MAP;
  sb_str(b, map ? "{" : "[");
  for (int i = 0; i < n->n; i++) {
    if (i) sb_str(b, ", ");
    if (map) {
      emit(b, n->key[i], 1);
      sb_str(b, ": ");
    }
    emit(b, n->item[i], 1);
  }
  sb_str(b, map ? "}" : "]");
}

int app_override_from_node(app_override *o, const char *key, const hd_ynode *value, int varies) {
  memset(o, 0, sizeof *o);
  sbuf b = {0};
  sb_str(&b, key);
  sb_str(&b, "=");
  emit(&b, value, 0);
  o->key = strdup(key);
  o->text = b.s;
  o->drop = app_yaml_is_null(value);
  o->varies = varies;
  o->line = value->line;
  o->col = value->col;
  if (b.nomem || !o->key || !o->text) {
    app_override_free(o);
    return -1;
  }
  return 0;
}

int app_override_from_text(app_override *o, const char *text) {
  memset(o, 0, sizeof *o);
  const char *eq = strchr(text, '=');
  if (!eq || eq == text) return -1;
  o->key = strndup(text, (size_t)(eq - text));
  o->text = strdup(text);
  if (!o->key || !o->text) {
    app_override_free(o);
    return -1;
  }
  /* The value alone decides: `--set render=null` drops like `render: null`. */
  const char *v = eq + 1;
  o->drop = !v[0] || !strcmp(v, "~") || !strcmp(v, "null") || !strcmp(v, "Null") || !strcmp(v, "NULL");
  return 0;
}

int app_override_copy(app_override *dst, const app_override *src) {
  *dst = *src;
  dst->key = strdup(src->key);
  dst->text = strdup(src->text);
  if (!dst->key || !dst->text) {
    app_override_free(dst);
    return -1;
  }
  return 0;
}

void app_override_free(app_override *o) {
  if (!o) return;
  free(o->key);
  free(o->text);
  o->key = o->text = NULL;
}
