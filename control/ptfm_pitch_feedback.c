/* Baseline + platform-pitch-rate feedback to the collective blade pitch (see the header). */
#include "control/ptfm_pitch_feedback.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hydrode/hd_error.h>

struct hd_ptfm_fb {
  hd_baseline *base;
  double gain; /* s */
};

void hd_ptfm_fb_params_default(hd_ptfm_fb_params *p) {
  hd_baseline_params_nrel5mw(&p->base, 1);
  p->PtfmPitchGain = HD_PTFM_FB_GAIN_DEFAULT;
}

int hd_ptfm_fb_param_set(hd_ptfm_fb_params *p, const char *name, double v) {
  if (!p || !name || !isfinite(v)) return HD_EINVAL;
  if (strcmp(name, "PtfmPitchGain") == 0) {
    p->PtfmPitchGain = v;
    return HD_OK;
  }
  return hd_baseline_param_set(&p->base, name, v);
}

hd_ptfm_fb *hd_ptfm_fb_create(const hd_ptfm_fb_params *p, char *err, size_t errlen) {
  if (!p) {
    if (err && errlen) snprintf(err, errlen, "platform-pitch feedback controller: NULL parameters");
    return NULL;
  }
  if (!isfinite(p->PtfmPitchGain) || p->PtfmPitchGain < 0) {
    if (err && errlen)
      snprintf(err, errlen, "platform-pitch feedback controller: PtfmPitchGain must be >= 0 s (is %g)",
               p->PtfmPitchGain);
    return NULL;
  }
  hd_ptfm_fb *c = calloc(1, sizeof *c);
  if (!c) {
    if (err && errlen) snprintf(err, errlen, "platform-pitch feedback controller: out of memory");
    return NULL;
  }
  c->base = hd_baseline_create(&p->base, err, errlen);
  if (!c->base) {
    free(c);
    return NULL;
  }
  c->gain = p->PtfmPitchGain;
  return c;
}

void hd_ptfm_fb_destroy(hd_ptfm_fb *c) {
  if (!c) return;
  hd_baseline_destroy(c->base);
  free(c);
}

void hd_ptfm_fb_reset(hd_ptfm_fb *c) {
  if (c) hd_baseline_reset(c->base);
}

const hd_baseline *hd_ptfm_fb_baseline(const hd_ptfm_fb *c) { return c ? c->base : NULL; }

double hd_ptfm_fb_gain(const hd_ptfm_fb *c) { return c ? c->gain : 0.0; }

void hd_ptfm_fb_state_save(const hd_ptfm_fb *c, double *out) {
  if (c) hd_baseline_state_save(c->base, out);
}

void hd_ptfm_fb_state_load(hd_ptfm_fb *c, const double *in) {
  if (c) hd_baseline_state_load(c->base, in);
}

int hd_ptfm_fb_step(const hd_turbine_meas *in, hd_turbine_cmd *out, void *user, char *err, size_t errlen) {
  hd_ptfm_fb *c = user;
  if (!c || !in || !out) {
    if (err && errlen) snprintf(err, errlen, "platform-pitch feedback controller: NULL argument");
    return HD_EINVAL;
  }
  return hd_baseline_step_extra(c->base, in, c->gain * in->ptfm_vel[4], out, err, errlen);
}
