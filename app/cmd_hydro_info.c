/* `hydrode hydro-info ROOT`: read a WAMIT database and print what a user
 * should look at before trusting it: sizes, frequency grid, limits present,
 * symmetry, negative diagonals, single-frequency spikes (the usual trace of
 * irregular frequencies), excitation grid and hydrostatic diagonals.
 *
 * Spike rule (documented in docs/cli.md): for a diagonal series y_k = A_ii(w_k)
 * or B_ii(w_k) on the finite frequencies, an interior point is a spike when
 *   |y_k - (y_{k-1} + y_{k+1})/2| > 5 v_k   and   > 1e-3 max_k |y_k|,
 * where v_k is the mean |y_{m+1} - y_m| over the up to four intervals
 * m = k-3, k-2, k+1, k+2 that exist (the intervals that do not touch k). On a
 * smooth curve the second difference is O(h^2) against O(h) for v_k, even at
 * a peak (about v_k / 4), so only points that jump away from both neighbours
 * are flagged; the floor keeps round-off on near-zero series quiet. A spike
 * wider than one frequency step is not caught. */
#define _POSIX_C_SOURCE 200809L

#include "app/cli.h"
#include "hydro/hydro_db.h"
#include "hydro/radiation.h"
#include "hydro/radiation_irf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define SPIKE_FACTOR 5.0    /* deviation / local variation that makes a spike */
#define SPIKE_FLOOR 1e-3    /* deviation must also exceed this fraction of max |y| */
#define UNIFORM_TOL 1e-3    /* relative spread of frequency steps still called uniform */
#define TEXT_LIST_MAX 12    /* frequencies listed per DOF in the text report */

static void usage(FILE *f) {
  fprintf(f,
          "usage: hydrode hydro-info ROOT [--rho RHO] [--g G] [--ulen L] [--json] [--radiation]\n"
          "\n"
          "Reads ROOT.1 (required), ROOT.3 and ROOT.hst (optional) and prints a sanity report.\n"
          "  --rho RHO   water density used to redimensionalise, kg/m^3 (default 1025)\n"
          "  --g G       gravity, m/s^2 (default 9.80665)\n"
          "  --ulen L    WAMIT length scale ULEN, m (default 1)\n"
          "  --json      print the report as one JSON object\n"
          "  --radiation also fit the radiation state space of every body and print the\n"
          "              fit report (order, errors of K(t) and B(w), poles) per DOF pair\n");
}

static int bad_usage(const char *what, const char *arg) {
  fprintf(stderr, "hydrode: hydro-info: %s '%s'\n\n", what, arg);
  usage(stderr);
  return APP_EXIT_INPUT;
}

/* One flagged value: a negative diagonal or a spike. */
typedef enum { AT_FREQ, AT_ZERO, AT_INF } hi_where;

typedef struct hi_finding {
  char mat;       /* 'A' or 'B' */
  int dof;        /* 0-based */
  hi_where where; /* w = db->w[k], w = 0 or w = inf */
  double w;       /* rad/s when where == AT_FREQ */
  double value;   /* the coefficient */
  double ref;     /* negative: max |diagonal| of that DOF; spike: mean of neighbours */
} hi_finding;

typedef struct hi_list {
  hi_finding *f;
  int n, cap;
} hi_list;

/* Worst asymmetry |Mij - Mji| / max|M| of a family of matrices. */
typedef struct hi_asym {
  double ratio;
  int i, j;       /* 0-based, i < j */
  hi_where where;
  double w;
} hi_asym;

typedef struct hi_report {
  double w_min, w_max, dw, dw_min, dw_max;
  int uniform;
  hi_asym asym_A, asym_B;
  hi_list neg, spike;
  int x_matches_w; /* excitation frequencies equal the radiation ones */
} hi_report;

