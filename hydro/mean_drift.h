/* Mean wave drift force from a database's .9/.8 coefficients: for the wave
 * components a_k, w_k, b_k,  F_i = ramp(t)^2 sum_k a_k^2 D_i(w_k, b_k)  (the
 * steady part; the slowly varying difference-frequency part, which needs
 * the full QTF, is not modelled). Applied at the database reference point. */
#ifndef HYDRODE_HYDRO_MEAN_DRIFT_H
#define HYDRODE_HYDRO_MEAN_DRIFT_H

#include <hydrode/hd_force.h>

extern const hd_force_ops hd_mean_drift_ops;

#endif
