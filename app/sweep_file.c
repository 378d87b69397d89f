/* The sweep file (see sweep.h and docs/sweeps.md). Read through the scene
 * loader's YAML tree (plugin/scene_yaml.c) and checked with its helpers
 * (plugin/scene_util.c), so that every message reads
 * "FILE:LINE:COL: key.path: what", as a scene's do. */
#define _POSIX_C_SOURCE 200809L

#include "app/sweep.h"

#include "app/fileio.h"
#include "app/sweep_override.h"
#include "app/weibull.h"
#include "plugin/scene_util.h"
#include "plugin/scene_yaml.h"

#include <hydrode/hd_error.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

const char *const app_stat_names[APP_STAT_COUNT + 1] = {"mean",     "std",      "min",  "max",
                                                        "skewness", "kurtosis", "tmin", "tmax", NULL};

/* Sweep files are small; the cap turns a wrong path into a message. */
#define SW_MAX_BYTES (16L * 1024 * 1024)

/* ---- overrides -------------------------------------------------------- */

typedef struct ovlist {
  app_override *ov;
  int n, cap;
} ovlist;

static void ovl_free(ovlist *l) {
  for (int i = 0; i < l->n; i++) app_override_free(&l->ov[i]);
  free(l->ov);
  l->ov = NULL;
  l->n = l->cap = 0;
}

/* Takes *o (its strings) over, also on failure. */
static int ovl_take(ovlist *l, app_override *o) {
  if (l->n == l->cap) {
    int cap = l->cap ? 2 * l->cap : 8;
    app_override *p = realloc(l->ov, (size_t)cap * sizeof *p);
    if (!p) {
      app_override_free(o);
      return -1;
    }
    l->ov = p;
    l->cap = cap;
  }
  l->ov[l->n++] = *o;
  return 0;
}

/* A key path as `--set` takes it: no '=', no blanks, not starting with a
 * separator. Whether the scene knows it, the scene loader says per case. */
static int check_key(const sc *c, const hd_ynode *k, const char *path) {
  const char *t = k->text;
  if (k->kind != HD_YNODE_SCALAR || !t[0] || t[0] == '.' || t[0] == '[' || strpbrk(t, "= \t"))
    return sc_fail(c, k, path, "'%s' is not a scene key path (like wind.speed or turbine.aero.model)", t);
  return 0;
}

/* A mapping of key paths to values (set:, one entry of cases:). `skip`
 * names a key that is not an override (cases' weight), or NULL. */
static int read_overrides(const sc *c, const hd_ynode *n, const char *path, int varies, const char *skip,
                          ovlist *out) {
  char kp[SC_PATH];
  int rc = sc_check_map(c, n, path);
  for (int i = 0; !rc && i < n->n; i++) {
    const hd_ynode *k = n->key[i];
    sc_sub(kp, path, k->text);
    for (int j = 0; j < i; j++)
      if (!strcmp(n->key[j]->text, k->text))
        return sc_fail(c, k, kp, "duplicate key (first given at line %d)", n->key[j]->line);
    if (skip && !strcmp(k->text, skip)) continue;
    rc = check_key(c, k, kp);
    app_override o;
    if (!rc && app_override_from_node(&o, k->text, n->item[i], varies)) rc = sc_nomem(c);
    if (!rc && ovl_take(out, &o)) rc = sc_nomem(c);
  }
  return rc;
}

/* ---- cases -------------------------------------------------------------- */

typedef struct sw {
  sc c;
  app_sweep *s;
  int capcase;
  const ovlist *common; /* the sweep's set: */
  const ovlist *tail;   /* the command line's --set, last */
} sw;

/* A case of group g: the sweep's set, the group's set, the varying
 * overrides, the command line's, in that order (a later one wins). */