static int list_push(hi_list *l, hi_finding f) {
  if (l->n == l->cap) {
    int cap = l->cap ? 2 * l->cap : 32;
    hi_finding *p = realloc(l->f, (size_t)cap * sizeof *p);
    if (!p)
      return -1;
    l->f = p;
    l->cap = cap;
  }
  l->f[l->n++] = f;
  return 0;
}

static void asym_update(hi_asym *a, const double *M, int n, hi_where where, double w) {
  double mx = 0;
  for (int q = 0; q < n * n; q++)
    mx = fmax(mx, fabs(M[q]));
  if (mx == 0)
    return;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double r = fabs(M[i * n + j] - M[j * n + i]) / mx;
      if (r > a->ratio) {
        a->ratio = r;
        a->i = i;
        a->j = j;
        a->where = where;
        a->w = w;
      }
    }
}

/* Negative diagonal entries of the A or B family for DOF d. */
static int find_negative(const hd_hydro_db *db, char mat, int d, hi_list *out) {
  const int n = db->ndof;
  const double *M = mat == 'A' ? db->A : db->B;
  double mx = 0;
  for (int k = 0; k < db->nw; k++)
    mx = fmax(mx, fabs(M[(size_t)k * n * n + (size_t)d * n + d]));
  if (mat == 'A') {
    if (db->has_A0 && db->A0[d * n + d] < 0 &&
        list_push(out, (hi_finding){'A', d, AT_ZERO, 0, db->A0[d * n + d], mx}))
      return -1;
    if (db->has_Ainf && db->Ainf[d * n + d] < 0 &&
        list_push(out, (hi_finding){'A', d, AT_INF, 0, db->Ainf[d * n + d], mx}))
      return -1;
  }
  for (int k = 0; k < db->nw; k++) {
    double v = M[(size_t)k * n * n + (size_t)d * n + d];
    if (v < 0 && list_push(out, (hi_finding){mat, d, AT_FREQ, db->w[k], v, mx}))
      return -1;
  }
  return 0;
}

/* The spike rule of the file comment, on the diagonal series of DOF d. */
static int find_spikes(const hd_hydro_db *db, char mat, int d, hi_list *out) {
  const int n = db->ndof, nw = db->nw;
  const double *M = mat == 'A' ? db->A : db->B;
  if (nw < 5)
    return 0;
#define Y(k) M[(size_t)(k) * n * n + (size_t)d * n + d]
  double mx = 0;
  for (int k = 0; k < nw; k++)
    mx = fmax(mx, fabs(Y(k)));
  for (int k = 1; k + 1 < nw; k++) {
    double mean = 0.5 * (Y(k - 1) + Y(k + 1));
    double dev = fabs(Y(k) - mean);
    const int m[4] = {k - 3, k - 2, k + 1, k + 2};
    double v = 0;
    int cnt = 0;
    for (int q = 0; q < 4; q++)
      if (m[q] >= 0 && m[q] + 1 < nw) {
        v += fabs(Y(m[q] + 1) - Y(m[q]));
        cnt++;
      }
    v = cnt ? v / cnt : 0;
    if (dev > SPIKE_FACTOR * v && dev > SPIKE_FLOOR * mx &&
        list_push(out, (hi_finding){mat, d, AT_FREQ, db->w[k], Y(k), mean}))
      return -1;
  }
#undef Y
  return 0;
}

