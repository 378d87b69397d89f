/* `hydrode bem MESH-or-SCENE [MORE ...] --periods LIST [--headings LIST] -o ROOT`: the
 * panel BEM solver over a list of wave periods, frequencies spread over
 * threads, written as WAMIT ROOT.1 / ROOT.3 / ROOT.hst (and ROOT.h5 with
 * --h5) (docs/cli.md, docs/theory/bem.md). Several meshes are several bodies
 * (modes 1 .. 6N). */
#define _GNU_SOURCE

#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <hydrode/hd_model.h>
#include <complex.h>
#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "app/cli.h"
#include "app/progress.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void usage(FILE *f) {
  fprintf(f,
          "usage: hydrode bem MESH-or-SCENE [MESH-or-SCENE ...] (--periods LIST | --frequencies LIST)\n"
          "                   -o ROOT\n"
          "                   [--headings LIST]\n"
          "                   [--rho RHO] [--g G] [--ref X,Y,Z] [--panel-size H] [--sectors N]\n"
          "                   [--body NAME]\n"
          "                   [--threads N] [--no-lid] [--no-symmetry] [--digits N] [--h5] [-q]\n"
          "                   [--depth H] [--pistons D]\n"
          "\n"
          "Radiation (A, B, A(0), A(inf)), hydrostatics and, with --headings, excitation of\n"
          "the hull in MESH (.gdf, .stl, barge:PRESET with PRESET box, owc4 or iti, or\n"
          "revolve:R,Z/R,Z/... a hull of revolution, its profile in m from the top down) or in\n"
          "a SCENE's hydro.mesh block, in deep water; writes ROOT.1, ROOT.3 and ROOT.hst\n"
          "(WAMIT format, ULEN 1) that hydro-info and scenes read, the excitation's\n"
          "Froude-Krylov and scattering parts in ROOT.3fk and ROOT.3sc, and ROOT.h5 (BEMIO).\n"
          "Several meshes are several bodies solved together (modes 1 .. 6N, in order).\n"
          "  --periods    wave periods in s: a comma list of values and START:STEP:END ranges\n"
          "  --frequencies  or radian frequencies in rad/s, same forms\n"
          "  --headings   wave headings in degrees (direction travelled to), same forms\n"
          "  --rho, --g   water density and gravity (a scene's own, else 1025 and 9.81)\n"
          "  --ref        point the moments are about (m; a scene's hydro reference_point,\n"
          "               else 0,0,0); with several bodies once for all or once per body\n"
          "  --panel-size panel size of a barge:PRESET or revolve: mesh (m, default 1)\n"
          "  --sectors    panels round a revolve: mesh (default: from the panel size, a\n"
          "               multiple of 4)\n"
          "  --body       the scene body whose mesh is solved (default: the first with one)\n"
          "  --threads    frequencies solved at once (default: the processors online)\n"
          "  --no-lid     no interior lid against irregular frequencies (default: the\n"
          "               generator's lid (barge:, revolve:), or the lid panels at z = 0 of\n"
          "               a mesh file)\n"
          "  --no-symmetry  solve the full system even when the hull is symmetric\n"
          "  --pistons D  a barge:PRESET's chambers open to the deck as piston bodies: plates D m\n"
          "               below still water (e.g. 0.05), bodies 2.. about each chamber's centre\n"
          "  --digits     significant digits written (default 7, as WAMIT's own files)\n"
          "  --h5         also write ROOT.h5 (WEC-Sim BEMIO)\n"
          "  -q           no progress bar\n"
          "  --depth      water depth in m (default inf: deep water); finite depth writes no\n"
          "               A(0), A(inf) (not available there)\n");
}

/* An app_parse_list list in a new array (*out, caller frees); -1 on bad text. */
#define LIST_MAX 100000
static int parse_list(const char *s, double **out) {
  *out = malloc(sizeof **out * LIST_MAX);
  int n = *out ? app_parse_list(s, *out, LIST_MAX) : -1;
  if (n < 0) {
    free(*out);
    *out = NULL;
  }
  return n;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}


