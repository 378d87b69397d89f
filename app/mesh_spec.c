/* hydrode CLI — meshes named by a generator on the command line, the same
 * for mesh-info and bem: barge:PRESET (the barge family) and
 * revolve:R,Z/R,Z/... (a hull of revolution, top down). */
#include <hydrode/hd_mesh.h>
#include <stdio.h>
#include <string.h>

#include "app/cli.h"

int app_mesh_generate(const char *spec, double panel_size, int nsector, hd_mesh **hull,
                      hd_mesh **lid, char *err, size_t errlen) {
  *hull = NULL;
  if (lid) *lid = NULL;
  if (!strncmp(spec, "barge:", 6)) {
    hd_barge_def d;
    if (hd_barge_preset(spec + 6, &d)) {
      snprintf(err, errlen, "unknown barge preset '%s' (box, owc4 or iti)", spec + 6);
      return -1;
    }
    d.panel_size = panel_size;
    if (!(*hull = hd_barge_mesh(&d, err, errlen))) return -1;
    if (lid && !(*lid = hd_barge_lid(&d, err, errlen))) return -1;
    return 1;
  }
  if (!strncmp(spec, "revolve:", 8)) {
    hd_revolution_def d;
    if (hd_revolution_parse(spec + 8, &d, err, errlen)) return -1;
    d.panel_size = panel_size;
    d.nsector = nsector;
    if (!(*hull = hd_revolution_mesh(&d, err, errlen))) return -1;
    /* A body without a waterplane (submerged) has no lid and needs none:
     * the radius where the profile meets z = 0. */
    double rwl = 0;
    for (int k = 0; k + 1 < d.npoint; k++)
      if (d.z[k] >= 0 && d.z[k + 1] <= 0 && d.z[k] > d.z[k + 1])
        rwl = d.r[k] + (d.r[k + 1] - d.r[k]) * d.z[k] / (d.z[k] - d.z[k + 1]);
    if (lid && rwl > 0 && !(*lid = hd_revolution_lid(&d, err, errlen))) return -1;
    return 1;
  }
  return 0;
}
