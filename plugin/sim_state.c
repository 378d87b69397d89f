/* The sim's state vector (its names, get and set), the inputs, and copies
 * (hd_sim.h, docs/state.md). */
#include <hydrode/hd_error.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plugin/sim_internal.h"

static void entry(hd_sim *s, int i, const char *name, const char *unit, int kind) {
  hd_state_entry *e = &s->entry[i];
  snprintf(e->name, sizeof e->name, "%s", name);
  snprintf(e->unit, sizeof e->unit, "%s", unit);
  e->kind = kind;
}

static int by_name(const void *a, const void *b) {
  const hd_state_entry *x = *(const hd_state_entry *const *)a, *y = *(const hd_state_entry *const *)b;
  return strcmp(x->name, y->name);
}

/* Every name once: sorted, neighbours differ. */
static int check_unique(hd_sim *s, char *err, size_t errlen) {
  const hd_state_entry **order = malloc(sizeof *order * (size_t)(s->nstate ? s->nstate : 1));
  if (!order) {
    snprintf(err, errlen, "out of memory (state names)");
    return HD_ENOMEM;
  }
  for (int i = 0; i < s->nstate; i++) order[i] = &s->entry[i];
  qsort(order, (size_t)s->nstate, sizeof *order, by_name);
  for (int i = 1; i < s->nstate; i++)
    if (strcmp(order[i - 1]->name, order[i]->name) == 0) {
      snprintf(err, errlen, "two state entries are named '%s' (an input name declared twice?)", order[i]->name);
      free(order);
      return HD_EINVAL;
    }
  free(order);
  return HD_OK;
}

int hd_sim_state_names(hd_sim *s, char *err, size_t errlen) {
  const hd_model *m = s->m;
  hd_forces *f = &s->forces;
  char name[2 * HD_NAME_MAX], unit[16];
  entry(s, HD_S_TIME, "sim.time", "s", HD_STATE_TIME);
  entry(s, HD_S_STEP, "sim.step", "-", HD_STATE_TIME);
  entry(s, HD_S_WARN, "sim.warnings", "-", HD_STATE_TIME);
  for (int i = 0; i < s->ilay.nbody; i++) {
    s->iops->entry_info(s->integ, HD_STATE_BODY, i, name, unit);
    entry(s, HD_S_BODY + i, name, unit, HD_STATE_BODY);
  }
  for (int i = 0; i < s->ilay.nhist; i++) {
    s->iops->entry_info(s->integ, HD_STATE_HISTORY, i, name, unit);
    entry(s, s->o_ihist + i, name, unit, HD_STATE_HISTORY);
  }
  static const char *const what[3] = {"acc", "added", "applied"};
  static const char *const comp[2][6] = {{"x", "y", "z", "wx", "wy", "wz"}, {"Fx", "Fy", "Fz", "Mx", "My", "Mz"}};
  static const char *const units[3][2] = {{"m/s^2", "rad/s^2"}, {"N", "N m"}, {"N", "N m"}};
  for (int w = 0; w < 3; w++)
    for (int b = 0; b < m->nbody; b++)
      for (int k = 0; k < 6; k++) {
        snprintf(name, sizeof name, "out.%.40s.%s_%s", m->body[b].name, what[w], comp[w > 0][k]);
        entry(s, s->o_pub + 6 * (m->nbody * w + b) + k, name, units[w][k >= 3], HD_STATE_HISTORY);
      }
  int ninput = 0, nalias = 0;
  for (int k = 0; k < f->n; k++) {
    const hd_module *md = &f->mod[k];
    const hd_entry_kind kinds[3] = {HD_ENTRY_STATE, HD_ENTRY_HISTORY, HD_ENTRY_INPUT};
    const int count[3] = {md->lay.nstate, md->lay.nhistory, md->lay.ninput};
    const int base[3] = {s->o_x + md->xoff, s->o_hist + md->hoff, s->o_u + md->uoff};
    const int skind[3] = {HD_STATE_CONTINUOUS, HD_STATE_HISTORY, HD_STATE_INPUT};
    for (int q = 0; q < 3; q++)
      for (int i = 0; i < count[q]; i++) {
        hd_entry_info e;
        hd_forces_entry(f, k, kinds[q], i, &e);
        if (q < 2) snprintf(name, sizeof name, "%s.%s", md->ops->name, e.name);
        else snprintf(name, sizeof name, "%s", e.name);
        entry(s, base[q] + i, name, e.unit, skind[q]);
      }
    ninput += md->lay.ninput;
    nalias += md->lay.nalias;
  }
  int rc = check_unique(s, err, errlen);
  if (rc) return rc;
  /* The inputs, then the aliases. */
  s->input = calloc((size_t)(ninput + nalias ? ninput + nalias : 1), sizeof(hd_input));
  if (!s->input) {
    snprintf(err, errlen, "out of memory (inputs)");
    return HD_ENOMEM;
  }
  s->ninput = ninput;
  s->nalias = nalias;
  int a = 0;
  for (int k = 0; k < f->n; k++) {
    const hd_module *md = &f->mod[k];
    for (int i = 0; i < md->lay.ninput; i++) {
      hd_input *in = &s->input[md->uoff + i];
      hd_entry_info e;
      hd_forces_entry(f, k, HD_ENTRY_INPUT, i, &e);
      snprintf(in->name, sizeof in->name, "%s", e.name);
      snprintf(in->unit, sizeof in->unit, "%s", e.unit);
      in->module = k;
      in->first = md->uoff + i;
      in->count = 1;
      in->flags = e.flags;
    }
    for (int i = 0; i < md->lay.nalias; i++, a++) {
      hd_input *in = &s->input[ninput + a];
      hd_entry_info e;
      hd_forces_entry(f, k, HD_ENTRY_ALIAS, i, &e);
      if (e.first < 0 || e.count < 1 || e.first + e.count > md->lay.ninput) {
        snprintf(err, errlen, "force module '%s': alias '%s' names inputs it does not have", md->ops->name, e.name);
        return HD_EINVAL;
      }
      snprintf(in->name, sizeof in->name, "%s", e.name);
      snprintf(in->unit, sizeof in->unit, "%s", e.unit);
      in->module = k;
      in->first = md->uoff + e.first;
      in->count = e.count;
      in->flags = s->input[in->first].flags;
    }
  }
  for (int i = 0; i < ninput + nalias; i++)
    for (int j = ninput; j < ninput + nalias; j++)
      if (i != j && strcmp(s->input[i].name, s->input[j].name) == 0) {
        snprintf(err, errlen, "two inputs are named '%s'", s->input[j].name);
        return HD_EINVAL;
      }
  return HD_OK;
}

