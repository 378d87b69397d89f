/* `hydrode mesh-info MESH-or-SCENE [--json]`: a panel mesh's checks and
 * hydrostatics at its undisplaced position (docs/cli.md). */
#define _POSIX_C_SOURCE 200809L

#include <hydrode/hd_mesh.h>
#include <hydrode/hydrode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "app/cli.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: hydrode mesh-info MESH-or-SCENE [--json] [--rho RHO] [--g G] [--ref X,Y,Z]\n"
          "                         [--mass M --cog X,Y,Z] [--panel-size H] [--sectors N]\n"
          "                         [--write FILE [--lid]]\n"
          "\n"
          "MESH is a WAMIT .gdf or an STL file, barge:PRESET (box, owc4, iti) for the\n"
          "barge generator, or revolve:R,Z/R,Z/... for a hull of revolution (its profile\n"
          "in m from the top down); anything else is a scene: every body with a hydro.mesh block\n"
          "is reported with the scene's rho, g, its mass, centre of mass and hydro\n"
          "reference point.\n"
          "  --rho, --g    water density (1025 kg/m^3) and gravity (9.80665 m/s^2), mesh only\n"
          "  --ref         reference point of the restoring matrix (m, default 0,0,0), mesh only\n"
          "  --mass, --cog adds the gravity terms -m g z_G (C44, C55) and m g x_G, m g y_G\n"
          "                (C46, C56), mesh only (without them: buoyancy only, WAMIT's VCG = 0)\n"
          "  --panel-size  panel size of a barge:PRESET or revolve: mesh (m, default 1)\n"
          "  --sectors     panels round a revolve: mesh (default: from the panel size)\n"
          "  --write       also write the mesh (.gdf or .stl, binary STL with .stlb)\n"
          "  --lid         with --write and a generator: add its BEM lid panels (z = 0),\n"
          "                as WAMIT files carry them (hydrode bem sends them to the solver)\n"
          "  --json        one JSON object\n");
}

static int vec3(const char *s, double v[3]) {
  char *e;
  for (int k = 0; k < 3; k++) {
    v[k] = strtod(s, &e);
    if (e == s || (k < 2 && *e != ',') || (k == 2 && *e != '\0')) return -1;
    s = e + 1;
  }
  return 0;
}

static void print_vec(FILE *f, const double *v, int n) {
  fprintf(f, "[");
  for (int k = 0; k < n; k++) fprintf(f, "%s%.10g", k ? ", " : "", v[k]);
  fprintf(f, "]");
}

/* The BEM mesh-quality numbers (hd_mesh_quality_compute) and their warnings. */
static void report_quality(const hd_mesh_quality *q, int json) {
  if (json) {
    printf(",\n     \"quality\": {\"wetted_panels\": %d, \"size_min\": %.6g, \"size_max\": %.6g, "
           "\"aspect_max\": %.6g, \"aspect_panel\": %d, \"aspect_over\": %d, \"jump_max\": %.6g, "
           "\"jump_panels\": [%d, %d], \"jump_over\": %d, \"warp_max\": %.3g, \"warp_panel\": %d, "
           "\"warp_over\": %d, \"waterline_cut\": %d, \"waterline_cut_panel\": %d}",
           q->nwet, q->size_min, q->size_max, q->aspect_max, q->aspect_panel, q->naspect, q->jump_max,
           q->jump_panel[0], q->jump_panel[1], q->njump, q->warp_max, q->warp_panel, q->nwarp, q->ncross,
           q->cross_panel);
    return;
  }
  printf("  BEM mesh quality      %d wetted panels, sizes %.3g to %.3g m; aspect ratio up to %.3g "
         "(panel %d), neighbour size ratio up to %.3g (panels %d, %d), warp up to %.2g\n",
         q->nwet, q->size_min, q->size_max, q->aspect_max, q->aspect_panel, q->jump_max, q->jump_panel[0],
         q->jump_panel[1], q->warp_max);
  if (q->ncross)
    printf("  warning: %d panels cut by the waterline (first: panel %d): hydrode bem needs a grid line "
           "at z = 0\n", q->ncross, q->cross_panel);
  if (q->naspect)
    printf("  warning: %d panels with aspect ratio (longest edge^2 / area) above %g, up to %.3g (panel "
           "%d): the verification set stops at 18 (docs/theory/bem.md)\n", q->naspect,
           HD_MESH_ASPECT_WARN, q->aspect_max, q->aspect_panel);
  if (q->njump)
    printf("  warning: %d neighbour pairs whose sizes differ by more than %gx, up to %.3gx (panels %d, "
           "%d)\n", q->njump, HD_MESH_JUMP_WARN, q->jump_max, q->jump_panel[0], q->jump_panel[1]);
  if (q->nwarp)
    printf("  warning: %d warped quadrilaterals (vertex off the mean plane by more than %g of the size), "
           "up to %.2g (panel %d): hydrode bem solves their flat projections\n", q->nwarp,
           HD_MESH_WARP_WARN, q->warp_max, q->warp_panel);
}