static int analyse(const hd_hydro_db *db, hi_report *r) {
  const int n = db->ndof, nw = db->nw;
  memset(r, 0, sizeof *r);
  if (nw > 0) {
    r->w_min = db->w[0];
    r->w_max = db->w[nw - 1];
  }
  if (nw > 1) {
    r->dw = (r->w_max - r->w_min) / (nw - 1);
    r->dw_min = r->dw_max = db->w[1] - db->w[0];
    for (int k = 1; k < nw; k++) {
      double h = db->w[k] - db->w[k - 1];
      r->dw_min = fmin(r->dw_min, h);
      r->dw_max = fmax(r->dw_max, h);
    }
    r->uniform = r->dw_max - r->dw_min <= UNIFORM_TOL * r->dw;
  }
  if (db->has_A0)
    asym_update(&r->asym_A, db->A0, n, AT_ZERO, 0);
  if (db->has_Ainf)
    asym_update(&r->asym_A, db->Ainf, n, AT_INF, 0);
  for (int k = 0; k < nw; k++) {
    asym_update(&r->asym_A, db->A + (size_t)k * n * n, n, AT_FREQ, db->w[k]);
    asym_update(&r->asym_B, db->B + (size_t)k * n * n, n, AT_FREQ, db->w[k]);
  }
  for (int m = 0; m < 2; m++)
    for (int d = 0; d < n; d++)
      if (find_negative(db, "AB"[m], d, &r->neg) || find_spikes(db, "AB"[m], d, &r->spike))
        return -1;
  r->x_matches_w = db->nwx == nw;
  for (int k = 0; r->x_matches_w && k < nw; k++)
    r->x_matches_w = fabs(db->wx[k] - db->w[k]) <= 1e-9 * db->w[k];
  return 0;
}

