/* `hydrode linearize SCENE [--at equilibrium|trim|T] [--closed-loop] ...
 * -o ROOT`: the linear model of the scene about an operating point
 * (hd_sim_linearize), written as ROOT.mat and ROOT.json, and its modes
 * printed as a table (docs/linearization.md, docs/cli.md). */
#include <hydrode/hydrode.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/cli.h"

#define MAX_NAMES 256

static void usage(FILE *f) {
  fprintf(f,
          "usage: hydrode linearize SCENE [--at equilibrium|trim|T] [--closed-loop] [--azimuths N]\n"
          "                         [--with-azimuth] [--inputs LIST] [--outputs LIST] [--all-modes]\n"
          "                         [--set KEY=VALUE]... -o ROOT\n"
          "Linear model x' = A x + B u, y = C x + D u about an operating point, by central finite\n"
          "differences (error estimate printed); writes ROOT.mat (MATLAB, libmatio) and ROOT.json and\n"
          "prints the modes: natural frequency, damped period, damping ratio, the bodies' share of the\n"
          "mode and its dominant DOFs (--all-modes: also the radiation and controller modes).\n"
          "  --at equilibrium  the static equilibrium, at rest (default)\n"
          "  --at trim         the turbine's steady state in the scene's steady wind (rotor speed held;\n"
          "                    torque below rated, pitch above; --closed-loop: with the controller)\n"
          "  --at T            the state the scene's run has at T s\n"
          "  --closed-loop     the native controller's law and states join the model\n"
          "  --azimuths N      average over N rotor azimuths (default 1)\n"
          "  --with-azimuth    the rotor azimuth is a state (else only its speed)\n"
          "  --inputs LIST     comma-separated input names (hydrode channels SCENE --inputs)\n"
          "  --outputs LIST    comma-separated channel names (hydrode channels SCENE)\n");
}

/* Splits a comma-separated list into names (in place); the count, or -1. */
static int split(char *text, const char **names, int cap) {
  int n = 0;
  for (char *p = text; p && *p;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = '\0';
    while (*p == ' ') p++;
    if (*p) {
      if (n == cap) return -1;
      names[n++] = p;
    }
    p = comma ? comma + 1 : NULL;
  }
  return n;
}

/* The sim of the scene, with its initial displacements and velocities
 * zeroed when the point is the equilibrium (as `hydrode equilibrium`). */
static hd_model *load(const char *scene, const char **sets, int nset, int at_rest, char *err, size_t errlen) {
  if (!at_rest) return hd_model_load(scene, sets, nset, err, errlen);
  hd_model *probe = hd_model_load(scene, sets, nset, err, errlen);
  if (!probe) return NULL;
  char (*extra)[96] = calloc((size_t)2 * probe->nbody + 1, sizeof *extra);
  const char **all = calloc((size_t)nset + 2 * probe->nbody + 2, sizeof *all);
  hd_model *m = NULL;
  if (extra && all) {
    int n = 0;
    for (int i = 0; i < nset; i++) all[n++] = sets[i];
    for (int b = 0; b < probe->nbody; b++)
      if (probe->body[b].has_initial) {
        snprintf(extra[2 * b], sizeof extra[0], "bodies[%d].initial_displacement=[0,0,0,0,0,0]", b);
        snprintf(extra[2 * b + 1], sizeof extra[0], "bodies[%d].initial_velocity=[0,0,0,0,0,0]", b);
        all[n++] = extra[2 * b];
        all[n++] = extra[2 * b + 1];
      }
    m = hd_model_load(scene, all, n, err, errlen);
  } else
    snprintf(err, errlen, "out of memory");
  hd_model_free(probe);
  free(extra);
  free(all);
  return m;
}