static int add_case(sw *w, int g, const ovlist *group_set, const ovlist *vary, double weight, int line) {
  app_sweep *s = w->s;
  if (s->ncase >= APP_SWEEP_MAX_CASES) return -2;
  if (s->ncase == w->capcase) {
    int cap = w->capcase ? 2 * w->capcase : 16;
    app_sweep_case *p = realloc(s->cases, (size_t)cap * sizeof *p);
    if (!p) return -1;
    s->cases = p;
    w->capcase = cap;
  }
  const ovlist *parts[4] = {w->common, group_set, vary, w->tail};
  app_sweep_case *k = &s->cases[s->ncase];
  memset(k, 0, sizeof *k);
  int n = 0;
  for (int i = 0; i < 4; i++) n += parts[i]->n;
  k->ov = calloc((size_t)(n ? n : 1), sizeof *k->ov);
  if (!k->ov) return -1;
  s->ncase++; /* counted now, so that app_sweep_free frees what was copied */
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < parts[i]->n; j++)
      if (app_override_copy(&k->ov[k->nov++], &parts[i]->ov[j])) {
        k->nov--;
        return -1;
      }
  k->id = s->ncase;
  k->group = g;
  k->weight = weight;
  k->wind = NAN;
  k->line = line;
  return 0;
}

static int too_many(const sc *c, const hd_ynode *at, const char *path) {
  return sc_fail(c, at, path, "more than %d cases", APP_SWEEP_MAX_CASES);
}

/* product: the Cartesian product of its lists, the first key slowest (as
 * nested loops in the order written). */
static int expand_product(sw *w, int g, const hd_ynode *n, const char *path, const ovlist *gset) {
  const sc *c = &w->c;
  char kp[SC_PATH], d[64];
  int rc = sc_check_map(c, n, path);
  if (rc) return rc;
  if (n->n == 0) return sc_fail(c, n, path, "empty (give each key a list of values)");
  double total = 1;
  for (int i = 0; i < n->n; i++) {
    sc_sub(kp, path, n->key[i]->text);
    for (int j = 0; j < i; j++)
      if (!strcmp(n->key[j]->text, n->key[i]->text))
        return sc_fail(c, n->key[i], kp, "duplicate key (first given at line %d)", n->key[j]->line);
    if ((rc = check_key(c, n->key[i], kp))) return rc;
    const hd_ynode *l = n->item[i];
    if (l->kind != HD_YNODE_SEQ || l->n == 0)
      return sc_fail(c, l, kp, "expected a non-empty list of values, got %s", sc_describe(l, d, sizeof d));
    total *= l->n;
  }
  if (total + w->s->ncase > APP_SWEEP_MAX_CASES) return too_many(c, n, path);
  for (long t = 0; t < (long)total; t++) {
    ovlist vary = {0};
    long rest = t;
    /* the last key varies fastest: fill from the back */
    app_override *o = calloc((size_t)n->n, sizeof *o);
    if (!o) return sc_nomem(c);
    for (int i = n->n - 1; i >= 0; i--) {
      const hd_ynode *l = n->item[i];
      if (app_override_from_node(&o[i], n->key[i]->text, l->item[rest % l->n], 1)) rc = -1;
      rest /= l->n;
    }
    for (int i = 0; i < n->n; i++)
      if (rc || ovl_take(&vary, &o[i])) {
        app_override_free(&o[i]);
        rc = -1;
      }
    free(o);
    if (!rc) rc = add_case(w, g, gset, &vary, 1.0, n->line);
    ovl_free(&vary);
    if (rc) return rc == -2 ? too_many(c, n, path) : sc_nomem(c);
  }
  return 0;
}

/* cases: a list of override mappings, each with an optional weight. */
static int expand_cases(sw *w, int g, const hd_ynode *n, const char *path, const ovlist *gset) {
  const sc *c = &w->c;
  char ip[SC_PATH], d[64];
  if (n->kind != HD_YNODE_SEQ || n->n == 0)
    return sc_fail(c, n, path, "expected a non-empty list of override mappings, got %s",
                   sc_describe(n, d, sizeof d));
  for (int i = 0; i < n->n; i++) {
    sc_subi(ip, path, i);
    const hd_ynode *it = n->item[i];
    double weight = 1.0;
    int rc = sc_check_map(c, it, ip);
    if (!rc) rc = sc_get_number(c, it, ip, "weight", 0.0, 0, &weight);
    ovlist vary = {0};
    if (!rc) rc = read_overrides(c, it, ip, 1, "weight", &vary);
    if (!rc) {
      rc = add_case(w, g, gset, &vary, weight, it->line);
      if (rc) rc = rc == -2 ? too_many(c, it, ip) : sc_nomem(c);
    }
    ovl_free(&vary);
    if (rc) return rc;
  }
  return 0;
}