static void report(const char *label, const hd_mesh *m, const hd_mesh_hydrostatics *h,
                   const char *check, int json, int first) {
  hd_mesh_quality q;
  int has_q = hd_mesh_quality_compute(m, &q) == 0;
  if (json) {
    if (!first) printf(",\n");
    printf("    {\"name\": \"%s\", \"panels\": %d, \"vertices\": %d, \"check\": ", label, m->npanel,
           m->nvert);
    if (check[0]) {
      printf("\"");
      for (const char *c = check; *c; c++) printf(*c == '"' || *c == '\\' ? "\\%c" : "%c", *c);
      printf("\"");
    } else {
      printf("\"ok\"");
    }
    printf(",\n     \"volume\": %.10g, \"wetted_area\": %.10g, \"waterplane_area\": %.10g,\n",
           h->volume, h->wetted_area, h->wp_area);
    printf("     \"center_of_buoyancy\": ");
    print_vec(stdout, h->cob, 3);
    printf(", \"waterplane_centroid\": ");
    print_vec(stdout, h->wp_centroid, 2);
    printf(",\n     \"C\": [");
    for (int i = 0; i < 6; i++) {
      printf("%s", i ? ",\n           " : "");
      print_vec(stdout, h->C + 6 * i, 6);
    }
    printf("]");
    if (has_q) report_quality(&q, 1);
    printf("}");
    return;
  }
  printf("%s: %d panels, %d vertices; check: %s\n", label, m->npanel, m->nvert,
         check[0] ? check : "ok");
  printf("  displaced volume      %14.6f m^3\n", h->volume);
  printf("  centre of buoyancy    (%.6f, %.6f, %.6f) m\n", h->cob[0], h->cob[1], h->cob[2]);
  printf("  waterplane area       %14.6f m^2, centroid (%.6f, %.6f) m\n", h->wp_area,
         h->wp_centroid[0], h->wp_centroid[1]);
  printf("  wetted area           %14.6f m^2\n", h->wetted_area);
  printf("  restoring matrix C (N/m, N/rad, N m/m, N m/rad; WAMIT .hst convention):\n");
  for (int i = 0; i < 6; i++) {
    printf("   ");
    for (int j = 0; j < 6; j++) printf(" %13.6e", h->C[6 * i + j]);
    printf("\n");
  }
  if (has_q) report_quality(&q, 0);
}

