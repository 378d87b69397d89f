/* hydrode CLI — turning the sweep file's override values (YAML nodes) into
 * the "key=value" text `--set` and hd_model_load take, and back. */
#ifndef HYDRODE_APP_SWEEP_OVERRIDE_H
#define HYDRODE_APP_SWEEP_OVERRIDE_H

#include "app/sweep.h"
#include "plugin/scene_yaml.h"

/* 1 when a YAML scalar means null (null, Null, NULL, ~ or nothing, unquoted). */
int app_yaml_is_null(const hd_ynode *n);

/* Fill *o from a key path and a YAML value node: the value in YAML flow
 * form ("12", "\"FairTen*\"", "[out, csv]", "{type: none}"), drop when it is
 * null. 0, or -1 when out of memory. */
int app_override_from_node(app_override *o, const char *key, const hd_ynode *value, int varies);

/* Fill *o from "key=value" text (the command line's --set); the value is
 * kept as written. 0, or -1 when there is no '=' or memory runs out. */
int app_override_from_text(app_override *o, const char *text);

/* Deep copy. 0, or -1 when out of memory. */
int app_override_copy(app_override *dst, const app_override *src);

/* Free the strings (not o itself). */
void app_override_free(app_override *o);

#endif