/* ---- the frequencies, spread over threads ---------------------------------- */

/* Job k: 0 is w = 0, 1 is w = infinity, 2 + j the finite w[j]. Every job
 * writes only its own slots, so the results do not depend on the thread
 * count or the order the jobs finish in. */
typedef struct pool {
  const hd_bem_solver *s;
  int nw, nh, n6;
  const double *w, *head;
  double *A, *B, *A0, *Ainf;
  double complex *X, *Xfk;
  pthread_mutex_t lock;
  int next, done, failed;
  int err_rc;
  char err[1024];
} pool;

static void *worker(void *arg) {
  pool *p = arg;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    int k = p->failed ? p->nw + 2 : p->next++;
    pthread_mutex_unlock(&p->lock);
    if (k >= p->nw + 2) return NULL;
    char err[1024] = "";
    size_t nn = (size_t)p->n6 * p->n6;
    int rc;
    if (k < 2 && !p->A0) rc = 0; /* finite depth: no limits */
    else if (k == 0) rc = hd_bem_solver_solve_bodies(p->s, 0.0, 0, NULL, p->A0, NULL, NULL, NULL, NULL, NULL, err, sizeof err);
    else if (k == 1)
      rc = hd_bem_solver_solve_bodies(p->s, INFINITY, 0, NULL, p->Ainf, NULL, NULL, NULL, NULL, NULL, err, sizeof err);
    else {
      int j = k - 2;
      rc = hd_bem_solver_solve_bodies(p->s, p->w[j], p->nh, p->head, p->A + nn * j, p->B + nn * j,
                        p->nh ? p->X + (size_t)p->n6 * p->nh * j : NULL,
                        p->nh ? p->Xfk + (size_t)p->n6 * p->nh * j : NULL, NULL, NULL, err, sizeof err);
    }
    pthread_mutex_lock(&p->lock);
    p->done++;
    if (rc && !p->failed) {
      p->failed = 1;
      p->err_rc = rc;
      snprintf(p->err, sizeof p->err, "%s", err);
    }
    pthread_mutex_unlock(&p->lock);
  }
}

static void bar(int done, int total, double t0, double est) {
  char b[31];
  int n = total > 0 ? 30 * done / total : 30;
  for (int i = 0; i < 30; i++) b[i] = i < n ? '#' : ' ';
  b[30] = '\0';
  double el = app_wall_now() - t0;
  double left = done > 2 ? el * (total - done) / done : est - el;
  fprintf(stderr, "\r[%s] %d/%d frequencies, %.0f s elapsed, ~%.0f s left\033[K", b, done, total, el,
          left > 0 ? left : 0);
}

/* BLAS threads inside our own frequency threads would oversubscribe the
 * cores and could make the sums' order depend on the thread count: ask
 * OpenBLAS (when it is the BLAS) for one thread per call. */
