/* Example research controller: the NREL 5-MW baseline plus a collective blade-pitch term
 * proportional to the platform pitch rate, active in region 3 only:
 *
 *     pitch command = baseline PI command + PtfmPitchGain * d(platform pitch)/dt
 *
 * added before the baseline's pitch-angle and rate limits. The classic fix for the negative
 * platform-pitch damping a region-3 pitch controller causes on a floating turbine: when the
 * tower moves downwind (platform pitch rate > 0, hydrode's convention: x downwind, pitch about
 * +y), the hub's relative wind drops, the speed loop would pitch towards stall to hold the
 * rotor speed and the thrust would rise against the motion's damping; this term pitches
 * towards feather instead, so the thrust falls while the tower moves downwind. The gain choice
 * is in docs/control.md ("Platform-pitch feedback"). */
#ifndef HYDRODE_CONTROL_PTFM_PITCH_FEEDBACK_H
#define HYDRODE_CONTROL_PTFM_PITCH_FEEDBACK_H

#include <stddef.h>

#include <hydrode/hd_turbine.h>

#include "control/baseline.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hd_ptfm_fb_params {
  hd_baseline_params base; /* the baseline controller underneath */
  double PtfmPitchGain;    /* s, blade pitch (rad) per platform pitch rate (rad/s); >= 0 */
} hd_ptfm_fb_params;

typedef struct hd_ptfm_fb hd_ptfm_fb;

/* The ITI barge's baseline (hd_baseline_params_nrel5mw(.., 1)) with the default gain
 * HD_PTFM_FB_GAIN_DEFAULT. */
#define HD_PTFM_FB_GAIN_DEFAULT 2.0 /* s; see docs/control.md */
void hd_ptfm_fb_params_default(hd_ptfm_fb_params *p);

/* Set a parameter by name: "PtfmPitchGain" or any baseline name (hd_baseline_param_set).
 * Returns 0 or HD_EINVAL (NULL, unknown name, non-finite value). */
int hd_ptfm_fb_param_set(hd_ptfm_fb_params *p, const char *name, double v);

/* Controller from p (checked: the baseline's checks and PtfmPitchGain >= 0). NULL and a
 * message in err on bad parameters. */
hd_ptfm_fb *hd_ptfm_fb_create(const hd_ptfm_fb_params *p, char *err, size_t errlen);
void hd_ptfm_fb_destroy(hd_ptfm_fb *c); /* accepts NULL */
void hd_ptfm_fb_reset(hd_ptfm_fb *c);   /* the next call initialises as a first call */

/* hd_turbine_ctrl_fn: user is the hd_ptfm_fb. Reads what hd_baseline_step reads plus
 * in->ptfm_vel[4] (platform pitch rate, rad/s). */
int hd_ptfm_fb_step(const hd_turbine_meas *in, hd_turbine_cmd *out, void *user, char *err, size_t errlen);

/* The baseline inside (for its state: region, filtered speed...); NULL for c = NULL. */
const hd_baseline *hd_ptfm_fb_baseline(const hd_ptfm_fb *c);

/* PtfmPitchGain (s); 0 for c = NULL. */
double hd_ptfm_fb_gain(const hd_ptfm_fb *c);

/* Its remembered state as doubles (the baseline's, HD_BASELINE_NSTATE of
 * them: the feedback term itself keeps none); see hd_baseline_state_save. */
void hd_ptfm_fb_state_save(const hd_ptfm_fb *c, double *out);
void hd_ptfm_fb_state_load(hd_ptfm_fb *c, const double *in);

#ifdef __cplusplus
}
#endif
#endif