/* The value of `key` in case k (the last override of it wins), as a number. */
static int case_number(const app_sweep_case *k, const char *key, double *v) {
  for (int i = k->nov - 1; i >= 0; i--) {
    if (strcmp(k->ov[i].key, key)) continue;
    const char *t = strchr(k->ov[i].text, '=') + 1;
    char *end;
    errno = 0;
    *v = strtod(t, &end);
    return end != t && !*end && errno == 0 && isfinite(*v) && sc_number_text(t);
  }
  return 0;
}

/* wind_bins: {key, range} of a group. */
static int read_wind_bins(sw *w, app_sweep_group *g, const hd_ynode *n, const char *path) {
  const sc *c = &w->c;
  static const char *const keys[] = {"key", "range", NULL};
  char kp[SC_PATH];
  int rc = sc_check_map(c, n, path);
  if (!rc) rc = sc_check_keys(c, n, path, keys);
  if (rc) return rc;
  g->wind_bins = 1;
  snprintf(g->wind_key, sizeof g->wind_key, "wind.speed");
  const hd_ynode *k = hd_ynode_get(n, "key");
  if (k) {
    sc_sub(kp, path, "key");
    if ((rc = sc_as_string(c, k, kp, g->wind_key, sizeof g->wind_key)) || (rc = check_key(c, k, kp)))
      return rc;
  }
  double r[2] = {NAN, NAN};
  if ((rc = sc_get_vec(c, n, path, "range", 2, r))) return rc;
  if (hd_ynode_get(n, "range") && !(r[0] >= 0 && r[1] > r[0])) {
    sc_sub(kp, path, "range");
    return sc_fail(c, hd_ynode_get(n, "range"), kp, "expected [low, high] with 0 <= low < high, m/s");
  }
  g->wind_lo = r[0];
  g->wind_hi = r[1];
  for (int i = g->first; i < g->first + g->ncase; i++) {
    app_sweep_case *kc = &w->s->cases[i];
    char label[512];
    app_sweep_case_label(kc, label, sizeof label);
    if (!case_number(kc, g->wind_key, &kc->wind) || kc->wind < 0)
      return sc_fail(c, n, path, "case %d (%s) gives no wind speed (a number >= 0) for '%s'", kc->id,
                     label, g->wind_key);
    if (hd_ynode_get(n, "range") && (kc->wind < g->wind_lo || kc->wind > g->wind_hi))
      return sc_fail(c, n, path, "case %d's wind speed %g lies outside range [%g, %g]", kc->id, kc->wind,
                     g->wind_lo, g->wind_hi);
  }
  return 0;
}

/* One group: its own set: (unless it is the sweep's top level, whose set:
 * every case has already), product: and/or cases:, wind_bins:, fraction:. */
static int read_group(sw *w, const hd_ynode *n, const char *path, const char *name, int line, int own_set) {
  const sc *c = &w->c;
  app_sweep *s = w->s;
  char kp[SC_PATH];
  app_sweep_group *grp = &s->group[s->ngroup];
  memset(grp, 0, sizeof *grp);
  snprintf(grp->name, sizeof grp->name, "%s", name);
  grp->fraction = 1.0;
  grp->wind_lo = grp->wind_hi = NAN;
  grp->first = s->ncase;
  grp->line = line;
  int g = s->ngroup++;
  int rc = sc_get_number(c, n, path, "fraction", 0.0, 0, &grp->fraction);
  ovlist gset = {0};
  const hd_ynode *v;
  if (!rc && own_set && (v = hd_ynode_get(n, "set"))) {
    sc_sub(kp, path, "set");
    rc = read_overrides(c, v, kp, 0, NULL, &gset);
  }
  const hd_ynode *prod = hd_ynode_get(n, "product"), *cases = hd_ynode_get(n, "cases");
  if (!rc && !prod && !cases)
    rc = sc_fail(c, n, *path ? path : "(top level)", "no cases: give product:, cases: or both");
  if (!rc && prod) {
    sc_sub(kp, path, "product");
    rc = expand_product(w, g, prod, kp, &gset);
  }
  if (!rc && cases) {
    sc_sub(kp, path, "cases");
    rc = expand_cases(w, g, cases, kp, &gset);
  }
  ovl_free(&gset);
  grp->ncase = s->ncase - grp->first;
  if (!rc && (v = hd_ynode_get(n, "wind_bins"))) {
    sc_sub(kp, path, "wind_bins");
    rc = read_wind_bins(w, grp, v, kp);
  }
  return rc;
}