static void single_threaded_blas(void) {
  void (*set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (set) set(1);
}

/* ---- the mesh -------------------------------------------------------------- */

static hd_mesh *copy_mesh(const hd_mesh *m) {
  hd_mesh *empty = hd_mesh_alloc(0, 0);
  hd_mesh *c = empty ? hd_mesh_merge(m, empty) : NULL;
  hd_mesh_free(empty);
  return c;
}

/* The hull and, when there is one, its lid; rho, g, ref from a scene. */
static int load_mesh(const char *path, double h, int nsector, const char *body, hd_mesh **hull, hd_mesh **lid,
                     double *rho, double *g, double ref[3], int *scene, char *err, size_t errlen) {
  *hull = *lid = NULL;
  *scene = 0;
  int gen = app_mesh_generate(path, h, nsector, hull, lid, err, errlen);
  if (gen) return gen > 0 ? 0 : -1;
  if (app_is_mesh_file(path)) {
    /* A mesh file may carry its lid panels (all vertices at z = 0), as
     * WAMIT's do: they go to the solver only, and the hull is re-oriented
     * alone (the lid's edges would join it where it meets the waterline). */
    hd_mesh *m = hd_mesh_read(path, err, errlen);
    if (!m) return -1;
    int rc = hd_mesh_split_lid(m, 1e-9, hull, lid);
    hd_mesh_free(m);
    if (rc) {
      snprintf(err, errlen, "out of memory");
      return -1;
    }
    if (*lid) hd_mesh_orient(*hull);
    return 0;
  }
  *scene = 1;
  hd_model *md = hd_model_load(path, NULL, 0, err, errlen);
  if (!md) return -1;
  int rc = -1;
  const hd_mesh_body *mb = NULL;
  for (int i = 0; md->meshes && i < md->meshes->n && !mb; i++)
    if (!body || !strcmp(md->body[md->meshes->item[i].body].name, body)) mb = &md->meshes->item[i];
  if (!mb) {
    if (body) snprintf(err, errlen, "no body '%s' with a hydro.mesh block", body);
    else snprintf(err, errlen, "no body has a hydro.mesh block");
  } else {
    *hull = copy_mesh(mb->mesh);
    if (mb->lid) *lid = copy_mesh(mb->lid);
    *rho = md->rho;
    *g = md->g;
    for (int c = 0; c < 3; c++) ref[c] = md->hydro[mb->hydro].ref[c];
    rc = (*hull && (!mb->lid || *lid)) ? 0 : -1;
    if (rc) snprintf(err, errlen, "out of memory");
  }
  hd_model_free(md);
  return rc;
}

#define MAX_BODIES 16

int app_cmd_bem(int argc, char **argv) {
  const char *paths[MAX_BODIES] = {NULL}, *path = NULL, *root = NULL, *plist = NULL, *flist = NULL, *hlist = NULL, *body = NULL;
  hd_bem_def def = hd_bem_default();
  double h = 1.0, rho = NAN, g = NAN, ref[3] = {NAN, NAN, NAN}, refs[MAX_BODIES][3];
  int npath = 0, nref = 0;
  double pdepth = 0; /* --pistons: chamber pistons this deep (m), 0 none */
  int threads = (int)sysconf(_SC_NPROCESSORS_ONLN), digits = 7, h5 = 0, quiet = 0, nsector = 0;
  if (threads < 1) threads = 1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      usage(stdout);
      return APP_EXIT_OK;
    }
    if (!strcmp(a, "--no-lid")) { def.lid = 0; continue; }
    if (!strcmp(a, "--no-symmetry")) { def.symmetry = 0; continue; }
    if (!strcmp(a, "--h5")) { h5 = 1; continue; }
    if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) { quiet = 1; continue; }
    int takes = !strcmp(a, "-o") || !strcmp(a, "--periods") || !strcmp(a, "--frequencies") ||
                !strcmp(a, "--headings") ||
                !strcmp(a, "--rho") || !strcmp(a, "--g") || !strcmp(a, "--ref") ||
                !strcmp(a, "--panel-size") || !strcmp(a, "--threads") || !strcmp(a, "--digits") ||
                !strcmp(a, "--body") || !strcmp(a, "--depth") || !strcmp(a, "--pistons") ||
                !strcmp(a, "--sectors");
    if (takes && !v) {
      fprintf(stderr, "hydrode: bem: %s needs a value\n", a);
      return APP_EXIT_INPUT;
    }
    char *e = NULL;
    if (!strcmp(a, "-o")) root = v;
    else if (!strcmp(a, "--periods")) plist = v;
    else if (!strcmp(a, "--frequencies")) flist = v;
    else if (!strcmp(a, "--headings")) hlist = v;
    else if (!strcmp(a, "--body")) body = v;
    else if (!strcmp(a, "--rho")) rho = strtod(v, &e);
    else if (!strcmp(a, "--g")) g = strtod(v, &e);
    else if (!strcmp(a, "--panel-size")) h = strtod(v, &e);
    else if (!strcmp(a, "--depth")) def.depth = strtod(v, &e);
    else if (!strcmp(a, "--pistons")) pdepth = strtod(v, &e);
    else if (!strcmp(a, "--sectors")) {
      long n = strtol(v, &e, 10);
      if (!*e && (n < 3 || n > 100000)) {
        fprintf(stderr, "hydrode: bem: --sectors: %s is out of range (3 to 100000)\n", v);
        return APP_EXIT_INPUT;
      }
      nsector = (int)n;
    } else if (!strcmp(a, "--threads") || !strcmp(a, "--digits")) {
      long n = strtol(v, &e, 10);
      if (!*e && (n < 1 || n > (a[2] == 't' ? 256 : 17))) {
        fprintf(stderr, "hydrode: bem: %s: %s is out of range (%s)\n", a, v,
                a[2] == 't' ? "1 to 256" : "1 to 17");
        return APP_EXIT_INPUT;
      }
      if (a[2] == 't') threads = (int)n;
      else digits = (int)n;
    } else if (!strcmp(a, "--ref")) {
      if (sscanf(v, "%lf,%lf,%lf", &ref[0], &ref[1], &ref[2]) != 3) {
        fprintf(stderr, "hydrode: bem: --ref: '%s' is not X,Y,Z\n", v);
        return APP_EXIT_INPUT;
      }
      if (nref == MAX_BODIES) {
        fprintf(stderr, "hydrode: bem: --ref: more than %d given\n", MAX_BODIES);
        return APP_EXIT_INPUT;
      }
      for (int c = 0; c < 3; c++) refs[nref][c] = ref[c];
      nref++;
    } else if (a[0] == '-') {
      fprintf(stderr, "hydrode: bem: unknown option '%s'\n", a);
      usage(stderr);
      return APP_EXIT_INPUT;
    } else if (npath < MAX_BODIES) {
      paths[npath++] = a;
      path = paths[0];
      continue;
    } else {
      fprintf(stderr, "hydrode: bem: unexpected argument '%s' (at most %d bodies)\n", a, MAX_BODIES);
      return APP_EXIT_INPUT;
    }
    if (e && *e) {
      fprintf(stderr, "hydrode: bem: %s: '%s' is not a number\n", a, v);
      return APP_EXIT_INPUT;
    }
    i++;
  }
  if (pdepth != 0 && (npath != 1 || strncmp(paths[0], "barge:", 6) || nref > 1 || !(pdepth > 0))) {
    fprintf(stderr, "hydrode: bem: --pistons needs one barge:PRESET mesh, a depth > 0 and at most "
                    "one --ref (the hull's)\n");
    return APP_EXIT_INPUT;
  }
  if (nref > 1 && nref != npath) {
    fprintf(stderr, "hydrode: bem: --ref: given %d times for %d bodies (once for all, or once per "
                    "body)\n", nref, npath);
    return APP_EXIT_INPUT;
  }
  if (!path || !root || !plist == !flist) {
    fprintf(stderr, "hydrode: bem: MESH, -o and one of --periods and --frequencies are required\n");
    usage(stderr);
    return APP_EXIT_INPUT;
  }
  const char *lname = plist ? "--periods" : "--frequencies";
  double *per = NULL, *head = NULL;
  int nw = parse_list(plist ? plist : flist, &per), nh = 0;
  if (nw < 1) {
    fprintf(stderr, "hydrode: bem: %s: '%s' is not a comma list of values and START:STEP:END ranges\n", lname,
            plist ? plist : flist);
    return APP_EXIT_INPUT;
  }
  /* per[] becomes the frequencies, ascending and distinct. */
  for (int k = 0; k < nw; k++) {
    if (!(per[k] > 0) || !isfinite(per[k])) {
      fprintf(stderr, "hydrode: bem: %s: %g is not positive\n", lname, per[k]);
      free(per);
      return APP_EXIT_INPUT;
    }
    if (plist) per[k] = 2 * M_PI / per[k];
  }
  qsort(per, (size_t)nw, sizeof *per, cmp_double);
  for (int k = 1; k < nw; k++)
    if (per[k] <= per[k - 1] * (1 + 1e-12)) {
      fprintf(stderr, "hydrode: bem: %s: %g is listed twice\n", lname,
              plist ? 2 * M_PI / per[k] : per[k]);
      free(per);
      return APP_EXIT_INPUT;
    }
  if (hlist && (nh = parse_list(hlist, &head)) < 1) {
    fprintf(stderr, "hydrode: bem: --headings: '%s' is not a comma list of values and START:STEP:END ranges\n", hlist);
    free(per);
    return APP_EXIT_INPUT;
  }
  char err[1024] = "";
  hd_mesh *hull[MAX_BODIES] = {NULL}, *lid[MAX_BODIES] = {NULL}, *both[MAX_BODIES] = {NULL};
  const hd_mesh *solve_mesh[MAX_BODIES];
  hd_mesh *phull = NULL;           /* --pistons: the hull's wetted surface without the plates */
  int pist_open[MAX_BODIES] = {0}; /* --pistons: 1 + the opening of body b's piston, 0 the hull */
  hd_bem_solver *solver = NULL;
  double *w = NULL, *A = NULL, *B = NULL, *A0 = NULL, *Ainf = NULL, *C = NULL;
  double complex *X = NULL, *Xfk = NULL;
  int rc = APP_EXIT_OK, scene = 0, nb = npath, n6 = 6 * npath, anylid = 0;
  size_t nn = (size_t)n6 * n6;
  double srho = 1025, sg = 9.81, sref[MAX_BODIES][3] = {{0, 0, 0}}, bref[MAX_BODIES][3];
  for (int b = 0; b < nb; b++) {
    double brho = 1025, bg = 9.81;
    if (load_mesh(paths[b], h, nsector, body, &hull[b], &lid[b], &brho, &bg, sref[b], &scene, err, sizeof err)) {
      app_report(paths[b], err);
      rc = APP_EXIT_INPUT;
      goto done;
    }
    if (b == 0 || scene) srho = brho, sg = bg;
    anylid |= lid[b] != NULL;
  }
  /* --pistons: the chambers' water columns as bodies 2 .. 1 + n, each
   * about its chamber's centre at z = 0; the hull's hydrostatics stay the
   * open barge's (its waterplane without the chambers). */
  if (pdepth > 0) {
    hd_barge_def bd;
    hd_barge_preset(paths[0] + 6, &bd);
    bd.panel_size = h;
    hd_mesh *pm[HD_BARGE_MAX_OPENINGS] = {NULL};
    int np = 0, prc = hd_bem_owc_pistons(&bd, pdepth, &phull, pm, &np, err, sizeof err);
    if (!prc && 1 + np > MAX_BODIES) {
      snprintf(err, sizeof err, "%d chambers: more than %d bodies", np, MAX_BODIES);
      prc = HD_EINVAL;
    }
    if (prc) {
      for (int k = 0; k < np; k++) hd_mesh_free(pm[k]);
      app_report(paths[0], err);
      rc = APP_EXIT_INPUT;
      goto done;
    }
    for (int k = 0, o = 0; k < np; k++, o++) {
      while (bd.open[o].cap_depth > 0) o++; /* capped openings have no piston */
      hull[1 + k] = pm[k];
      pist_open[1 + k] = 1 + o;
      sref[1 + k][0] = bd.open[o].center[0];
      sref[1 + k][1] = bd.open[o].center[1];
      sref[1 + k][2] = 0;
      paths[1 + k] = paths[0];
    }
    nb = 1 + np;
    n6 = 6 * nb;
    nn = (size_t)n6 * n6;
  }
  def.rho = isnan(rho) ? srho : rho;
  def.g = isnan(g) ? sg : g;
  for (int b = 0; b < nb; b++)
    for (int c = 0; c < 3; c++)
      bref[b][c] = nref == 0 || pist_open[b] ? sref[b][c] : refs[nref > 1 ? b : 0][c];
  for (int c = 0; c < 3; c++) def.ref[c] = bref[0][c];
  /* The lid joins the hull in the solver's copy only; hydrostatics use the hull. */
  for (int b = 0; b < nb; b++) {
    const hd_mesh *sh = b == 0 && phull ? phull : hull[b];
    if (lid[b] && def.lid && !(both[b] = hd_mesh_merge(sh, lid[b]))) {
      app_report(paths[b], "out of memory");
      rc = APP_EXIT_NUMERIC;
      goto done;
    }
    solve_mesh[b] = both[b] ? both[b] : sh;
  }
  double t0 = app_wall_now();
  if ((rc = hd_bem_solver_create_bodies(solve_mesh, nb, &def, (const double(*)[3])bref, &solver,
                                        err, sizeof err))) {
    app_report(path, err);
    rc = rc == HD_ENOMEM ? APP_EXIT_NUMERIC : APP_EXIT_INPUT;
    goto done;
  }
  double t_setup = app_wall_now() - t0;
  hd_bem_info info;
  hd_bem_solver_info(solver, nh, &info);
  int deep = !(def.depth > 0 && isfinite(def.depth)), nlim = deep ? 2 : 0; /* A(0), A(inf) */
  if (threads > nw + nlim) threads = nw + nlim;
  single_threaded_blas();
  double est = hd_bem_solver_estimate(solver, nh);
  double mem = (double)info.bytes_shared + (double)threads * info.bytes_per_solve;
  char what[64] = "";
  if (nb > 1) snprintf(what, sizeof what, " (%d bodies%s)", nb, phull ? ": hull and chamber pistons" : "");
  printf("hydrode bem: %s%s: %d wetted panels, %d lid panels%s, symmetry %s%s%s: %d system%s of %d "
         "unknowns\n",
         path, what, info.npanel, info.nlid, anylid && !def.lid ? " (lid off)" : "",
         info.symmetry ? "" : "none", info.symmetry & HD_BEM_SYM_X ? "x = 0 " : "",
         info.symmetry & HD_BEM_SYM_Y ? "y = 0" : "", info.nsystem, info.nsystem > 1 ? "s" : "",
         info.nunknown);
  printf("  %d periods%s, %d heading%s, %d thread%s; estimate "
         "%.0f s and %.0f MB of solver arrays (set-up took %.1f s)\n",
         nw, deep ? " + the zero and infinite frequency" : " (finite depth: no zero or infinite frequency)",
         nh, nh == 1 ? "" : "s", threads, threads > 1 ? "s" : "",
         est * (nw + nlim) / threads, mem / 1048576.0, t_setup);
  fflush(stdout);
  w = malloc(sizeof *w * nw);
  A = malloc(sizeof *A * nn * nw);
  B = malloc(sizeof *B * nn * nw);
  A0 = malloc(sizeof *A0 * nn);
  Ainf = malloc(sizeof *Ainf * nn);
  C = calloc(nn, sizeof *C);
  X = nh ? malloc(sizeof *X * n6 * (size_t)nh * nw) : NULL;
  Xfk = nh ? malloc(sizeof *Xfk * n6 * (size_t)nh * nw) : NULL;
  if (!w || !A || !B || !A0 || !Ainf || !C || (nh && (!X || !Xfk))) {
    app_report(path, "out of memory");
    rc = APP_EXIT_NUMERIC;
    goto done;
  }
  for (int k = 0; k < nh; k++) head[k] *= M_PI / 180;
  for (int k = 0; k < nw; k++) w[k] = per[k];
  pool p = {solver, nw, nh, n6, w, head, A, B, deep ? A0 : NULL, deep ? Ainf : NULL, X, Xfk,
            PTHREAD_MUTEX_INITIALIZER, 0, 0, 0, 0, ""};
  pthread_t *tid = malloc(sizeof *tid * threads);
  int started = 0;
  double t1 = app_wall_now();
  for (int k = 0; tid && k < threads; k++) started += pthread_create(&tid[started], NULL, worker, &p) == 0;
  if (started == 0) worker(&p);
  int tty = isatty(2) && !quiet;
  for (;;) {
    pthread_mutex_lock(&p.lock);
    int d = p.done, f = p.failed;
    pthread_mutex_unlock(&p.lock);
    if (tty) bar(d, nw + 2, t1, est * (nw + nlim) / threads);
    if (d >= nw + 2 || (f && started == 0)) break;
    if (f) break;
    struct timespec ts = {0, 100000000};
    nanosleep(&ts, NULL);
  }
  for (int k = 0; k < started; k++) pthread_join(tid[k], NULL);
  free(tid);
  if (tty) fprintf(stderr, "\n");
  if (p.failed) {
    app_report(path, p.err);
    rc = p.err_rc == HD_ENUMERIC ? APP_EXIT_NUMERIC : APP_EXIT_INPUT;
    goto done;
  }
  /* Each body's buoyancy restoring about its own reference point, on the
   * diagonal block (bodies are not coupled hydrostatically). */
  const double zero[3] = {0, 0, 0};
  hd_barge_def pd;
  if (phull) hd_barge_preset(paths[0] + 6, &pd);
  for (int b = 0; b < nb; b++) {
    hd_mesh_hydrostatics hs;
    if (pist_open[b]) { /* the chamber's own waterplane, about its centre */
      const hd_barge_opening *o = &pd.open[pist_open[b] - 1];
      double S = o->size[0] * o->size[1], rg = def.rho * def.g;
      memset(hs.C, 0, sizeof hs.C);
      hs.C[14] = rg * S;
      hs.C[21] = rg * S * o->size[1] * o->size[1] / 12;
      hs.C[28] = rg * S * o->size[0] * o->size[0] / 12;
    } else {
      hd_mesh_hydrostatics_compute(hull[b], def.rho, def.g, bref[b], 0.0, zero, &hs);
    }
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) C[(size_t)n6 * (6 * b + i) + 6 * b + j] = hs.C[6 * i + j];
  }
  hd_bem_table t = {def.rho, def.g, nw, w, A, B, deep ? A0 : NULL, deep ? Ainf : NULL,
                    nh, head, X, C, digits, Xfk, nb};
  if (hd_bem_write_wamit(root, &t, err, sizeof err)) {
    app_report(root, err);
    rc = APP_EXIT_INPUT;
    goto done;
  }
  char h5path[4200];
  snprintf(h5path, sizeof h5path, "%s.h5", root);
  if (h5 && hd_bem_write_bemio(h5path, &t, err, sizeof err)) {
    app_report(h5path, err);
    rc = APP_EXIT_INPUT;
    goto done;
  }
  printf("wrote %s.1%s, .hst%s in %.1f s (%.2f s per frequency per thread)\n", root,
         nh ? ", .3, .3fk, .3sc" : "", h5 ? ", .h5" : "", app_wall_now() - t0, (app_wall_now() - t1) * threads / (nw + nlim));
done:
  hd_bem_solver_free(solver);
  hd_mesh_free(phull);
  for (int b = 0; b < nb; b++) {
    hd_mesh_free(hull[b]);
    hd_mesh_free(lid[b]);
    hd_mesh_free(both[b]);
  }
  free(per);
  free(head);
  free(w);
  free(A);
  free(B);
  free(A0);
  free(Ainf);
  free(C);
  free(X);
  free(Xfk);
  (void)scene;
  return rc;
}
