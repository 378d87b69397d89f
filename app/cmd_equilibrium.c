/* `hydrode equilibrium SCENE [--set K=V]... [--json]`: the static equilibrium
 * of the scene (hd_sim_equilibrium) without its initial displacements: the
 * offsets of every body, the mooring tensions and the residual. */
#include <hydrode/hydrode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"

static int wanted(const char *name) {
  static const char *const motion[] = {"Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw", NULL};
  if (strncmp(name, "FairTen", 7) == 0 || strncmp(name, "AnchTen", 7) == 0) return 1;
  size_t n = strlen(name);
  for (int i = 0; motion[i]; i++) {
    size_t k = strlen(motion[i]);
    if (n > k && strcmp(name + n - k, motion[i]) == 0) return 1;
  }
  return 0;
}

static void usage(FILE *f) {
  fprintf(f, "usage: hydrode equilibrium SCENE [--set KEY=VALUE]... [--json]\n"
             "Solves the static equilibrium (gravity, hydrostatics, mooring, constant forces) and prints\n"
             "every body's offsets, the mooring line tensions and the residual; --json prints one object\n"
             "whose keys are channel names in their output units (m, deg, N).\n");
}

int app_cmd_equilibrium(int argc, char **argv) {
  const char *scene = NULL;
  int json = 0, nset = 0;
  const char **sets = calloc((size_t)argc + 64, sizeof *sets);
  char (*extra)[96] = calloc(64, sizeof *extra);
  if (!sets || !extra) {
    free(sets);
    free(extra);
    return APP_EXIT_INPUT;
  }
  int code = APP_EXIT_OK;
  for (int i = 1; i < argc && code == APP_EXIT_OK; i++) {
    if (strcmp(argv[i], "--json") == 0) json = 1;
    else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) sets[nset++] = argv[++i];
    else if (strncmp(argv[i], "--set=", 6) == 0) sets[nset++] = argv[i] + 6;
    else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
      usage(stdout);
      free(sets);
      free(extra);
      return APP_EXIT_OK;
    } else if (argv[i][0] != '-' && !scene) scene = argv[i];
    else {
      fprintf(stderr, "hydrode: equilibrium: unexpected argument '%s'\n", argv[i]);
      usage(stderr);
      code = APP_EXIT_INPUT;
    }
  }
  if (code == APP_EXIT_OK && !scene) {
    usage(stderr);
    code = APP_EXIT_INPUT;
  }
  char err[1024];
  hd_model *m = NULL;
  if (code == APP_EXIT_OK) {
    /* The equilibrium itself: without the scene's initial displacements. */
    hd_model *probe = hd_model_load(scene, sets, nset, err, sizeof err);
    if (!probe) {
      app_report(scene, err);
      code = APP_EXIT_INPUT;
    } else {
      int nx = 0;
      for (int b = 0; b < probe->nbody && nx < 62; b++)
        if (probe->body[b].has_initial) {
          snprintf(extra[nx], sizeof extra[nx], "bodies[%d].initial_displacement=[0,0,0,0,0,0]", b);
          sets[nset++] = extra[nx++];
          snprintf(extra[nx], sizeof extra[nx], "bodies[%d].initial_velocity=[0,0,0,0,0,0]", b);
          sets[nset++] = extra[nx++];
        }
      hd_model_free(probe);
      sets[nset++] = "simulation.start=initial";
      m = hd_model_load(scene, sets, nset, err, sizeof err);
      if (!m) {
        app_report(scene, err);
        code = APP_EXIT_INPUT;
      }
    }
  }
  hd_sim *s = NULL;
  if (code == APP_EXIT_OK && !(s = hd_sim_create(m, err, sizeof err))) {
    app_report(scene, err);
    code = APP_EXIT_INPUT;
  }
  hd_equilibrium_info info = {0, 0};
  if (code == APP_EXIT_OK && hd_sim_equilibrium(s, &info)) {
    app_report(scene, hd_sim_last_error(s));
    code = APP_EXIT_NUMERIC;
  }
  if (code == APP_EXIT_OK) {
    if (json) printf("{\"iterations\": %d, \"residual\": %.6g", info.iterations, info.residual);
    else printf("%s: static equilibrium in %d iterations, residual %.3g N\n", scene, info.iterations, info.residual);
    for (int i = 0; i < hd_sim_channel_count(s); i++) {
      const char *name = hd_sim_channel_name(s, i);
      if (!wanted(name)) continue;
      double v = hd_sim_channel_value(s, i);
      if (json) printf(", \"%s\": %.9g", name, v);
      else printf("  %-16s %16.6f %s\n", name, v, hd_sim_channel_unit(s, i));
    }
    if (json) printf("}\n");
  }
  hd_sim_destroy(s);
  hd_model_free(m);
  free(sets);
  free(extra);
  return code;
}
