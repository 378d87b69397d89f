/* Relative-velocity viscous drag (drag.h). */
#include "hydro/drag.h"

#include <math.h>

#include "bodies/spatial.h"
#include "hydro/waves.h"

static int drag_compute(const void *self, const hd_model *m, const hd_force_at *at, double *wrench) {
  const double t = at->t;
  const hd_body_state *bodies = at->bodies;
  for (int h = 0; h < m->nhydro; h++) {
    const hd_linear_hydro *hy = &m->hydro[h];
    int b = m->hydro_body[h];
    const hd_body_state *s = &bodies[b];
    for (int e = 0; e < hy->ndrag; e++) {
      const hd_drag_def *d = &hy->drag[e];
      double p[3], vp[3], u[3] = {0, 0, 0}, rel[3], rel_b[3], f_b[3], f[3];
      hd_body_state_point(s, d->point, p);
      hd_body_state_point_velocity(s, p, vp);
      if (m->waves) hd_waves_velocity(m->waves, p[0], p[1], p[2], t, u);
      for (int k = 0; k < 3; k++) rel[k] = u[k] + m->current[k] - vp[k];
      hd_mat3t_vec(s->R, rel, rel_b);
      for (int k = 0; k < 3; k++) f_b[k] = 0.5 * m->rho * d->cd[k] * d->area[k] * fabs(rel_b[k]) * rel_b[k];
      hd_mat3_vec(s->R, f_b, f);
      double r[3] = {p[0] - s->com[0], p[1] - s->com[1], p[2] - s->com[2]}, mom[3];
      hd_cross(r, f, mom);
      for (int k = 0; k < 3; k++) {
        wrench[6 * b + k] += f[k];
        wrench[6 * b + 3 + k] += mom[k];
      }
    }
  }
  return 0;
}

/* In still water the drag of a current is steady: a static load then. */
static void drag_layout(const void *self, const hd_model *m, hd_force_layout *out) {
  out->flags = m->waves ? 0 : HD_FORCE_STATIC;
}

const hd_force_ops hd_drag_ops = {
    .name = "Drag",
    .description = "viscous drag on the relative velocity",
    .layout = drag_layout,
    .compute = drag_compute,
};
