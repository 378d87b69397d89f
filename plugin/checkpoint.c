/* Checkpoint files (hd_sim_save / hd_sim_restore; the format is in
 * docs/state.md). A checkpoint holds what a sim of the same model needs to
 * continue bit for bit: the initial pose (the joints' reference), the
 * equilibrium offsets and the state vector, with the model's hash and the
 * state's layout to refuse another model's. It is written to a temporary
 * file renamed into place, so a checkpoint on disk is always whole; a
 * trailing checksum catches a damaged one. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <hydrode/hd_error.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plugin/model_hash.h"
#include "plugin/sim_internal.h"

#define CHK_MAGIC "HYDRODE-CHKPT\0\0"
#define CHK_VERSION 1u
#define CHK_ENDIAN 0x01020304u
#define CHK_BODY_DOUBLES 25 /* hd_body_state: com, quat, R, origin, vel, omega */

static uint64_t fnv(uint64_t h, const void *p, size_t n) {
  const unsigned char *c = p;
  for (size_t i = 0; i < n; i++) {
    h ^= c[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

unsigned long long hd_sim_model_hash(const hd_sim *s) { return s ? hd_model_hash(s->m) : 0; }

/* The state's layout: every entry's name, unit and kind. */
static uint64_t layout_hash(const hd_sim *s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (int i = 0; i < s->nstate; i++) {
    const hd_state_entry *e = &s->entry[i];
    h = fnv(h, e->name, strlen(e->name) + 1);
    h = fnv(h, e->unit, strlen(e->unit) + 1);
    h = fnv(h, &e->kind, sizeof e->kind);
  }
  return h;
}

static void body_to(const hd_body_state *b, double *o) {
  memcpy(o, b->com, 3 * sizeof(double));
  memcpy(o + 3, b->quat, 4 * sizeof(double));
  memcpy(o + 7, b->R, 9 * sizeof(double));
  memcpy(o + 16, b->origin, 3 * sizeof(double));
  memcpy(o + 19, b->vel, 3 * sizeof(double));
  memcpy(o + 22, b->omega, 3 * sizeof(double));
}

static void body_from(const double *o, hd_body_state *b) {
  memcpy(b->com, o, 3 * sizeof(double));
  memcpy(b->quat, o + 3, 4 * sizeof(double));
  memcpy(b->R, o + 7, 9 * sizeof(double));
  memcpy(b->origin, o + 16, 3 * sizeof(double));
  memcpy(b->vel, o + 19, 3 * sizeof(double));
  memcpy(b->omega, o + 22, 3 * sizeof(double));
}

/* A growing byte buffer. */
typedef struct buf {
  unsigned char *p;
  size_t n, cap;
  int bad;
} buf;

static void put(buf *b, const void *p, size_t n) {
  if (b->bad) return;
  if (b->n + n > b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 4096;
    while (cap < b->n + n) cap *= 2;
    unsigned char *q = realloc(b->p, cap);
    if (!q) {
      b->bad = 1;
      return;
    }
    b->p = q;
    b->cap = cap;
  }
  memcpy(b->p + b->n, p, n);
  b->n += n;
}

static void put_u32(buf *b, uint32_t v) { put(b, &v, sizeof v); }
static void put_u64(buf *b, uint64_t v) { put(b, &v, sizeof v); }
static void put_str(buf *b, const char *s) {
  uint32_t n = (uint32_t)strlen(s);
  put_u32(b, n);
  put(b, s, n);
}

int hd_sim_save(const hd_sim *s, const char *path) {
  if (!s || !path) return HD_EINVAL;
  hd_sim *ms = (hd_sim *)s; /* for its message */
  char why[256];
  if (!hd_forces_saveable(&s->forces, why, sizeof why)) return hd_sim_fail(ms, HD_ESTATE, "cannot save: %s", why);
  const hd_model *m = s->m;
  buf b = {NULL, 0, 0, 0};
  put(&b, CHK_MAGIC, 16);
  put_u32(&b, CHK_VERSION);
  put_u32(&b, CHK_ENDIAN);
  put_u64(&b, hd_model_hash(m));
  put_u64(&b, layout_hash(s));
  put_u32(&b, (uint32_t)s->nstate);
  put_u32(&b, (uint32_t)m->nbody);
  put_str(&b, m->name);
  put_str(&b, m->scene_path);
  for (int i = 0; i < m->nbody; i++) {
    double o[CHK_BODY_DOUBLES];
    body_to(&s->bs0[i], o);
    put(&b, o, sizeof o);
  }
  put(&b, s->eq_disp, sizeof(double) * 6 * (size_t)m->nbody);
  put(&b, s->state, sizeof(double) * (size_t)s->nstate);
  put_u32(&b, (uint32_t)(s->failed != 0));
  put_u64(&b, fnv(0xcbf29ce484222325ULL, b.p, b.n));
  if (b.bad) {
    free(b.p);
    return hd_sim_fail(ms, HD_ENOMEM, "cannot save '%s': out of memory", path);
  }
  char tmp[HD_PATH_MAX + 16];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "wb");
  int ok = f && fwrite(b.p, 1, b.n, f) == b.n;
  int err = errno;
  if (f && fclose(f) != 0 && ok) {
    ok = 0;
    err = errno;
  }
  free(b.p);
  if (ok && rename(tmp, path) != 0) {
    ok = 0;
    err = errno;
  }
  if (!ok) {
    remove(tmp);
    return hd_sim_fail(ms, HD_EIO, "cannot write checkpoint '%s': %s", path, strerror(err));
  }
  return HD_OK;
}

/* A reader over the file's bytes. */
typedef struct rd {
  const unsigned char *p;
  size_t n, at;
  int bad;
} rd;

static void get(rd *r, void *out, size_t n) {
  if (r->bad || r->at + n > r->n) {
    r->bad = 1;
    memset(out, 0, n);
    return;
  }
  memcpy(out, r->p + r->at, n);
  r->at += n;
}

static uint32_t get_u32(rd *r) {
  uint32_t v;
  get(r, &v, sizeof v);
  return v;
}

static uint64_t get_u64(rd *r) {
  uint64_t v;
  get(r, &v, sizeof v);
  return v;
}

static void get_str(rd *r, char *out, size_t cap) {
  uint32_t n = get_u32(r);
  if (r->bad || n >= cap || r->at + n > r->n) {
    r->bad = 1;
    out[0] = 0;
    return;
  }
  memcpy(out, r->p + r->at, n);
  out[n] = 0;
  r->at += n;
}

static unsigned char *read_file(const char *path, size_t *n, int *err) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    *err = errno;
    return NULL;
  }
  size_t cap = 1 << 16, len = 0;
  unsigned char *p = malloc(cap);
  while (p) {
    size_t k = fread(p + len, 1, cap - len, f);
    len += k;
    if (k == 0) break;
    if (len == cap) {
      unsigned char *q = cap < ((size_t)1 << 34) ? realloc(p, cap *= 2) : NULL;
      if (!q) {
        free(p);
        p = NULL;
      } else {
        p = q;
      }
    }
  }
  *err = ferror(f) ? errno : ENOMEM;
  if (ferror(f)) {
    free(p);
    p = NULL;
  }
  fclose(f);
  *n = len;
  return p;
}

