/* hydrode — the BEM solver object shared by hydro/bem/bem_solver.c (create,
 * solve), bem_symmetry.c (mirror images, representatives) and bem_lid.c (the
 * lid's log-singular integrals). Internal: not installed. */
#ifndef HYDRODE_BEM_SOLVER_H
#define HYDRODE_BEM_SOLVER_H

#include <hydrode/hd_bem.h>

#include "hydro/bem/bem_internal.h"

typedef struct bem_panel {
  int nv;
  double v[12];          /* m, vertices */
  double vimg[12];       /* m, vertices mirrored in z = 0 */
  double c[3];           /* m, centroid (collocation point) */
  double n[3];           /* unit normal into the fluid (lid: as meshed, never used) */
  double area;           /* m^2 */
  double diam;           /* m, largest vertex-to-centroid distance x 2 */
  int mesh_index;        /* panel number in the meshes, concatenated in body order (0-based) */
  int body;              /* body whose mesh it came from (lid panels: no DOF, the tag only) */
  int lid;               /* 1: a lid panel in z = 0 (unknown: source strength) */
  int nq;                /* Gauss points for the wave term */
  double q[4][3], qw[4]; /* m, m^2 */
} bem_panel;

/* The wave part of G as one switchable call (hd_bem_green_wave, or a
 * tabulated version with the same signature). */
typedef void (*bem_green_fn)(double K, const double x[3], const double xi[3], double complex *gw,
                             double complex grad[3]);

struct hd_bem_solver {
  hd_bem_def def;
  int npanel_mesh;  /* panels of the meshes, all bodies (length of phi / (6 nbody)) */
  int nbody;        /* rigid bodies: 6 nbody DOFs, body b owns 6 b .. 6 b + 5 */
  double (*ref)[3]; /* [nbody] each body's reference point (body 0 of a 1-body solver: def.ref) */
  int np, nw, nl;   /* panels used: P[0 .. nw) wetted, P[nw .. np) lid */
  bem_panel *P;
  /* Symmetry group: ng reflections elem[r] (bit 0: x -> -x, bit 1: y -> -y),
   * the same masks label the parities (characters chi = (-1)^popcount(s & r)). */
  int sym, ng, elem[4];
  int nr, nrw;      /* representatives per system (wetted ones first), nrw wetted */
  int *img;         /* [nr][ng]: panel index of reflection elem[r] of representative k */
  int *stab;        /* [nr]: bit r set when elem[r] maps representative k onto itself */
  /* Cached Rankine integrals of 1/r + 1/r1 for each parity s, row i (the
   * centroid of representative i), column j (representative j and its
   * images, summed with chi): S the single layer int G dS, D the dipole term
   * int dG/dn_xi dS with the sign of the system (g0.n + g1 reflected), only
   * for wetted columns. [ng][nr][nr]. */
  double *S, *D;
  bem_green_fn green;
  double depth;     /* m, INFINITY in deep water; finite: the per-solve table (bem_depth_table) */
  double rmax, zmin; /* m, the panels' largest horizontal distance and deepest vertex (its range) */
  int depth_direct;  /* 1: finite depth evaluated per call, no table (tests compare the two) */
};

static inline int bem_chi(int s, int r) { return __builtin_popcount((unsigned)(s & r)) & 1 ? -1 : 1; }

/* Number of group elements fixing representative k, and whether parity ps
 * lives on it (chi = 1 on its whole stabiliser; else its part is 0). */
static inline int bem_nstab(const hd_bem_solver *s, int k) { return __builtin_popcount((unsigned)s->stab[k]); }
static inline int bem_alive(const hd_bem_solver *s, int ps, int k) {
  for (int r = 0; r < s->ng; r++)
    if ((s->stab[k] >> r & 1) && bem_chi(s->elem[ps], s->elem[r]) < 0) return 0;
  return 1;
}
/* Find the symmetry planes of the panels (when allow) and fill sym, ng,
 * elem, nr, nrw, img; without symmetry ng = 1 and every panel represents
 * itself. Returns 0 or HD_ENOMEM. */
int bem_symmetry_setup(hd_bem_solver *s, int allow);

/* int ln |p - q| dS_q (m^2 ln m) and int |p - q| dS_q (m^3) over the flat
 * polygon v (nv vertices) for p in its plane: exact (Gauss's theorem in the
 * plane, edge antiderivatives). */
void hd_bem_lid_panel(const double *v, int nv, const double p[3], double *ilog, double *ir);

/* The wave part of G integrated over panel p seen from x (xlid: x is a lid
 * centroid): int Gw dS into sw and, when dw is given, the dipole term
 * -int grad_xi Gw . n dS (Gauss points within def.near diameters, else the
 * centroid; lid on lid: the log singularity subtracted and integrated
 * exactly). In finite depth from the table dt when given (the solve builds
 * it, bem_depth_table_for), else evaluated directly. */
void bem_wave_panel(const hd_bem_solver *s, double K, const double x[3], int xlid,
                    const bem_panel *p, const bem_depth_table *dt, double complex *sw,
                    double complex *dw);

/* The finite-depth table of solver s at K > 0 (covering its panels).
 * Returns 0 or -1 (out of memory). */
int bem_depth_table_for(const hd_bem_solver *s, double K, bem_depth_table *dt);

/* Seconds on the monotonic clock (the timings below and bem_estimate.c). */
double bem_now(void);

/* Per-solve time split (s), for bench/: the wave-term assembly, the Rankine
 * part done per solve (only the odd image at omega = INFINITY), the LU
 * solves, and the whole call. */
typedef struct bem_timing {
  double wave, rankine, lu, total;
} bem_timing;

/* A, B are 6 nbody x 6 nbody, X ... [nhead][6 nbody], phi [npanel_mesh][6 nbody]. */
int bem_solve_timed(const hd_bem_solver *s, double omega, int nhead, const double *heading,
                    double *A, double *B, double complex *X, double complex *X_fk,
                    double complex *X_haskind, double complex *phi, bem_timing *t, char *err,
                    size_t errlen);

#endif
