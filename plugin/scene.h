/* hydrode (internal) — the strict scene compiler: YAML tree -> hd_model.
 *
 * The key set, units, defaults and checks are documented for users in
 * docs/scene-reference.md; keep the two in step. */
#ifndef HYDRODE_PLUGIN_SCENE_H
#define HYDRODE_PLUGIN_SCENE_H

#include <stddef.h>

#include "hydrode/hd_model.h"
#include "plugin/scene_yaml.h"

/* Fill `m` (zeroed by the caller, e.g. calloc) from the tree `root`. `file`
 * prefixes every message ("FILE:LINE:COL: key.path: what"); `default_name` is
 * the scene name used when the scene sets none (sanitised and truncated here).
 * Returns 0, or HD_ESCENE / HD_ENOMEM with a message in err; on failure `m`
 * may hold partial allocations, which hd_model_free releases. scene_path is
 * left to the caller. */
int hd_scene_compile(const hd_ynode *root, const char *file, const char *default_name,
                     hd_model *m, char *err, size_t errlen);

#endif