static int read_groups(sw *w, const hd_ynode *root) {
  const sc *c = &w->c;
  app_sweep *s = w->s;
  static const char *const gkeys[] = {"name", "set", "product", "cases", "wind_bins", "fraction", NULL};
  static const char *const top_only[] = {"product", "cases", "wind_bins", "fraction", NULL};
  const hd_ynode *gs = hd_ynode_get(root, "groups");
  char d[64], ip[SC_PATH], name[HD_NAME_MAX];
  if (!gs) {
    s->group = calloc(1, sizeof *s->group);
    if (!s->group) return sc_nomem(c);
    return read_group(w, root, "", "all", root->line, 0);
  }
  for (int i = 0; top_only[i]; i++)
    if (hd_ynode_find(root, top_only[i]) >= 0)
      return sc_fail(c, root->key[hd_ynode_find(root, top_only[i])], top_only[i],
                     "give it inside each group when the sweep has groups:");
  if (gs->kind != HD_YNODE_SEQ || gs->n == 0)
    return sc_fail(c, gs, "groups", "expected a non-empty list of groups, got %s", sc_describe(gs, d, sizeof d));
  s->group = calloc((size_t)gs->n, sizeof *s->group);
  if (!s->group) return sc_nomem(c);
  for (int i = 0; i < gs->n; i++) {
    const hd_ynode *g = gs->item[i];
    sc_subi(ip, "groups", i);
    int rc = sc_check_map(c, g, ip);
    if (!rc) rc = sc_check_keys(c, g, ip, gkeys);
    if (!rc) rc = sc_require(c, g, ip, "name");
    char np[SC_PATH];
    sc_sub(np, ip, "name");
    if (!rc) rc = sc_as_name(c, hd_ynode_get(g, "name"), np, "-.", name);
    for (int j = 0; !rc && j < s->ngroup; j++)
      if (!strcmp(s->group[j].name, name))
        rc = sc_fail(c, hd_ynode_get(g, "name"), np, "a second group named '%s'", name);
    if (!rc) rc = read_group(w, g, ip, name, g->line, 1);
    if (rc) return rc;
  }
  return 0;
}

/* ---- channels, statistics, fatigue, lifetime ---------------------------- */

static int read_channels(sw *w, const hd_ynode *n) {
  const sc *c = &w->c;
  app_sweep *s = w->s;
  static const char *const keys[] = {"name", "wohler", NULL};
  char d[64], ip[SC_PATH], kp[SC_PATH];
  if (n->kind != HD_YNODE_SEQ || n->n == 0)
    return sc_fail(c, n, "channels", "expected a list of channel names, got %s", sc_describe(n, d, sizeof d));
  s->channel = calloc((size_t)n->n, sizeof *s->channel);
  if (!s->channel) return sc_nomem(c);
  for (int i = 0; i < n->n; i++) {
    const hd_ynode *it = n->item[i], *name = it, *wo = NULL;
    app_sweep_channel *ch = &s->channel[s->nchannel];
    sc_subi(ip, "channels", i);
    char np[SC_PATH];
    snprintf(np, sizeof np, "%s", ip);
    int rc = 0;
    if (it->kind == HD_YNODE_MAP) {
      if (!(rc = sc_check_keys(c, it, ip, keys)) && !(rc = sc_require(c, it, ip, "name"))) {
        name = hd_ynode_get(it, "name");
        wo = hd_ynode_get(it, "wohler");
        sc_sub(np, ip, "name");
      }
    }
    if (!rc) rc = sc_as_name(c, name, np, "", ch->name);
    for (int j = 0; !rc && j < s->nchannel; j++)
      if (!strcasecmp(s->channel[j].name, ch->name))
        rc = sc_fail(c, name, np, "channel '%s' listed twice", ch->name);
    if (!rc && wo) {
      sc_sub(kp, ip, "wohler");
      int count = 0, rows = 0, cols = 0;
      if (wo->kind == HD_YNODE_SCALAR) {
        count = 1;
        rc = sc_as_number(c, wo, kp, &ch->wohler[0]);
      } else {
        rc = sc_as_numbers(c, wo, kp, ch->wohler, APP_SWEEP_MAX_WOHLER, &count, &rows, &cols);
        if (!rc && (rows || count == 0 || count > APP_SWEEP_MAX_WOHLER))
          rc = sc_fail(c, wo, kp, "expected 1 to %d exponents", APP_SWEEP_MAX_WOHLER);
      }
      for (int j = 0; !rc && j < count; j++)
        if (!(ch->wohler[j] > 0))
          rc = sc_fail(c, wo, kp, "Wohler exponents must be > 0, got %g", ch->wohler[j]);
      ch->nwohler = count;
    }
    if (rc) return rc;
    ch->line = name->line;
    ch->col = name->col;
    ch->entry = i;
    s->nchannel++;
  }
  return 0;
}