static void print_modes(const hd_linear *l, int all) {
  hd_mode *md = NULL;
  int n = 0;
  if (hd_linear_modes(l, &md, &n)) {
    fprintf(stderr, "hydrode: linearize: the eigenvalues of A did not converge\n");
    return;
  }
  int shown = 0, hidden = 0;
  printf("\n mode   freq (Hz)   period (s)      zeta   body  dominant DOFs (participation)\n");
  for (int k = 0; k < n; k++) {
    /* Modes of the radiation or controller states (the bodies' part of the
     * participation under a quarter) and rigid-body zeros are left out
     * unless asked for. */
    if (!all && (md[k].body_share < 0.25 || md[k].freq < 1e-9)) {
      hidden++;
      continue;
    }
    shown++;
    char per[32];
    if (isfinite(md[k].period)) snprintf(per, sizeof per, "%12.4f", md[k].period);
    else snprintf(per, sizeof per, "%12s", md[k].re > 0 ? "(unstable)" : "(real)");
    printf(" %4d  %10.5f %s  %8.5f  %4.0f%% ", k + 1, md[k].freq, per, md[k].zeta, 100 * md[k].body_share);
    for (int q = 0; q < 3 && md[k].dof[q] >= 0; q++)
      if (q == 0 || md[k].share[q] >= 0.01) printf(" %s %.2f", l->x_name[md[k].dof[q]], md[k].share[q]);
    printf("\n");
  }
  if (hidden) printf(" (%d more modes of the radiation, controller or rigid-body zero states: --all-modes)\n", hidden);
  (void)shown;
  free(md);
}