/* "5 (pitch)" or "11 (body 2 pitch)", 1-based as in the WAMIT files. */
static const char *dof_label(const hd_hydro_db *db, int d, char *buf, size_t len) {
  static const char *const name[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  if (db->nbody == 1)
    snprintf(buf, len, "%d (%s)", d + 1, name[d % 6]);
  else
    snprintf(buf, len, "%d (body %d %s)", d + 1, d / 6 + 1, name[d % 6]);
  return buf;
}

static const char *where_text(hi_where where, double w, char *buf, size_t len) {
  if (where == AT_ZERO)
    snprintf(buf, len, "w = 0");
  else if (where == AT_INF)
    snprintf(buf, len, "w = inf");
  else
    snprintf(buf, len, "w = %.4g rad/s", w);
  return buf;
}

/* Text: one line per (matrix, DOF) with its flagged frequencies. */
static void print_findings(const hd_hydro_db *db, const hi_list *l, const char *what,
                           int negative) {
  if (l->n == 0) {
    printf("  %s: none\n", what);
    return;
  }
  printf("  %s: %d\n", what, l->n);
  for (int a = 0; a < l->n;) {
    int b = a;
    while (b < l->n && l->f[b].mat == l->f[a].mat && l->f[b].dof == l->f[a].dof)
      b++;
    char lab[64];
    printf("    %c DOF %s, %d at w =", l->f[a].mat, dof_label(db, l->f[a].dof, lab, sizeof lab),
           b - a);
    for (int q = a; q < b && q < a + TEXT_LIST_MAX; q++)
      printf("%s %s", q > a ? "," : "",
             l->f[q].where == AT_ZERO  ? "0"
             : l->f[q].where == AT_INF ? "inf"
                                       : (snprintf(lab, sizeof lab, "%.4g", l->f[q].w), lab));
    if (b - a > TEXT_LIST_MAX)
      printf(", ...");
    printf(" rad/s");
    if (negative) { /* how negative, against the size of that series */
      double lo = l->f[a].value;
      for (int q = a; q < b; q++)
        lo = fmin(lo, l->f[q].value);
      printf("; most negative %.4g", lo);
      if (l->f[a].ref > 0)
        printf(" = %.2g of max |diagonal|", lo / l->f[a].ref);
    }
    printf("\n");
    a = b;
  }
}

/* The share of each diagonal B's area beyond the table (the truncated
 * radiation kernel misses it), hd_irf_tail_fraction. */
static void print_tail(const hd_hydro_db *db) {
  if (db->nw < 3) return;
  const int n = db->ndof;
  printf("  B beyond the table (w > %.4g rad/s), share of its area with the tail B(w_max) (w_max/w)^p:\n",
         db->w[db->nw - 1]);
  for (int d = 0; d < n; d++) {
    double p, f = hd_irf_tail_fraction(db->w, db->B + (size_t)d * n + d, db->nw, n * n, &p);
    char lab[64];
    dof_label(db, d, lab, sizeof lab);
    if (isnan(f) && isnan(p)) printf("    %-20s n/a (B not of one sign at the end)\n", lab);
    else if (isnan(f)) printf("    %-20s not decaying at the table's end (log-log slope %+.2f)\n", lab, -p);
    else printf("    %-20s %6.2f %%  (p %.2f)\n", lab, 100 * f, p);
  }
}

static void json_tail(const hd_hydro_db *db) {
  const int n = db->ndof;
  printf(",\n  \"b_tail_fraction\": [");
  for (int d = 0; d < n; d++) {
    double p, f = db->nw >= 3 ? hd_irf_tail_fraction(db->w, db->B + (size_t)d * n + d, db->nw, n * n, &p) : NAN;
    if (isnan(f)) printf("%snull", d ? ", " : "");
    else printf("%s%.6g", d ? ", " : "", f);
  }
  printf("]");
}

static void print_text(const char *root, const hd_hydro_db *db, const hi_report *r) {
  const int n = db->ndof;
  char lab[64], wt[64];
  printf("WAMIT database %s (rho %g kg/m^3, g %g m/s^2, ulen %g m)\n", root, db->rho, db->g,
         db->ulen);
  printf("bodies: %d, DOFs: %d\n", db->nbody, n);
  printf("radiation (%s.1):\n", root);
  if (db->nw == 0)
    printf("  frequencies: none (only limits)\n");
  else if (db->nw == 1)
    printf("  frequencies: 1, w = %.5g rad/s\n", r->w_min);
  else if (r->uniform)
    printf("  frequencies: %d, %.5g .. %.5g rad/s, uniform spacing %.5g rad/s\n", db->nw,
           r->w_min, r->w_max, r->dw);
  else
    printf("  frequencies: %d, %.5g .. %.5g rad/s, non-uniform spacing %.5g .. %.5g rad/s\n",
           db->nw, r->w_min, r->w_max, r->dw_min, r->dw_max);
  printf("  A(0): %s, A(inf): %s\n", db->has_A0 ? "present" : "absent",
         db->has_Ainf ? "present" : "absent");
  if (db->has_A0) {
    printf("  A(0) diagonal:");
    for (int d = 0; d < n; d++)
      printf(" %.4e", db->A0[d * n + d]);
    printf("\n");
  }
  if (db->has_Ainf) {
    printf("  A(inf) diagonal:");
    for (int d = 0; d < n; d++)
      printf(" %.4e", db->Ainf[d * n + d]);
    printf("\n");
  }
  const hi_asym *as[2] = {&r->asym_A, &r->asym_B};
  for (int m = 0; m < 2; m++) {
    if (as[m]->ratio == 0)
      printf("  symmetry %c: exact\n", "AB"[m]);
    else
      printf("  symmetry %c: max |Mij-Mji|/max|M| = %.3e at (%d,%d), %s\n", "AB"[m],
             as[m]->ratio, as[m]->i + 1, as[m]->j + 1,
             where_text(as[m]->where, as[m]->w, wt, sizeof wt));
  }
  print_findings(db, &r->neg, "negative diagonals", 1);
  print_findings(db, &r->spike, "spikes (possible irregular frequencies)", 0);
  print_tail(db);
  if (db->nwx == 0) {
    printf("excitation (%s.3): absent\n", root);
  } else {
    printf("excitation (%s.3):\n", root);
    printf("  headings: %d, %.6g .. %.6g deg\n", db->nhead, db->head[0] * 180 / M_PI,
           db->head[db->nhead - 1] * 180 / M_PI);
    printf("  frequencies: %d, %.5g .. %.5g rad/s, %s the radiation frequencies\n", db->nwx,
           db->wx[0], db->wx[db->nwx - 1], r->x_matches_w ? "same as" : "different from");
  }
  if (!db->has_C) {
    printf("hydrostatics (%s.hst): absent\n", root);
  } else {
    printf("hydrostatics (%s.hst): C diagonal\n", root);
    for (int d = 0; d < n; d++)
      printf("  C%-3d %-22s %.6e\n", d + 1, dof_label(db, d, lab, sizeof lab), db->C[d * n + d]);
  }
}

static void json_string(const char *s) {
  putchar('"');
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      printf("\\%c", c);
    else if (c < 0x20)
      printf("\\u%04x", c);
    else
      putchar(c);
  }
  putchar('"');
}