int hd_sim_restore(hd_sim *s, const char *path) {
  if (!s || !path) return HD_EINVAL;
  if (hd_sim_in_callback(s, "hd_sim_restore")) return HD_ESTATE;
  const hd_model *m = s->m;
  size_t n = 0;
  int err = 0;
  unsigned char *data = read_file(path, &n, &err);
  if (!data) return hd_sim_fail(s, HD_EIO, "cannot read checkpoint '%s': %s", path, strerror(err));
  rd r = {data, n, 0, 0};
  char magic[16], name[HD_NAME_MAX + 1], scene[HD_PATH_MAX + 1];
  int rc = HD_OK;
  get(&r, magic, sizeof magic);
  if (r.bad || memcmp(magic, CHK_MAGIC, 16) != 0) {
    rc = hd_sim_fail(s, HD_EIO, "'%s' is not a hydrode checkpoint", path);
    goto done;
  }
  uint32_t version = get_u32(&r), endian = get_u32(&r);
  if (version != CHK_VERSION || endian != CHK_ENDIAN) {
    rc = hd_sim_fail(s, HD_EIO, "checkpoint '%s' has format version %u%s; this hydrode reads version %u", path,
                     version, endian != CHK_ENDIAN ? " in another byte order" : "", CHK_VERSION);
    goto done;
  }
  uint64_t sum = 0;
  if (n >= 8) memcpy(&sum, data + n - 8, sizeof sum);
  if (n < 8 || fnv(0xcbf29ce484222325ULL, data, n - 8) != sum) {
    rc = hd_sim_fail(s, HD_EIO, "checkpoint '%s' is damaged (checksum mismatch, %zu bytes)", path, n);
    goto done;
  }
  uint64_t mhash = get_u64(&r), lhash = get_u64(&r);
  uint32_t nstate = get_u32(&r), nbody = get_u32(&r);
  get_str(&r, name, sizeof name);
  get_str(&r, scene, sizeof scene);
  uint64_t mine = hd_model_hash(m);
  if (r.bad) {
    rc = hd_sim_fail(s, HD_EIO, "checkpoint '%s' is damaged (truncated header)", path);
    goto done;
  }
  if (mhash != mine || lhash != layout_hash(s) || nstate != (uint32_t)s->nstate || nbody != (uint32_t)m->nbody) {
    rc = hd_sim_fail(s, HD_EINVAL,
                     "checkpoint '%s' was saved from model '%s' (scene '%s', hash %016llx, %u state entries) but "
                     "this sim's model is '%s' (scene '%s', hash %016llx, %d state entries)",
                     path, name, scene[0] ? scene : "in memory", (unsigned long long)mhash, nstate, m->name,
                     m->scene_path[0] ? m->scene_path : "in memory", mine, s->nstate);
    goto done;
  }
  size_t nb = (size_t)m->nbody;
  hd_body_state *bs0 = calloc(nb ? nb : 1, sizeof *bs0);
  double *eq = calloc(6 * (nb ? nb : 1), sizeof *eq), *state = calloc((size_t)(nstate ? nstate : 1), sizeof *state);
  if (!bs0 || !eq || !state) {
    free(bs0);
    free(eq);
    free(state);
    rc = hd_sim_fail(s, HD_ENOMEM, "cannot restore '%s': out of memory", path);
    goto done;
  }
  for (size_t i = 0; i < nb; i++) {
    double o[CHK_BODY_DOUBLES];
    get(&r, o, sizeof o);
    body_from(o, &bs0[i]);
  }
  get(&r, eq, sizeof(double) * 6 * nb);
  get(&r, state, sizeof(double) * nstate);
  uint32_t failed = get_u32(&r);
  if (r.bad || r.at + 8 != n) {
    rc = hd_sim_fail(s, HD_EIO, "checkpoint '%s' is damaged (size %zu bytes, expected %zu)", path, n, r.at + 8);
  } else {
    /* A new initial pose is a new reference for the joints: the integrator
     * is made anew at it. */
    int moved = memcmp(bs0, s->bs0, nb * sizeof *bs0) != 0;
    memcpy(s->bs0, bs0, nb * sizeof *bs0);
    memcpy(s->eq_disp, eq, 6 * nb * sizeof *eq);
    char msg[512] = "";
    if (moved && (rc = hd_sim_remake_integrator(s, msg, sizeof msg))) {
      hd_sim_fail(s, rc, "cannot restore '%s': %s", path, msg);
    } else {
      memcpy(s->state, state, sizeof(double) * nstate);
      s->started = 1;
      s->failed = failed != 0;
      s->errmsg[0] = 0;
      rc = hd_sim_state_changed(s);
    }
  }
  free(bs0);
  free(eq);
  free(state);
done:
  free(data);
  return rc;
}