static int read_statistics(sw *w, const hd_ynode *n) {
  const sc *c = &w->c;
  static const char *const keys[] = {"start", "keep", NULL};
  int rc = sc_check_map(c, n, "statistics");
  if (!rc) rc = sc_check_keys(c, n, "statistics", keys);
  if (!rc) rc = sc_get_number(c, n, "statistics", "start", 0.0, 0, &w->s->start);
  const hd_ynode *k = hd_ynode_get(n, "keep");
  if (rc || !k) return rc;
  char d[64], ip[SC_PATH];
  if (k->kind != HD_YNODE_SEQ || k->n == 0)
    return sc_fail(c, k, "statistics.keep", "expected a list of statistics, got %s", sc_describe(k, d, sizeof d));
  w->s->keep = 0;
  for (int i = 0; i < k->n; i++) {
    int which = 0;
    sc_subi(ip, "statistics.keep", i);
    rc = sc_as_choice(c, k->item[i], ip, "statistic", app_stat_names,
                      "mean, std, min, max, skewness, kurtosis, tmin or tmax", &which);
    if (rc) return rc;
    w->s->keep |= 1u << which;
  }
  return 0;
}

static int read_fatigue(sw *w, const hd_ynode *n) {
  const sc *c = &w->c;
  app_sweep *s = w->s;
  static const char *const keys[] = {"method", "residuals", "equivalent_cycles", "equivalent_frequency", NULL};
  static const char *const methods[] = {"four-point", "three-point", NULL};
  static const char *const residues[] = {"half", "full", "repeated", NULL};
  int method = 0, residue = 0;
  int rc = sc_check_map(c, n, "fatigue");
  if (!rc) rc = sc_check_keys(c, n, "fatigue", keys);
  if (!rc) rc = sc_get_choice(c, n, "fatigue", "method", methods, "four-point or three-point", &method);
  if (!rc) rc = sc_get_choice(c, n, "fatigue", "residuals", residues, "half, full or repeated", &residue);
  if (!rc) rc = sc_get_number(c, n, "fatigue", "equivalent_cycles", 0.0, 1, &s->neq);
  if (!rc) rc = sc_get_number(c, n, "fatigue", "equivalent_frequency", 0.0, 1, &s->neq_frequency);
  if (!rc && hd_ynode_get(n, "equivalent_cycles") && hd_ynode_get(n, "equivalent_frequency"))
    rc = sc_fail(c, hd_ynode_get(n, "equivalent_frequency"), "fatigue.equivalent_frequency",
                 "give equivalent_cycles or equivalent_frequency, not both");
  s->method = (app_rf_method)method;
  s->residue = (app_rf_residue)residue;
  return rc;
}

