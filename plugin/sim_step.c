/* The step loop: forces -> (implicit added mass) -> ODE or CVODE step ->
 * continuous states -> channels -> controller. */
#include <hydrode/hd_error.h>
#include <stdio.h>
#include <string.h>

#include "bodies/spatial.h"
#include "plugin/sim_internal.h"

int hd_sim_backend_create(hd_sim *s, char *err, size_t errlen) {
  if (s->m->formulation == HD_SINGLE_BODY) {
    s->sb = hd_single_body_create(s, err, errlen);
    return s->sb ? HD_OK : HD_ESCENE;
  }
  s->ode = hd_ode_world_create(s->m, s->bs, err, errlen);
  if (!s->ode) return HD_ESCENE;
  hd_ode_world_set_states(s->ode, s->bs);
  for (int h = 0; h < s->m->nhydro; h++)
    if (s->m->hydro[h].has_added_mass) {
      s->am = hd_added_mass_create(s->m);
      if (!s->am) {
        snprintf(err, errlen, "out of memory (added mass)");
        return HD_ENOMEM;
      }
      break;
    }
  if (s->nx > 0) {
    s->sub = hd_substates_create(s, err, errlen);
    if (!s->sub) return HD_ENUMERIC;
  }
  return HD_OK;
}

void hd_sim_backend_destroy(hd_sim *s) {
  hd_ode_world_destroy(s->ode);
  hd_added_mass_destroy(s->am);
  hd_substates_destroy(s->sub);
  hd_single_body_destroy(s->sb);
  s->ode = NULL;
  s->am = NULL;
  s->sub = NULL;
  s->sb = NULL;
}

int hd_sim_backend_reset(hd_sim *s) {
  if (s->sb) return hd_single_body_reset(s);
  /* Rebuild the ODE world rather than teleporting bodies, so joint reference
   * angles are those of the initial pose again. */
  char msg[256];
  hd_ode_world_destroy(s->ode);
  s->ode = hd_ode_world_create(s->m, s->bs, msg, sizeof msg);
  if (!s->ode) return hd_sim_fail(s, HD_ENOMEM, "%s", msg);
  if (s->am) hd_added_mass_invalidate(s->am);
  if (s->sub) return hd_substates_reset(s->sub, s);
  return HD_OK;
}

/* ODE's step is semi-implicit (symplectic) Euler: v+ = v + h a(x), x+ = x + h v+.
 * Read with v at half steps it is the leapfrog (Stormer-Verlet) scheme, whose
 * positions are second-order accurate, but only if the first velocity is
 * v(-h/2) rather than v(0); started from v(0) the whole history keeps an O(h)
 * phase lag. So the first step after create/reset begins with a half-step kick
 * v(-h/2) = v(0) - (h/2) a(0), where a(0) is measured by one trial step with
 * the full constrained response (added mass included). */
static int half_step_kick(hd_sim *s, const double *W) {
  size_t n6 = (size_t)s->m->nbody * 6;
  double *Wk = s->wrench_kick;
  memcpy(Wk, W, n6 * sizeof(double));
  if (s->am) {
    int rc = hd_added_mass_apply(s->am, s, Wk, s->wrench_added);
    if (rc) return rc;
  }
  hd_ode_world_save(s->ode);
  if (hd_ode_world_step(s->ode, Wk, s->m->dt))
    return hd_sim_fail(s, HD_ENUMERIC, "ODE step failed at t = %.6g s", s->t);
  for (int b = 0; b < s->m->nbody; b++) hd_ode_world_get_velocity(s->ode, b, Wk + 6 * b);
  hd_ode_world_restore(s->ode);
  for (int b = 0; b < s->m->nbody; b++) {
    const hd_body_state *bs = &s->bs[b];
    double v[6];
    for (int d = 0; d < 3; d++) {
      v[d] = bs->vel[d] - 0.5 * (Wk[6 * b + d] - bs->vel[d]);
      v[3 + d] = bs->omega[d] - 0.5 * (Wk[6 * b + 3 + d] - bs->omega[d]);
    }
    hd_ode_world_set_velocity(s->ode, b, v);
  }
  return HD_OK;
}