static void json_where(hi_where where, double w) {
  if (where == AT_ZERO)
    printf("\"w\": 0, \"limit\": \"zero\"");
  else if (where == AT_INF)
    printf("\"w\": null, \"limit\": \"infinity\"");
  else
    printf("\"w\": %.9g", w);
}

static void json_findings(const hi_list *l, const char *refname) {
  printf("[");
  for (int q = 0; q < l->n; q++) {
    const hi_finding *f = &l->f[q];
    printf("%s{\"matrix\": \"%c\", \"dof\": %d, ", q ? ", " : "", f->mat, f->dof + 1);
    json_where(f->where, f->w);
    printf(", \"value\": %.9g, \"%s\": %.9g}", f->value, refname, f->ref);
  }
  printf("]");
}

static void json_diag(const double *M, int n) {
  printf("[");
  for (int d = 0; d < n; d++)
    printf("%s%.9g", d ? ", " : "", M[d * n + d]);
  printf("]");
}

static void print_json(const char *root, const hd_hydro_db *db, const hi_report *r) {
  const int n = db->ndof;
  printf("{\"root\": ");
  json_string(root);
  printf(", \"rho\": %.9g, \"g\": %.9g, \"ulen\": %.9g, \"nbody\": %d, \"ndof\": %d,\n", db->rho,
         db->g, db->ulen, db->nbody, n);
  printf(" \"radiation\": {\"nw\": %d", db->nw);
  if (db->nw > 0)
    printf(", \"w_min\": %.9g, \"w_max\": %.9g", r->w_min, r->w_max);
  if (db->nw > 1)
    printf(", \"uniform\": %s, \"dw\": %.9g, \"dw_min\": %.9g, \"dw_max\": %.9g",
           r->uniform ? "true" : "false", r->dw, r->dw_min, r->dw_max);
  printf(", \"has_A0\": %s, \"has_Ainf\": %s", db->has_A0 ? "true" : "false",
         db->has_Ainf ? "true" : "false");
  if (db->has_A0) {
    printf(", \"A0_diagonal\": ");
    json_diag(db->A0, n);
  }
  if (db->has_Ainf) {
    printf(", \"Ainf_diagonal\": ");
    json_diag(db->Ainf, n);
  }
  const hi_asym *as[2] = {&r->asym_A, &r->asym_B};
  for (int m = 0; m < 2; m++) {
    printf(",\n  \"asymmetry_%c\": {\"ratio\": %.9g", "AB"[m], as[m]->ratio);
    if (as[m]->ratio > 0) {
      printf(", \"i\": %d, \"j\": %d, ", as[m]->i + 1, as[m]->j + 1);
      json_where(as[m]->where, as[m]->w);
    }
    printf("}");
  }
  printf(",\n  \"negative_diagonals\": ");
  json_findings(&r->neg, "max_abs_diagonal");
  printf(",\n  \"spikes\": ");
  json_findings(&r->spike, "neighbour_mean");
  json_tail(db);
  printf("},\n \"excitation\": ");
  if (db->nwx == 0) {
    printf("null");
  } else {
    printf("{\"nhead\": %d, \"head_min_deg\": %.9g, \"head_max_deg\": %.9g, \"nw\": %d, "
           "\"w_min\": %.9g, \"w_max\": %.9g, \"same_as_radiation\": %s}",
           db->nhead, db->head[0] * 180 / M_PI, db->head[db->nhead - 1] * 180 / M_PI, db->nwx,
           db->wx[0], db->wx[db->nwx - 1], r->x_matches_w ? "true" : "false");
  }
  printf(",\n \"hydrostatics\": ");
  if (!db->has_C) {
    printf("null");
  } else {
    printf("{\"C_diagonal\": ");
    json_diag(db->C, n);
    printf("}");
  }
  printf("}\n");
}