static int read_lifetime(sw *w, const hd_ynode *n) {
  const sc *c = &w->c;
  app_sweep *s = w->s;
  static const char *const keys[] = {"years", "weibull", "power", "equivalent_cycles", NULL};
  static const char *const wkeys[] = {"k", "mean", "scale", NULL};
  int rc = sc_check_map(c, n, "lifetime");
  if (!rc) rc = sc_check_keys(c, n, "lifetime", keys);
  if (!rc) rc = sc_get_number(c, n, "lifetime", "years", 0.0, 1, &s->years);
  if (!rc) rc = sc_get_number(c, n, "lifetime", "equivalent_cycles", 0.0, 1, &s->neq_life);
  if (rc) return rc;
  s->lifetime = 1;
  const hd_ynode *wb = hd_ynode_get(n, "weibull");
  if (wb) {
    double mean = NAN, scale = NAN;
    s->weibull_k = NAN;
    if ((rc = sc_check_map(c, wb, "lifetime.weibull")) || (rc = sc_check_keys(c, wb, "lifetime.weibull", wkeys)) ||
        (rc = sc_require(c, wb, "lifetime.weibull", "k")) ||
        (rc = sc_get_number(c, wb, "lifetime.weibull", "k", 0.0, 1, &s->weibull_k)) ||
        (rc = sc_get_number(c, wb, "lifetime.weibull", "mean", 0.0, 1, &mean)) ||
        (rc = sc_get_number(c, wb, "lifetime.weibull", "scale", 0.0, 1, &scale)))
      return rc;
    if (isnan(mean) == isnan(scale))
      return sc_fail(c, wb, "lifetime.weibull", "give the mean wind speed (mean: m/s) or the scale (scale: m/s)");
    s->weibull = 1;
    s->weibull_c = isnan(scale) ? app_weibull_scale(s->weibull_k, mean) : scale;
    s->weibull_mean = isnan(mean) ? scale * tgamma(1.0 + 1.0 / s->weibull_k) : mean;
  }
  s->power = -1;
  const hd_ynode *p = hd_ynode_get(n, "power");
  char name[HD_NAME_MAX] = "GenPwr";
  if (p && (rc = sc_as_name(c, p, "lifetime.power", "", name))) return rc;
  for (int i = 0; i < s->nchannel; i++)
    if (!strcasecmp(s->channel[i].name, name)) s->power = i;
  if (p && s->power < 0)
    return sc_fail(c, p, "lifetime.power", "'%s' is not among channels: (list it there for its mean)", name);
  if (s->neq > 0 && !(s->neq_life > 0))
    return sc_fail(c, n, "lifetime", "give equivalent_cycles here too: fatigue.equivalent_cycles fixes "
                                     "the count of each case, so the lifetime's is not f x T");
  return 0;
}

/* ---- the file -------------------------------------------------------------- */

static char *read_text(const char *path, size_t *len, char *err, size_t errlen) {
  struct stat st;
  if (stat(path, &st) == 0 && (S_ISDIR(st.st_mode) || st.st_size > SW_MAX_BYTES)) {
    snprintf(err, errlen, "%s: not a sweep file (%s)", path, S_ISDIR(st.st_mode) ? "a folder" : "too large");
    return NULL;
  }
  char *text = app_read_file(path, len);
  if (!text) snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
  return text;
}

static void file_stem(const char *path, char *out, size_t cap) {
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  const char *dot = strrchr(base, '.');
  size_t n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
  snprintf(out, cap, "%.*s", (int)(n < cap ? n : cap - 1), base);
}