int hd_sim_step_multibody(hd_sim *s) {
  size_t n6 = (size_t)s->m->nbody * 6;
  double *W = s->wrench_total;
  int rc = HD_OK;
  /* The forces at the committed state were already evaluated for its
   * channels (modules are pure); evaluate again only if a command changed. */
  if (s->forces_version == s->cmd_version)
    memcpy(W, s->wrench_sum, n6 * sizeof(double));
  else if ((rc = hd_sim_eval_forces(s, s->t, s->bs, s->x, W, 0)))
    return rc;
  rc = hd_sim_check_finite(s, s->bs, W);
  if (rc) return rc;
  if (s->nstep == 0 && (rc = half_step_kick(s, W))) return rc;
  if (s->am) {
    rc = hd_added_mass_apply(s->am, s, W, s->wrench_added);
    if (rc) return rc;
  } else {
    memset(s->wrench_added, 0, n6 * sizeof(double));
  }
  if (hd_ode_world_step(s->ode, W, s->m->dt))
    return hd_sim_fail(s, HD_ENUMERIC, "ODE step failed at t = %.6g s", s->t);
  hd_ode_world_get_states(s->ode, s->bs_tmp);
  rc = hd_sim_check_finite(s, s->bs_tmp, NULL);
  if (rc) return rc;
  memcpy(s->bs, s->bs_tmp, (size_t)s->m->nbody * sizeof(hd_body_state));
  if (s->sub) {
    rc = hd_substates_advance(s->sub, s, s->t, s->t + s->m->dt);
    if (rc) return rc;
  }
  return HD_OK;
}

static void origin_velocity(const hd_body_state *b, double v[3]) {
  hd_body_state_point_velocity(b, b->origin, v);
}

static void update_accelerations(hd_sim *s) {
  double h = s->m->dt;
  for (int b = 0; b < s->m->nbody; b++) {
    double v0[3], v1[3];
    origin_velocity(&s->bs_prev[b], v0);
    origin_velocity(&s->bs[b], v1);
    for (int d = 0; d < 3; d++) {
      s->acc[6 * b + d] = (v1[d] - v0[d]) / h;
      s->acc[6 * b + 3 + d] = (s->bs[b].omega[d] - s->bs_prev[b].omega[d]) / h;
    }
  }
}

int hd_sim_record_forces(hd_sim *s) {
  int rc = hd_sim_eval_forces(s, s->t, s->bs, s->x, s->wrench_sum, 1);
  if (rc) return rc;
  /* A state can still be finite while its forces have overflowed: that step
   * has failed too, and its row must not be published. */
  rc = hd_sim_check_finite(s, s->bs, s->wrench_sum);
  if (rc) return rc;
  s->forces_version = s->cmd_version;
  hd_channels_update(s->ch, s);
  return HD_OK;
}

int hd_sim_step(hd_sim *s) {
  if (!s) return HD_EINVAL;
  if (s->failed) return HD_ESTATE;
  s->started = 1;
  size_t nb = (size_t)s->m->nbody;
  memcpy(s->bs_prev, s->bs, nb * sizeof(hd_body_state));
  int rc = s->sb ? hd_single_body_step(s) : hd_sim_step_multibody(s);
  if (rc) {
    s->failed = 1;
    return rc;
  }
  s->nstep++;
  s->t = (double)s->nstep * s->m->dt;
  update_accelerations(s);
  rc = hd_sim_record_forces(s);
  if (rc) {
    s->failed = 1;
    return rc;
  }
  if (s->ctrl && s->nstep % s->ctrl_every == 0) {
    long before = s->cmd_version;
    if (s->ctrl(s, s->t, s->ctrl_user)) {
      s->failed = 1;
      return hd_sim_fail(s, HD_ESTATE, "controller stopped the run at t = %.6g s", s->t);
    }
    if (s->cmd_version != before && (rc = hd_sim_record_forces(s))) {
      s->failed = 1;
      return rc;
    }
  }
  return HD_OK;
}
