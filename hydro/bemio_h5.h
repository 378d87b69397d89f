/* WEC-Sim BEMIO HDF5 (.h5) databases: read into and write from hd_hydro_db.
 * Engine-free.
 *
 * Layout (FACTS.md B2, writeBEMIOH5.m), dimensions as C / h5py see them:
 *   /bem_data/code                              string
 *   /simulation_parameters/{scaled,rho,g}       [1,1]
 *   /simulation_parameters/{w,T}                [Nf,1]  rad/s, s (one list)
 *   /simulation_parameters/wave_dir             [Nh,1]  'units' attribute
 *                                               'deg' (MATLAB) or 'rad' (Python bemio)
 *   /simulation_parameters/water_depth          [1,1] m, or the string 'infinite'
 *   /bodyN/properties/{name,body_number,cg,cb,disp_vol,dof,dof_start,dof_end}
 *   /bodyN/hydro_coeffs/added_mass/all          [6, 6Nb, Nf]  A / rho
 *   /bodyN/hydro_coeffs/added_mass/inf_freq     [6, 6Nb]      A_inf / rho
 *   /bodyN/hydro_coeffs/radiation_damping/all   [6, 6Nb, Nf]  B / (rho w)
 *   /bodyN/hydro_coeffs/excitation/{re,im}      [6, Nh, Nf]   X / (rho g), e^{+iwt}
 *   /bodyN/hydro_coeffs/excitation/{mag,phase}  [6, Nh, Nf]   |X|/(rho g), rad (written only)
 *   /bodyN/hydro_coeffs/linear_restoring_stiffness [6, 6]     C / (rho g)
 * The first index is the DOF of body N (rows 6(N-1) .. 6N-1 of the database),
 * frequency varies fastest. The coefficients are NONDIMENSIONAL as BEMIO and
 * WEC-Sim's bodyClass expect (normalised by rho, rho w, rho g, rho g); the
 * reader multiplies by the file's own rho and g (there is no ULEN: ulen = 1).
 * Phases follow WAMIT's e^{+iwt}, as BEMIO's do (its Capytaine import
 * conjugates).
 *
 * What BEMIO cannot hold, and how hydrode writes it:
 *   - cg, cb, disp_vol and water_depth are not in hd_hydro_db: they are
 *     written as NaN with a description saying so (set them in WEC-Sim's
 *     input); the body name is "bodyN"; /bem_data/code is "hydrode".
 *   - BEMIO has one frequency list: a database whose radiation and
 *     excitation frequencies differ is refused. Datasets for parts the
 *     database lacks (A_inf, excitation, hydrostatics) are left out, so such
 *     a file reads back here but WEC-Sim will refuse it.
 *   - Only the diagonal 6x6 blocks of C exist in BEMIO.
 * Exact copy: normalising and redimensionalising a double is not exact (x /
 * rho * rho may differ from x in the last bit), and BEMIO has no A(0),
 * off-diagonal C blocks, ULEN or radian headings. So the writer also stores
 * the database exactly, dimensional and row-major as in hd_hydro_db, under
 * /hydrode/{nbody,rho,g,ulen,w,A,B,A0,Ainf,wx,head,X_re,X_im,C,wd,headd,D}
 * (WEC-Sim ignores the group). Mean drift (wd, headd, D) is kept only there:
 * BEMIO's mean_drift datasets are not written (their normalisation is not
 * established here) and not read. The reader uses that copy only when normalising it
 * reproduces every BEMIO dataset it reads bit for bit, so a file whose BEMIO
 * data were edited afterwards is read from the BEMIO data. */
#ifndef HYDRODE_HYDRO_BEMIO_H5_H
#define HYDRODE_HYDRO_BEMIO_H5_H

#include <stddef.h>

#include "hydro/hydro_db.h"

/* Read a BEMIO .h5 file into a new database: bodies body1, body2, ... (as
 * many as exist, each with 6 DOFs), dimensional with the file's rho and g.
 * Datasets hydrode does not use (impulse responses, state space, QTFs, mean
 * drift, scattering/Froude-Krylov parts, properties) are ignored. Optional:
 * inf_freq (has_Ainf = 0 without it), excitation (nwx = nhead = 0),
 * linear_restoring_stiffness (has_C = 0); present in body1 means required in
 * every body. w must be positive and strictly monotonic (descending lists are
 * reversed), headings strictly ascending. A hydrode-written file returns the
 * database it was written from, bit for bit (see above). Returns NULL and
 * writes "PATH: /dataset: what" into err on failure; err may be NULL. Free
 * with hd_hydro_db_free. */
hd_hydro_db *hd_bemio_read(const char *path, char *err, size_t errlen);

/* Write db to path (created or truncated) in the layout above, plus the
 * exact /hydrode copy. Refuses a database with no frequencies, or whose
 * radiation (w) and excitation (wx) frequency lists both exist and differ.
 * Returns 0, or a negative HD_E... code with "PATH: what" in err (err may be
 * NULL); a partly written file is removed. */
int hd_bemio_write(const hd_hydro_db *db, const char *path, char *err, size_t errlen);

#endif