/* A positive finite number, whole argument. */
static int positive(const char *s, double *out) {
  char *end;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || !isfinite(v) || v <= 0)
    return -1;
  *out = v;
  return 0;
}

int app_cmd_hydro_info(int argc, char **argv) {
  const char *root = NULL;
  double rho = 1025, g = 9.80665, ulen = 1;
  int json = 0, radiation = 0;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    static const char *const valued[3] = {"--rho", "--g", "--ulen"};
    double *dest[3] = {&rho, &g, &ulen};
    int matched = 0;
    for (int o = 0; o < 3 && !matched; o++) {
      size_t len = strlen(valued[o]);
      if (strncmp(arg, valued[o], len) != 0 || (arg[len] != '\0' && arg[len] != '='))
        continue;
      matched = 1;
      const char *v = arg[len] == '=' ? arg + len + 1 : (i + 1 < argc ? argv[++i] : NULL);
      if (!v)
        return bad_usage("option needs a value:", arg);
      if (positive(v, dest[o]) != 0)
        return bad_usage("option needs a positive number, got", v);
    }
    if (matched)
      continue;
    if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
      usage(stdout);
      return APP_EXIT_OK;
    } else if (strcmp(arg, "--json") == 0) {
      json = 1;
    } else if (strcmp(arg, "--radiation") == 0) {
      radiation = 1;
    } else if (arg[0] == '-' && arg[1] != '\0') {
      return bad_usage("unknown option", arg);
    } else if (!root) {
      root = arg;
    } else {
      return bad_usage("unexpected argument", arg);
    }
  }
  if (!root) {
    fprintf(stderr, "hydrode: hydro-info: missing ROOT\n\n");
    usage(stderr);
    return APP_EXIT_INPUT;
  }

  char err[4608];
  hd_hydro_db *db = hd_wamit_read(root, rho, g, ulen, err, sizeof err);
  if (!db) {
    fprintf(stderr, "hydrode: %s\n", err); /* the reader's message names the file */
    return APP_EXIT_INPUT;
  }
  hi_report r;
  int code = APP_EXIT_OK;
  if (analyse(db, &r) != 0) {
    fprintf(stderr, "hydrode: hydro-info: out of memory\n");
    code = APP_EXIT_INPUT;
  } else if (json) {
    print_json(root, db, &r);
  } else {
    print_text(root, db, &r);
  }
  for (int b = 0; radiation && code == APP_EXIT_OK && b < db->nbody; b++) {
    char msg[512];
    /* The fit does not depend on the sim's step; 0.0125 s only sizes the
     * unused convolution table. */
    hd_radiation *rad = hd_radiation_build(db, b, HD_RADIATION_STATE_SPACE, 60, 0.0125, NULL, msg, sizeof msg);
    if (!rad) {
      fprintf(stderr, "hydrode: %s: body %d: %s\n", root, b + 1, msg);
      code = APP_EXIT_NUMERIC;
      break;
    }
    FILE *out = json ? stderr : stdout; /* keep stdout one JSON object */
    fprintf(out, "body %d ", b + 1);
    hd_radiation_report(rad, out);
    hd_radiation_free(rad);
  }
  free(r.neg.f);
  free(r.spike.f);
  hd_hydro_db_free(db);
  return code;
}