int app_cmd_mesh_info(int argc, char **argv) {
  const char *path = NULL, *write = NULL;
  int json = 0;
  double rho = 1025, g = 9.80665, ref[3] = {0, 0, 0}, cog[3] = {0, 0, 0}, mass = 0, h = 1;
  int has_cog = 0, nsector = 0, with_lid = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (strcmp(a, "--json") == 0) {
      json = 1;
    } else if (strcmp(a, "--lid") == 0) {
      with_lid = 1;
    } else if (strcmp(a, "--sectors") == 0) {
      char *e;
      long n = v ? strtol(v, &e, 10) : 0;
      if (!v || e == v || *e || n < 3 || n > 100000) {
        fprintf(stderr, "hydrode: mesh-info: --sectors needs a whole number from 3 to 100000\n");
        return APP_EXIT_INPUT;
      }
      nsector = (int)n;
      i++;
    } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
      usage(stdout);
      return APP_EXIT_OK;
    } else if (strcmp(a, "--rho") == 0 || strcmp(a, "--g") == 0 || strcmp(a, "--mass") == 0 ||
               strcmp(a, "--panel-size") == 0) {
      char *e;
      double x = v ? strtod(v, &e) : 0;
      if (!v || e == v || *e || !(x > 0)) {
        fprintf(stderr, "hydrode: mesh-info: %s needs a number > 0\n", a);
        return APP_EXIT_INPUT;
      }
      if (a[2] == 'r') rho = x;
      else if (a[2] == 'g') g = x;
      else if (a[2] == 'm') mass = x;
      else h = x;
      i++;
    } else if (strcmp(a, "--ref") == 0 || strcmp(a, "--cog") == 0) {
      if (!v || vec3(v, a[2] == 'r' ? ref : cog)) {
        fprintf(stderr, "hydrode: mesh-info: %s needs X,Y,Z\n", a);
        return APP_EXIT_INPUT;
      }
      has_cog |= a[2] == 'c';
      i++;
    } else if (strcmp(a, "--write") == 0) {
      if (!v) {
        fprintf(stderr, "hydrode: mesh-info: --write needs a file name\n");
        return APP_EXIT_INPUT;
      }
      write = v;
      i++;
    } else if (a[0] == '-' || path) {
      fprintf(stderr, "hydrode: mesh-info: unexpected argument '%s'\n\n", a);
      usage(stderr);
      return APP_EXIT_INPUT;
    } else {
      path = a;
    }
  }
  if (!path) {
    usage(stderr);
    return APP_EXIT_INPUT;
  }
  if ((mass > 0) != has_cog) {
    fprintf(stderr, "hydrode: mesh-info: --mass and --cog go together\n");
    return APP_EXIT_INPUT;
  }
  char err[1024] = "", check[512] = "";
  hd_mesh *m = NULL, *lid = NULL;
  int gen = app_mesh_generate(path, h, nsector, &m, with_lid ? &lid : NULL, err, sizeof err);
  if (gen < 0) {
    hd_mesh_free(m);
    hd_mesh_free(lid);
    app_report(path, err);
    return APP_EXIT_INPUT;
  }
  if (with_lid && (!gen || !write)) {
    fprintf(stderr, "hydrode: mesh-info: --lid goes with --write and a generated mesh (barge:, revolve:)\n");
    hd_mesh_free(m);
    hd_mesh_free(lid);
    return APP_EXIT_INPUT;
  }
  int rc = APP_EXIT_OK;
  if (gen || app_is_mesh_file(path)) {
    if (!gen) m = hd_mesh_read(path, err, sizeof err);
    if (!m) {
      app_report(path, err);
      return APP_EXIT_INPUT;
    }
    hd_mesh_check(m, 1e-6, check, sizeof check);
    hd_mesh_hydrostatics hs;
    hd_mesh_hydrostatics_compute(m, rho, g, ref, mass, has_cog ? cog : NULL, &hs);
    if (json) printf("{\"mesh\": \"%s\", \"rho\": %g, \"g\": %g,\n  \"bodies\": [\n", path, rho, g);
    report(path, m, &hs, check, json, 1);
    if (json) printf("\n  ],\n  \"volume\": %.10g, \"waterplane_area\": %.10g, \"center_of_buoyancy\": ", hs.volume, hs.wp_area);
    if (json) {
      print_vec(stdout, hs.cob, 3);
      printf(",\n  \"C\": [");
      for (int i = 0; i < 6; i++) {
        printf("%s", i ? ", " : "");
        print_vec(stdout, hs.C + 6 * i, 6);
      }
      printf("]}\n");
    }
    if (write) {
      size_t wn = strlen(write);
      /* The lid joins the written file only (WAMIT's convention), never the checks above. */
      hd_mesh *out = lid ? hd_mesh_merge(m, lid) : m;
      int r = !out ? (snprintf(err, sizeof err, "out of memory"), HD_ENOMEM)
              : wn > 4 && strcasecmp(write + wn - 4, ".gdf") == 0 ? hd_mesh_write_gdf(out, write, g, err, sizeof err)
              : wn > 5 && strcasecmp(write + wn - 5, ".stlb") == 0 ? hd_mesh_write_stl(out, write, 1, err, sizeof err)
              : wn > 4 && strcasecmp(write + wn - 4, ".stl") == 0 ? hd_mesh_write_stl(out, write, 0, err, sizeof err)
                                                                  : (snprintf(err, sizeof err, "%s: --write needs .gdf, .stl or .stlb", write), HD_EINVAL);
      if (out != m) hd_mesh_free(out);
      if (r) {
        app_report(path, err);
        rc = APP_EXIT_INPUT;
      }
    }
    if (check[0] && !rc) rc = APP_EXIT_INPUT;
    hd_mesh_free(m);
    hd_mesh_free(lid);
    return rc;
  }
  hd_model *md = hd_model_load(path, NULL, 0, err, sizeof err);
  if (!md) {
    app_report(path, err);
    return APP_EXIT_INPUT;
  }
  if (!md->meshes || md->meshes->n == 0) {
    app_report(path, "no body has a hydro.mesh block");
    hd_model_free(md);
    return APP_EXIT_INPUT;
  }
  if (json) printf("{\"scene\": \"%s\", \"rho\": %g, \"g\": %g,\n  \"bodies\": [\n", path, md->rho, md->g);
  hd_mesh_hydrostatics first;
  for (int i = 0; i < md->meshes->n; i++) {
    const hd_mesh_body *mb = &md->meshes->item[i];
    const hd_body_def *b = &md->body[mb->body];
    hd_mesh_hydrostatics hs;
    check[0] = '\0';
    hd_mesh_hydrostatics_compute(mb->mesh, md->rho, md->g, md->hydro[mb->hydro].ref, b->mass, b->com, &hs);
    if (i == 0) first = hs;
    char label[HD_NAME_MAX + 300];
    snprintf(label, sizeof label, "%s (%s)", b->name, mb->source);
    report(label, mb->mesh, &hs, check, json, i == 0);
  }
  if (json) {
    printf("\n  ],\n  \"volume\": %.10g, \"waterplane_area\": %.10g, \"center_of_buoyancy\": ", first.volume,
           first.wp_area);
    print_vec(stdout, first.cob, 3);
    printf(",\n  \"C\": [");
    for (int i = 0; i < 6; i++) {
      printf("%s", i ? ", " : "");
      print_vec(stdout, first.C + 6 * i, 6);
    }
    printf("]}\n");
  }
  hd_model_free(md);
  return rc;
}