static int compile(sw *w, const hd_ynode *root, const char *const *sets, int nset) {
  const sc *c = &w->c;
  app_sweep *s = w->s;
  static const char *const keys[] = {"scene", "name",     "set",      "product",  "cases",   "wind_bins",
                                     "fraction", "groups", "channels", "statistics", "fatigue", "lifetime",
                                     NULL};
  int rc = sc_check_map(c, root, "(top level)");
  if (!rc) rc = sc_check_keys(c, root, "", keys);
  if (!rc) rc = sc_require(c, root, "", "scene");
  if (rc) return rc;
  char scene[HD_PATH_MAX];
  const hd_ynode *sn = hd_ynode_get(root, "scene");
  if ((rc = sc_as_string(c, sn, "scene", scene, sizeof scene))) return rc;
  if (!scene[0]) return sc_fail(c, sn, "scene", "empty path");
  sc_scene_relative(c, scene, s->scene, sizeof s->scene);
  s->scene_line = sn->line;
  file_stem(s->path, s->name, sizeof s->name);
  if (hd_ynode_get(root, "name") && (rc = sc_as_name(c, hd_ynode_get(root, "name"), "name", "-.", s->name)))
    return rc;

  ovlist common = {0}, tail = {0};
  const hd_ynode *set = hd_ynode_get(root, "set");
  if (set) rc = read_overrides(c, set, "set", 0, NULL, &common);
  for (int i = 0; !rc && i < nset; i++) {
    app_override o;
    if (app_override_from_text(&o, sets[i])) {
      snprintf(c->err, c->errlen, "--set '%s': expected KEY=VALUE", sets[i]);
      rc = HD_ESCENE;
    } else if (ovl_take(&tail, &o)) {
      rc = sc_nomem(c);
    }
  }
  w->common = &common;
  w->tail = &tail;
  const hd_ynode *v;
  if (!rc && (v = hd_ynode_get(root, "channels"))) rc = read_channels(w, v);
  if (!rc && (v = hd_ynode_get(root, "statistics"))) rc = read_statistics(w, v);
  if (!rc && (v = hd_ynode_get(root, "fatigue"))) rc = read_fatigue(w, v);
  if (!rc) rc = read_groups(w, root);
  if (!rc && (v = hd_ynode_get(root, "lifetime"))) rc = read_lifetime(w, v);
  for (int g = 0; !rc && g < s->ngroup; g++)
    if (s->group[g].wind_bins && !s->weibull) {
      const hd_ynode *at = hd_ynode_get(root, "groups") ? hd_ynode_get(root, "groups") : root;
      rc = sc_fail(c, at, s->ngroup > 1 ? "groups" : "wind_bins",
                   "group '%s' has wind bins: give lifetime.weibull {k, mean} for their probabilities",
                   s->group[g].name);
    }
  ovl_free(&common);
  ovl_free(&tail);
  return rc;
}

app_sweep *app_sweep_load(const char *path, const char *const *sets, int nset, char *err, size_t errlen) {
  if (!path || !path[0] || nset < 0 || (nset > 0 && !sets)) {
    snprintf(err, errlen, "app_sweep_load: bad argument");
    return NULL;
  }
  if (strlen(path) >= HD_PATH_MAX) {
    snprintf(err, errlen, "%.200s...: path too long", path);
    return NULL;
  }
  size_t len = 0;
  char *text = read_text(path, &len, err, errlen);
  if (!text) return NULL;
  hd_ynode *root = hd_yaml_parse(text, len, path, err, errlen);
  free(text);
  if (!root) return NULL;
  app_sweep *s = calloc(1, sizeof *s);
  if (!s) {
    hd_ynode_free(root);
    snprintf(err, errlen, "%s: out of memory", path);
    return NULL;
  }
  snprintf(s->path, sizeof s->path, "%s", path);
  s->keep = APP_STAT_ALL;
  s->neq_frequency = 1.0;
  s->years = 20.0;
  s->power = -1;
  sw w = {{path, err, errlen, NULL}, s, 0, NULL, NULL};
  int rc = compile(&w, root, sets, nset);
  hd_ynode_free(root);
  if (rc) {
    app_sweep_free(s);
    return NULL;
  }
  return s;
}

void app_sweep_free(app_sweep *s) {
  if (!s) return;
  for (int i = 0; i < s->ncase; i++) {
    for (int j = 0; j < s->cases[i].nov; j++) app_override_free(&s->cases[i].ov[j]);
    free(s->cases[i].ov);
  }
  free(s->cases);
  free(s->group);
  free(s->channel);
  free(s);
}

void app_sweep_case_label(const app_sweep_case *c, char *buf, size_t cap) {
  size_t n = 0;
  buf[0] = '\0';
  for (int i = 0; i < c->nov && n < cap; i++)
    if (c->ov[i].varies) n += (size_t)snprintf(buf + n, cap - n, "%s%s", n ? " " : "", c->ov[i].text);
}

double app_sweep_lifetime_seconds(const app_sweep *s) { return s->years * 365.25 * 86400.0; }