int app_cmd_linearize(int argc, char **argv) {
  const char *scene = NULL, *root = NULL, *at = "equilibrium";
  const char **sets = calloc((size_t)argc + 1, sizeof *sets);
  const char *inputs[MAX_NAMES], *outputs[MAX_NAMES];
  int nset = 0, all_modes = 0, code = APP_EXIT_OK;
  hd_lin_opts o = hd_lin_default();
  if (!sets) return APP_EXIT_INPUT;
  for (int i = 1; i < argc && code == APP_EXIT_OK; i++) {
    const char *a = argv[i];
    int more = i + 1 < argc;
    if (strcmp(a, "--set") == 0 && more) sets[nset++] = argv[++i];
    else if (strncmp(a, "--set=", 6) == 0) sets[nset++] = a + 6;
    else if (strcmp(a, "--at") == 0 && more) at = argv[++i];
    else if (strcmp(a, "--closed-loop") == 0) o.closed_loop = 1;
    else if (strcmp(a, "--with-azimuth") == 0) o.with_azimuth = 1;
    else if (strcmp(a, "--all-modes") == 0) all_modes = 1;
    else if (strcmp(a, "--azimuths") == 0 && more) {
      double v;
      if (!app_parse_number(argv[++i], &v) || v < 1 || v > 360 || v != floor(v)) {
        fprintf(stderr, "hydrode: linearize: --azimuths: '%s' is not a whole number from 1 to 360\n", argv[i]);
        code = APP_EXIT_INPUT;
      } else
        o.azimuths = (int)v;
    } else if ((strcmp(a, "--inputs") == 0 || strcmp(a, "--outputs") == 0) && more) {
      int is_in = a[2] == 'i';
      int n = split(argv[++i], is_in ? inputs : outputs, MAX_NAMES);
      if (n <= 0) {
        fprintf(stderr, "hydrode: linearize: %s: expected 1 to %d comma-separated names, got '%s'\n", a, MAX_NAMES,
                argv[i]);
        code = APP_EXIT_INPUT;
      } else if (is_in) {
        o.inputs = inputs;
        o.ninput = n;
      } else {
        o.outputs = outputs;
        o.noutput = n;
      }
    } else if ((strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) && more) root = argv[++i];
    else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
      usage(stdout);
      free(sets);
      return APP_EXIT_OK;
    } else if (a[0] != '-' && !scene) scene = a;
    else {
      fprintf(stderr, "hydrode: linearize: unexpected argument '%s'\n", a);
      usage(stderr);
      code = APP_EXIT_INPUT;
    }
  }
  double t_at = 0;
  int at_time = 0, at_trim = strcmp(at, "trim") == 0;
  if (code == APP_EXIT_OK && !at_trim && strcmp(at, "equilibrium") != 0) {
    if (!app_parse_number(at, &t_at) || t_at < 0) {
      fprintf(stderr, "hydrode: linearize: --at: expected equilibrium, trim or a time >= 0 s, got '%s'\n", at);
      code = APP_EXIT_INPUT;
    }
    at_time = 1;
  }
  if (code == APP_EXIT_OK && (!scene || !root)) {
    fprintf(stderr, "hydrode: linearize: %s\n", !scene ? "no scene given" : "no output root given (-o ROOT)");
    usage(stderr);
    code = APP_EXIT_INPUT;
  }
  char err[2048];
  hd_model *m = NULL;
  hd_sim *s = NULL;
  if (code == APP_EXIT_OK && !(m = load(scene, sets, nset, !at_time, err, sizeof err))) {
    app_report(scene, err);
    code = APP_EXIT_INPUT;
  }
  if (code == APP_EXIT_OK && !(s = hd_sim_create(m, err, sizeof err))) {
    app_report(scene, err);
    code = APP_EXIT_INPUT;
  }
  /* The operating point. */
  if (code == APP_EXIT_OK && at_time) {
    while (code == APP_EXIT_OK && hd_sim_time(s) < t_at - 1e-9 * fmax(1.0, t_at))
      if (hd_sim_step(s)) {
        app_report(scene, hd_sim_last_error(s));
        code = APP_EXIT_NUMERIC;
      }
    if (code == APP_EXIT_OK) printf("%s: operating point: the run's state at t = %.6g s\n", scene, hd_sim_time(s));
  } else if (code == APP_EXIT_OK) {
    hd_equilibrium_info ei = {0, 0};
    if (hd_sim_equilibrium(s, &ei)) {
      app_report(scene, hd_sim_last_error(s));
      code = APP_EXIT_NUMERIC;
    } else if (!at_trim)
      printf("%s: operating point: static equilibrium (%d iterations, residual %.3g N)\n", scene, ei.iterations,
             ei.residual);
    hd_trim_info ti;
    if (code == APP_EXIT_OK && at_trim) {
      int rc = hd_sim_trim(s, o.closed_loop, &ti);
      if (rc) {
        app_report(scene, hd_sim_last_error(s));
        code = rc == HD_EINVAL ? APP_EXIT_INPUT : APP_EXIT_NUMERIC;
      } else
        printf("%s: operating point: trim%s in %d iterations, residual %.3g: rotor %.4f rpm, generator torque "
               "%.1f N m, pitch %.4f deg (%s)\n",
               scene, o.closed_loop ? " with the controller" : "", ti.iterations, ti.residual,
               ti.rotor_speed * 30 / M_PI, ti.gen_torque, ti.pitch * 180 / M_PI,
               ti.pitch_regulated ? "pitch regulated" : "torque regulated");
    }
  }
  hd_linear *l = NULL;
  if (code == APP_EXIT_OK && !(l = hd_sim_linearize(s, &o, err, sizeof err))) {
    app_report(scene, err);
    code = APP_EXIT_INPUT;
  }
  if (code == APP_EXIT_OK) {
    printf("%d states, %d inputs, %d outputs (%s, %d azimuth%s) in %.3f s; finite-difference error %.2g (%s)\n",
           l->nx, l->nu, l->ny, l->closed_loop ? "closed loop" : "open loop", l->azimuths,
           l->azimuths == 1 ? "" : "s", l->seconds, l->fd_error, l->fd_row);
    char path[4200];
    snprintf(path, sizeof path, "%s.mat", root);
    if (hd_linear_write_mat(l, path, err, sizeof err)) {
      fprintf(stderr, "hydrode: linearize: %s\n", err);
      code = APP_EXIT_INPUT;
    }
    snprintf(path, sizeof path, "%s.json", root);
    if (code == APP_EXIT_OK && hd_linear_write_json(l, path, err, sizeof err)) {
      fprintf(stderr, "hydrode: linearize: %s\n", err);
      code = APP_EXIT_INPUT;
    }
    if (code == APP_EXIT_OK) {
      printf("wrote %s.mat and %s.json\n", root, root);
      print_modes(l, all_modes);
    }
  }
  hd_linear_free(l);
  if (hd_sim_destroy(s) && code == APP_EXIT_OK) code = APP_EXIT_NUMERIC;
  hd_model_free(m);
  free(sets);
  return code;
}
