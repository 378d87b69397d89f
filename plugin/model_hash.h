/* hydrode (internal) — a 64-bit hash of a compiled model: everything that
 * changes results (plugin/model_hash.c says what goes in). Checkpoints carry
 * it so that a state is never restored into a sim of another model. */
#ifndef HYDRODE_PLUGIN_MODEL_HASH_H
#define HYDRODE_PLUGIN_MODEL_HASH_H

#include <hydrode/hd_model.h>

unsigned long long hd_model_hash(const hd_model *m);

#endif
