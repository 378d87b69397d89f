/* `hydrode bem MESH --periods LIST [--headings LIST] -o ROOT`: the panel BEM
 * solver over a list of wave periods, written as WAMIT ROOT.1 / ROOT.3
 * (docs/cli.md, docs/theory/bem.md). */
#define _POSIX_C_SOURCE 200809L

#include <hydrode/hd_bem.h>
#include <hydrode/hd_error.h>
#include <hydrode/hd_mesh.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "app/cli.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void usage(FILE *f) {
  fprintf(f,
          "usage: hydrode bem MESH --periods LIST -o ROOT [--headings LIST] [--rho RHO] [--g G]\n"
          "                   [--ref X,Y,Z] [--panel-size H]\n"
          "\n"
          "Radiation (A, B, A(0), A(inf)) and, with --headings, excitation of the hull in\n"
          "MESH (.gdf, .stl or barge:PRESET) in deep water; writes ROOT.1 and ROOT.3 (WAMIT\n"
          "format, ULEN 1) that hydro-info and scenes read.\n"
          "  --periods   wave periods in s: START:STEP:END or a comma list\n"
          "  --headings  wave headings in degrees (direction travelled to), same forms\n"
          "  --rho, --g  water density (1025 kg/m^3) and gravity (9.81 m/s^2)\n"
          "  --ref       point the moments are about (m, default 0,0,0)\n"
          "  --panel-size  panel size of a barge:PRESET mesh (m, default 1)\n");
}

