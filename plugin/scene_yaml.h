/* hydrode (internal) — a small YAML document tree with source positions, and
 * the command-line overrides (`--set key.path=value`) applied to it.
 *
 * The scene compiler (scene.c) walks this tree instead of libyaml's own
 * document so that every node keeps the line and column it was written at and
 * so that overrides can replace parts of it before validation. */
#ifndef HYDRODE_PLUGIN_SCENE_YAML_H
#define HYDRODE_PLUGIN_SCENE_YAML_H

#include <stddef.h>

typedef enum hd_ynode_kind {
  HD_YNODE_SCALAR = 0,
  HD_YNODE_SEQ = 1,
  HD_YNODE_MAP = 2
} hd_ynode_kind;

typedef struct hd_ynode {
  hd_ynode_kind kind;
  int line;                /* 1-based line of the node's first character */
  int col;                 /* 1-based column */
  int from_set;            /* 1 when the node came from a --set override */
  int quoted;              /* scalar: 1 when quoted, block or tagged !!str (never a number) */
  char *text;              /* scalar: its text, NUL-terminated; NULL otherwise */
  int n;                   /* map: number of pairs; seq: number of items */
  int cap;                 /* allocated slots in key / item */
  struct hd_ynode **key;   /* map: the key scalars (NULL for a sequence) */
  struct hd_ynode **item;  /* map: the values; seq: the items */
} hd_ynode;

/* Parse one YAML document. `file` names the text in messages. Returns the
 * root node, or NULL with "FILE:LINE:COL: YAML syntax error: ..." (or another
 * message with the same prefix) in err. */
hd_ynode *hd_yaml_parse(const char *text, size_t len, const char *file, char *err,
                        size_t errlen);

/* Free a node and all its children. Accepts NULL. */
void hd_ynode_free(hd_ynode *n);

/* Index of `key` in mapping `map`, or -1 (also when map is not a mapping). */
int hd_ynode_find(const hd_ynode *map, const char *key);

/* Value of `key` in mapping `map`, or NULL. */
const hd_ynode *hd_ynode_get(const hd_ynode *map, const char *key);

/* Apply one override "a.b[2].c=value" (value parsed as YAML) to the tree whose
 * root is *root (a mapping). Path components are separated by '.'; `[i]`
 * indexes a sequence (0-based); a plain component on a sequence selects the
 * mapping element whose `name` equals it. Missing mapping keys are created.
 * Returns 0, or HD_ESCENE with "--set 'TEXT': what" in err. */
int hd_yaml_override(hd_ynode *root, const char *text, char *err, size_t errlen);

#endif
