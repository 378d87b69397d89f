/* hydrode — umbrella header: the whole public C API. */
#ifndef HYDRODE_HYDRODE_H
#define HYDRODE_HYDRODE_H

#include "hd_version.h"
#include "hd_error.h"
#include "hd_model.h"
#include "hd_force.h"
#include "hd_sim.h"
#include "hd_output.h"
#include "hd_wind.h"
#include "hd_render.h"
#include "hd_linear.h"

#endif