/* START:STEP:END (END included to within STEP/1000) or a,b,c; -1 on bad text. */
static int parse_list(const char *s, double **out) {
  char *e;
  double a = strtod(s, &e);
  if (e == s) return -1;
  if (*e == ':') {
    const char *s2 = e + 1;
    double st = strtod(s2, &e);
    if (e == s2 || *e != ':' || !(st > 0)) return -1;
    const char *s3 = e + 1;
    double b = strtod(s3, &e);
    if (e == s3 || *e || b < a) return -1;
    int n = (int)floor((b - a) / st + 1e-3) + 1;
    if (n > 100000) return -1;
    *out = malloc(sizeof **out * n);
    if (!*out) return -1;
    for (int k = 0; k < n; k++) (*out)[k] = a + k * st;
    return n;
  }
  int n = 1;
  for (const char *c = s; *c; c++) n += *c == ',';
  *out = malloc(sizeof **out * n);
  if (!*out) return -1;
  const char *p = s;
  for (int k = 0; k < n; k++) {
    (*out)[k] = strtod(p, &e);
    if (e == p || (k < n - 1 && *e != ',') || (k == n - 1 && *e)) {
      free(*out);
      return -1;
    }
    p = e + 1;
  }
  return n;
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int app_cmd_bem(int argc, char **argv) {
  const char *path = NULL, *root = NULL, *plist = NULL, *hlist = NULL;
  hd_bem_def def = hd_bem_default();
  double h = 1.0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      usage(stdout);
      return APP_EXIT_OK;
    }
    int takes = !strcmp(a, "-o") || !strcmp(a, "--periods") || !strcmp(a, "--headings") ||
                !strcmp(a, "--rho") || !strcmp(a, "--g") || !strcmp(a, "--ref") ||
                !strcmp(a, "--panel-size");
    if (takes && !v) {
      fprintf(stderr, "hydrode: bem: %s needs a value\n", a);
      return APP_EXIT_INPUT;
    }
    char *e = NULL;
    if (!strcmp(a, "-o")) root = v;
    else if (!strcmp(a, "--periods")) plist = v;
    else if (!strcmp(a, "--headings")) hlist = v;
    else if (!strcmp(a, "--rho")) def.rho = strtod(v, &e);
    else if (!strcmp(a, "--g")) def.g = strtod(v, &e);
    else if (!strcmp(a, "--panel-size")) h = strtod(v, &e);
    else if (!strcmp(a, "--ref")) {
      if (sscanf(v, "%lf,%lf,%lf", &def.ref[0], &def.ref[1], &def.ref[2]) != 3) {
        fprintf(stderr, "hydrode: bem: --ref: '%s' is not X,Y,Z\n", v);
        return APP_EXIT_INPUT;
      }
    } else if (a[0] == '-') {
      fprintf(stderr, "hydrode: bem: unknown option '%s'\n", a);
      usage(stderr);
      return APP_EXIT_INPUT;
    } else if (!path) {
      path = a;
      continue;
    } else {
      fprintf(stderr, "hydrode: bem: unexpected argument '%s'\n", a);
      return APP_EXIT_INPUT;
    }
    if (e && *e) {
      fprintf(stderr, "hydrode: bem: %s: '%s' is not a number\n", a, v);
      return APP_EXIT_INPUT;
    }
    i++;
  }
  if (!path || !root || !plist) {
    fprintf(stderr, "hydrode: bem: MESH, --periods and -o are required\n");
    usage(stderr);
    return APP_EXIT_INPUT;
  }
  double *per = NULL, *head = NULL;
  int nw = parse_list(plist, &per), nh = 0;
  if (nw < 1) {
    fprintf(stderr, "hydrode: bem: --periods: '%s' is not START:STEP:END or a comma list\n", plist);
    return APP_EXIT_INPUT;
  }
  for (int k = 0; k < nw; k++)
    if (!(per[k] > 0) || !isfinite(per[k])) {
      fprintf(stderr, "hydrode: bem: --periods: period %g s is not positive\n", per[k]);
      free(per);
      return APP_EXIT_INPUT;
    }
  if (hlist && (nh = parse_list(hlist, &head)) < 1) {
    fprintf(stderr, "hydrode: bem: --headings: '%s' is not START:STEP:END or a comma list\n", hlist);
    free(per);
    return APP_EXIT_INPUT;
  }
  char err[1024] = "";
  hd_mesh *m = NULL;
  if (!strncmp(path, "barge:", 6)) {
    hd_barge_def d;
    if (hd_barge_preset(path + 6, &d)) {
      fprintf(stderr, "hydrode: bem: unknown barge preset '%s' (box, owc4 or iti)\n", path + 6);
      free(per);
      free(head);
      return APP_EXIT_INPUT;
    }
    d.panel_size = h;
    m = hd_barge_mesh(&d, err, sizeof err);
  } else {
    m = hd_mesh_read(path, err, sizeof err);
  }
  int rc = APP_EXIT_OK;
  /* frequencies ascending = periods descending */
  double *w = malloc(sizeof *w * nw), *A = malloc(sizeof *A * 36 * nw),
         *B = malloc(sizeof *B * 36 * nw), A0[36], Ainf[36], Bx[36];
  double complex *X = nh ? malloc(sizeof *X * 6 * (size_t)nh * nw) : NULL;
  if (!m || !w || !A || !B || (nh && !X)) {
    app_report(path, m ? "out of memory" : err);
    rc = APP_EXIT_INPUT;
    goto done;
  }
  for (int k = 0; k < nh; k++) head[k] *= M_PI / 180;
  for (int k = 0; k < nw; k++) w[k] = 2 * M_PI / per[nw - 1 - k];
  printf("hydrode bem: %s, %d panels, %d periods, %d headings\n", path, m->npanel, nw, nh);
  double t0 = now();
  int bad = hd_bem_radiation(m, &def, 0.0, A0, Bx, err, sizeof err);
  if (!bad) bad = hd_bem_radiation(m, &def, INFINITY, Ainf, Bx, err, sizeof err);
  for (int k = 0; k < nw && !bad; k++) {
    bad = hd_bem_radiation(m, &def, w[k], A + 36 * k, B + 36 * k, err, sizeof err);
    if (!bad && nh)
      bad = hd_bem_excitation(m, &def, w[k], nh, head, X + 6 * (size_t)nh * k, NULL, NULL, err,
                              sizeof err);
    fprintf(stderr, "\r  period %d/%d (%.3f s)  %.1f s elapsed", k + 1, nw, 2 * M_PI / w[k],
            now() - t0);
  }
  fprintf(stderr, "\n");
  if (bad) {
    app_report(path, err);
    rc = bad == HD_ENUMERIC ? APP_EXIT_NUMERIC : APP_EXIT_INPUT;
    goto done;
  }
  hd_bem_table t = {def.rho, def.g, nw, w, A, B, A0, Ainf, nh, head, X, NULL, 0};
  if (hd_bem_write_wamit(root, &t, err, sizeof err)) {
    app_report(root, err);
    rc = APP_EXIT_INPUT;
    goto done;
  }
  printf("wrote %s.1%s in %.2f s\n", root, nh ? " and .3" : "", now() - t0);
done:
  hd_mesh_free(m);
  free(per);
  free(head);
  free(w);
  free(A);
  free(B);
  free(X);
  return rc;
}
