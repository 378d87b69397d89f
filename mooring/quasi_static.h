/* Quasi-static mooring as a force module: every line of the scene's mooring
 * block solved as an elastic catenary (mooring/catenary.h) for the current
 * fairlead position at every evaluation, warm-started from the last
 * committed state; its pull on the fairlead applied to the body. Publishes
 * FairTen<k> and AnchTen<k> (N), OpenFAST's names. */
#ifndef HYDRODE_MOORING_QUASI_STATIC_H
#define HYDRODE_MOORING_QUASI_STATIC_H

#include <hydrode/hd_force.h>

extern const hd_force_ops hd_mooring_qs_ops;

/* Solve every line at the given body states; a line that cannot be solved
 * (too short to reach its anchor, fairlead below the seabed, ...) is
 * HD_EINVAL with "mooring line 'NAME': what" in err. */
int hd_mooring_check(const hd_model *m, const hd_body_state *bodies, char *err, size_t errlen);

#endif