/* ---- state access ---- */

int hd_sim_state_size(const hd_sim *s) { return s ? s->nstate : -1; }

const char *hd_sim_state_name(const hd_sim *s, int i) {
  return s && i >= 0 && i < s->nstate ? s->entry[i].name : NULL;
}

const char *hd_sim_state_unit(const hd_sim *s, int i) {
  return s && i >= 0 && i < s->nstate ? s->entry[i].unit : NULL;
}

int hd_sim_state_kind(const hd_sim *s, int i) { return s && i >= 0 && i < s->nstate ? s->entry[i].kind : -1; }

int hd_sim_state_index(const hd_sim *s, const char *name) {
  if (!s || !name) return -1;
  for (int i = 0; i < s->nstate; i++)
    if (strcmp(s->entry[i].name, name) == 0) return i;
  return -1;
}

int hd_sim_get_state(const hd_sim *s, double *state, int n) {
  if (!s || !state || n != s->nstate) return HD_EINVAL;
  memcpy(state, s->state, sizeof(double) * (size_t)n);
  return HD_OK;
}

int hd_sim_state_changed(hd_sim *s) {
  char msg[256] = "";
  hd_integrator_env env = hd_sim_env(s, msg, sizeof msg);
  int rc = s->iops->load(s->integ, &env);
  if (rc) return hd_sim_fail(s, rc, "%s", msg);
  memcpy(s->bs_prev, s->bs, sizeof(hd_body_state) * (size_t)s->m->nbody);
  s->recorded = 0;
  hd_channels_stale(s->ch);
  return HD_OK;
}

int hd_sim_set_state(hd_sim *s, const double *state, int n) {
  if (!s || !state) return HD_EINVAL;
  if (hd_sim_in_callback(s, "hd_sim_set_state")) return HD_ESTATE;
  if (n != s->nstate)
    return hd_sim_fail(s, HD_EINVAL, "hd_sim_set_state: %d values for a state of %d", n, s->nstate);
  for (int i = 0; i < n; i++)
    if (!isfinite(state[i]) && !(s->entry[i].kind == HD_STATE_HISTORY && isnan(state[i])))
      return hd_sim_fail(s, HD_EINVAL, "hd_sim_set_state: entry %d ('%s') is not finite", i, s->entry[i].name);
  memcpy(s->state, state, sizeof(double) * (size_t)n);
  s->failed = 0;
  s->started = 1;
  s->errmsg[0] = 0;
  int rc = hd_sim_state_changed(s);
  if (rc) s->failed = 1;
  return rc;
}

/* ---- inputs ---- */

int hd_sim_input_count(const hd_sim *s) { return s ? s->ninput : 0; }

