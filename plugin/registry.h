/* hydrode (internal) — the built-in force modules: a table of {ops, when
 * the model needs it}, in the order the sim creates them (the order of
 * their channels and of their slices in the state). Capabilities (static
 * load, added mass, saveable) are the modules' own: their layout flags and
 * ops. Adding a built-in force is one file and one line here. */
#ifndef HYDRODE_PLUGIN_REGISTRY_H
#define HYDRODE_PLUGIN_REGISTRY_H

#include <hydrode/hd_force.h>

typedef struct hd_module_entry {
  const hd_force_ops *ops;
  int (*needed)(const hd_model *m); /* 1 when the model needs the module */
} hd_module_entry;

/* The table; *n receives its length. */
const hd_module_entry *hd_builtin_modules(int *n);

/* Combinations of the model the built-ins cannot run: HD_EINVAL with a
 * message, else 0. */
int hd_builtin_check(const hd_model *m, char *err, size_t errlen);

#endif
