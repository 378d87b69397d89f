/* Quasi-static elastic catenary: one uniform mooring line between an anchor
 * and a fairlead, in the line's vertical plane. Engine-free, no allocation.
 *
 * Frame: the line's vertical plane, origin at the anchor, x horizontal from
 * the anchor towards the fairlead (xf >= 0), z up (zf < 0: the fairlead is
 * below the anchor). H and V are the components of the line's tension at the
 * fairlead: the line pulls the fairlead with the force (-H, -V) in (x, z), so
 * V > 0 for a line hanging down from its fairlead. H_a, V_a are the tension
 * components at the anchor: the line pulls the anchor with (+H_a, +V_a).
 *
 * Equations: the quasi-static mooring-line model of Jonkman (2007),
 * NREL/TP-500-41958, chapter 2 (the equations of FAST's Catenary routine and
 * MAP++'s single line), for a line hanging free and for a line partly resting
 * on a horizontal seabed through the anchor, with Coulomb friction there. The
 * derivation, cases, first guess, Jacobian and limits are in
 * docs/theory/mooring.md. */
#ifndef HYDRODE_MOORING_CATENARY_H
#define HYDRODE_MOORING_CATENARY_H

#include <stddef.h>

typedef struct hd_catenary_line {
  double L;              /* m, unstretched length (> 0) */
  double w;              /* N/m, apparent (wet) weight per unstretched length, (mass per length -
                            rho pi d^2/4) g; > 0 sinks, < 0 floats, 0 weightless (a straight bar) */
  double EA;             /* N, axial stiffness (> 0) */
  double cb;             /* -, seabed friction coefficient (>= 0); used only with anchor_on_seabed */
  int anchor_on_seabed;  /* 1: the anchor lies on a flat seabed at its own height and the line may
                            rest on it (needs zf >= 0 and w > 0 for contact); 0: the line hangs
                            free between its two ends and may sag below both */
} hd_catenary_line;

typedef enum hd_catenary_regime {
  HD_CATENARY_SUSPENDED = 0, /* the whole line hangs clear of the seabed (H > 0) */
  HD_CATENARY_SEABED = 1,    /* a length Lb rests on the seabed (H > 0), with friction if cb > 0 */
  HD_CATENARY_SLACK = 2,     /* H = 0: the hanging part is vertical under the fairlead, the rest lies
                                slack on the seabed (the fairlead is closer than the line can span) */
  HD_CATENARY_VERTICAL = 3,  /* xf = 0 (below 1e-12 L): H = 0, a vertical line */
  HD_CATENARY_STRAIGHT = 4   /* w = 0: a straight elastic bar (H = V = 0 while slack) */
} hd_catenary_regime;

typedef struct hd_catenary_info {
  double H_a;         /* N, horizontal tension at the anchor (>= 0, towards the fairlead) */
  double V_a;         /* N, vertical tension at the anchor (> 0 pulls the anchor up; 0 on the seabed) */
  double Lb;          /* m, unstretched length resting on the seabed */
  double Lb_slack;    /* m, the part of Lb next to the anchor that friction has left at zero tension */
  double residual;    /* m, largest closure error |x(H, V) - xf|, |z(H, V) - zf| of the solution */
  int iterations;     /* Newton iterations (all attempts; 0 for the closed-form cases) */
  hd_catenary_regime regime;
} hd_catenary_info;

/* Solve for the fairlead tension (H, V) of a line whose fairlead is at
 * (xf, zf) from its anchor (m; xf >= 0). *H, *V are in/out: when *H > 0 and
 * both are finite they are the first guess (warm start from the previous
 * step); otherwise Peyrot & Goulois' guess is used. Newton iteration on the
 * analytic Jacobian with backtracking, to a closure error below
 * 1e-10 max(|xf|, 1e-4 L) in x and 1e-10 max(|zf|, 1e-4 L) in z.
 * info may be NULL. Returns 0, or (leaving *H, *V and info untouched):
 * HD_EINVAL with a message for NULL pointers, non-finite input, L <= 0,
 * EA <= 0, cb < 0, xf < 0, a fairlead below the seabed (anchor_on_seabed,
 * w > 0, zf < 0), and a fairlead out of reach (one that needs a tension
 * above EA, i.e. a strain above 1, where the linear elastic law is
 * meaningless); HD_ENUMERIC when Newton fails from every first guess. */
int hd_catenary_solve(const hd_catenary_line *line, double xf, double zf, double *H, double *V,
                      hd_catenary_info *info, char *err, size_t errlen);

/* n points (x[i], z[i]), m, of the line solved by hd_catenary_solve, at
 * unstretched arc lengths s = L i / (n - 1) from the anchor (i = 0, at
 * (0, 0)) to the fairlead (i = n - 1, at (xf, zf) to the solver's
 * tolerance). xf, zf place the slack, vertical and weightless shapes, which
 * H and V do not fix. Does nothing for NULL pointers or n < 1 (n = 1 gives
 * the fairlead); writes zeros for an invalid line or non-finite input. */
void hd_catenary_nodes(const hd_catenary_line *line, double H, double V, double xf, double zf, int n,
                       double *x, double *z);

/* Tangent stiffness of the line at the fairlead, from the solution (H, V):
 * K = d(H, V)/d(xf, zf), 2x2 row-major {dH/dxf, dH/dzf, dV/dxf, dV/dzf}
 * (N/m), the inverse of the analytic Jacobian d(xf, zf)/d(H, V). Symmetric
 * except where seabed friction acts. The limits at H = 0 (vertical and slack
 * lines) are exact: dH/dxf = 0 where the horizontal compliance diverges.
 * Returns 0, or HD_EINVAL for NULL pointers, a bad line, H < 0 or
 * non-finite input, HD_ENUMERIC for a singular Jacobian (K zeroed). */
int hd_catenary_stiffness(const hd_catenary_line *line, double H, double V, double K[4]);

#endif