int hd_sim_input_index(const hd_sim *s, const char *name) {
  if (!s || !name) return -1;
  for (int i = 0; i < s->ninput + s->nalias; i++)
    if (strcmp(s->input[i].name, name) == 0) return i;
  return -1;
}

const char *hd_sim_input_name(const hd_sim *s, int i) {
  return s && i >= 0 && i < s->ninput + s->nalias ? s->input[i].name : NULL;
}

const char *hd_sim_input_unit(const hd_sim *s, int i) {
  return s && i >= 0 && i < s->ninput + s->nalias ? s->input[i].unit : NULL;
}

int hd_sim_set_input(hd_sim *s, int i, double v) {
  if (!s) return HD_EINVAL;
  if (i < 0 || i >= s->ninput + s->nalias) return hd_sim_fail(s, HD_EINVAL, "hd_sim_set_input: no input %d", i);
  const hd_input *in = &s->input[i];
  if (!isfinite(v)) return hd_sim_fail(s, HD_EINVAL, "hd_sim_set_input: %s = %g is not finite", in->name, v);
  if (in->flags & HD_INPUT_DRIVEN)
    return hd_sim_fail(s, HD_ESTATE,
                       "hd_sim_set_input: %s is driven by force module '%s''s own controller (use "
                       "controller type external to set it)", in->name, s->forces.mod[in->module].ops->name);
  double *u = s->state + s->o_u + in->first;
  for (int k = 0; k < in->count; k++)
    if (u[k] != v) {
      u[k] = v;
      s->recorded = 0;
    }
  return HD_OK;
}

int hd_sim_get_input(const hd_sim *s, int i, double *v) {
  if (!s || !v || i < 0 || i >= s->ninput + s->nalias) return HD_EINVAL;
  *v = s->state[s->o_u + s->input[i].first];
  return HD_OK;
}

int hd_sim_set_command_wrench(hd_sim *s, int body, const double w[6]) {
  if (!s || !w || body < 0 || body >= s->m->nbody) return HD_EINVAL;
  /* Check all six first: a rejected command must leave the held one intact. */
  for (int i = 0; i < 6; i++)
    if (!isfinite(w[i])) return HD_EINVAL;
  char name[HD_NAME_MAX + 8];
  snprintf(name, sizeof name, "%s.Fx", s->m->body[body].name);
  int first = hd_sim_input_index(s, name);
  for (int i = 0; first >= 0 && i < 6; i++) hd_sim_set_input(s, first + i, w[i]);
  return first >= 0 ? HD_OK : HD_EINVAL;
}

/* ---- copies ---- */

hd_sim *hd_sim_copy(const hd_sim *src, char *err, size_t errlen) {
  if (!src) {
    if (err && errlen) snprintf(err, errlen, "hd_sim_copy: sim is NULL");
    return NULL;
  }
  if (src->in_callback) {
    if (err && errlen) snprintf(err, errlen, "hd_sim_copy: not allowed from inside one of the sim's callbacks");
    return NULL;
  }
  char why[256];
  if (!hd_forces_saveable(&src->forces, why, sizeof why)) {
    if (err && errlen) snprintf(err, errlen, "hd_sim_copy: %s", why);
    return NULL;
  }
  hd_sim *c = hd_sim_create_empty(src->m, err, errlen);
  if (!c) return NULL;
  int rc = HD_OK;
  for (int k = 0; !rc && k < src->forces.n; k++) {
    const hd_module *md = &src->forces.mod[k];
    if ((rc = hd_forces_add(&c->forces, md->ops, md->user, md->user_added)) && err && errlen)
      snprintf(err, errlen, "hd_sim_copy: %s", c->forces.err);
  }
  size_t nb = (size_t)src->m->nbody;
  memcpy(c->bs0, src->bs0, nb * sizeof(hd_body_state));
  memcpy(c->eq_disp, src->eq_disp, 6 * nb * sizeof(double));
  if (!rc) rc = hd_sim_build(c, err, errlen);
  if (!rc && c->nstate != src->nstate) {
    if (err && errlen) snprintf(err, errlen, "hd_sim_copy: the copy's state has another layout");
    rc = HD_ESTATE;
  }
  if (rc) {
    hd_sim_destroy(c);
    return NULL;
  }
  memcpy(c->state, src->state, sizeof(double) * (size_t)src->nstate);
  c->started = src->started;
  c->failed = src->failed;
  memcpy(c->errmsg, src->errmsg, sizeof c->errmsg);
  if (hd_sim_state_changed(c)) {
    if (err && errlen) snprintf(err, errlen, "hd_sim_copy: %s", c->errmsg);
    hd_sim_destroy(c);
    return NULL;
  }
  return c;
}
