/* hydrode — the panel boundary-element solver (hydro/bem/): linear radiation
 * at zero forward speed in water of infinite depth, by a constant-strength
 * source distribution on flat panels (docs/theory/bem.md).
 *
 * Time factor exp(-i w t) inside; the results are real coefficients
 * (added mass, damping) in the hydro database's conventions (DOF order surge,
 * sway, heave, roll, pitch, yaw; moments about def.ref). The mesh is the
 * wetted surface of one rigid body in the undisplaced frame, normals out of
 * the hull (hd_mesh.h); panels entirely at or above z = 0 (deck, sides above
 * water) are ignored, a panel crossing z = 0 is an error. Engine-free. */
#ifndef HYDRODE_HD_BEM_H
#define HYDRODE_HD_BEM_H

#include <hydrode/hd_mesh.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hd_bem_def {
  double rho;    /* kg/m^3, water density */
  double g;      /* m/s^2, gravity */
  double ref[3]; /* m, point the moments and rotations are about (undisplaced frame) */
  double near;   /* source panels closer than near x their diameter to a collocation point get
                    the wave term by 2x2 (3-point) Gauss quadrature, farther ones by their centroid;
                    default 4 */
} hd_bem_def;

/* rho 1025, g 9.81, ref at the origin, near 4. */
hd_bem_def hd_bem_default(void);

/* Added mass A (6x6 row-major, kg, kg m, kg m^2) and radiation damping B
 * (6x6, kg/s ...) at radian frequency omega (rad/s). omega = 0 gives the
 * zero-frequency limit (rigid-lid image, B = 0), omega = INFINITY the
 * infinite-frequency limit (phi = 0 on z = 0, B = 0). B may be NULL.
 * Returns 0, HD_EINVAL with a message (NULL mesh, a panel crossing the
 * waterline, no wetted panel, bad def), HD_ENOMEM, or HD_ENUMERIC when the
 * linear system is singular. */
int hd_bem_radiation(const hd_mesh *m, const hd_bem_def *def, double omega, double A[36],
                     double B[36], char *err, size_t errlen);

/* The radiation potentials themselves: phi[6 p + k] (m^2/s per unit velocity
 * of DOF k, per unit angular velocity for k >= 3: m^3/s) at the centroid of
 * mesh panel p, 0 for panels above water; time factor exp(-i w t), so the
 * pressure is i w rho phi. phi holds 6 x m->npanel values. Same errors as
 * hd_bem_radiation; omega 0 or INFINITY give the real limit potentials. */
int hd_bem_radiation_potential(const hd_mesh *m, const hd_bem_def *def, double omega,
                               double _Complex *phi, char *err, size_t errlen);

/* Wave excitation per unit wave amplitude for nhead headings heading[h]
 * (rad, the direction the waves travel to, from +x towards +y), at finite
 * omega > 0 (rad/s): X[6 h + k] (N/m, N m/m) in the hydro database's
 * convention (hydro/hydro_db.h: wave elevation Re(a e^{i w t}) at the origin,
 * force Re(X a e^{i w t})). X is the total from the diffraction solution,
 * X_fk its Froude-Krylov part (incident-wave pressure alone), X_haskind the
 * total again by Haskind's relation from the radiation potentials (a check:
 * it agrees with X up to discretisation error). Any output may be NULL.
 * Errors as hd_bem_radiation, HD_EINVAL for nhead < 1 or a bad heading. */
int hd_bem_excitation(const hd_mesh *m, const hd_bem_def *def, double omega, int nhead,
                      const double *heading, double _Complex *X, double _Complex *X_fk,
                      double _Complex *X_haskind, char *err, size_t errlen);

/* A computed database of one body, for the writers. Arrays are the caller's. */
typedef struct hd_bem_table {
  double rho, g;            /* kg/m^3, m/s^2: the nondimensionalisation of the files */
  int nw;                   /* finite frequencies > 0 */
  const double *w;          /* rad/s [nw] */
  const double *A, *B;      /* [nw][36] added mass and damping (hd_bem_radiation) */
  const double *A0, *Ainf;  /* [36] zero- and infinite-frequency added mass, or NULL */
  int nhead;                /* headings (0: no .3 file) */
  const double *head;       /* rad [nhead] */
  const double _Complex *X; /* [nw][nhead][6] excitation, hd_bem_excitation's convention */
  const double *C;          /* [36] hydrostatic restoring about the reference point, buoyancy only
                               (hd_mesh_hydrostatics_compute with mass 0, as WAMIT with VCG = 0
                               and as HydroDyn wants it), or NULL: no .hst */
  int digits;               /* significant digits of the coefficients written, 1..17; 0: 13 */
} hd_bem_table;

/* Write ROOT.1 (and ROOT.3 when nhead > 0) in WAMIT's numeric format with
 * ULEN = 1, as hydro/wamit.c reads them: .1 lines "PER I J Abar Bbar" with
 * Abar = A / rho, Bbar = B / (rho w), PER = -1 for w = 0 and 0 for infinity
 * (no damping column); .3 lines "PER BETA I Mod Pha Re Im" with X / (rho g),
 * BETA and Pha in degrees; and ROOT.hst when t->C is given, lines "I J Cbar"
 * with Cbar = C / (rho g) (ULEN 1); t->digits significant digits (13 when 0). Returns 0,
 * HD_EINVAL (bad table) or HD_EIO with the file named in err. */
int hd_bem_write_wamit(const char *root, const hd_bem_table *t, char *err, size_t errlen);

/* Write the table as a WEC-Sim BEMIO HDF5 file (hydro/bemio_h5.h: one body,
 * water depth 'infinite'); A(0) is kept in the file's exact hydrode copy
 * only, as BEMIO has no slot for it; the frequency list of radiation and
 * excitation is the same. Returns 0, HD_EINVAL, HD_ENOMEM or HD_EIO. */
int hd_bem_write_bemio(const char *path, const hd_bem_table *t, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
