/* Test support: the radiation coefficients of a floating truncated vertical
 * cylinder in water of finite depth by eigenfunction matching, the
 * semi-analytic method of Garrett (1971), "Wave forces on a circular dock",
 * J. Fluid Mech. 46, 129-139, and Yeung (1981), "Added mass and damping of a
 * vertical cylinder in finite-depth waters", Appl. Ocean Res. 3, 119-133:
 * the potential as vertical eigenfunctions outside the cylinder (r > a, the
 * whole depth) and in the gap under it (r < a, -h < z < -d), matched at
 * r = a, truncated at N + 1 terms in each region. Our own implementation,
 * independent of the panel code (no Green function, no mesh). */
#ifndef HYDRODE_TESTS_CYLINDER_MEEM_H
#define HYDRODE_TESTS_CYLINDER_MEEM_H

/* Radius a, draft d, depth h (m, 0 < d < h), K = w^2/g (1/m), density rho;
 * surge and heave about any point on the axis (the translations do not
 * depend on it): A11, B11 (kg, N s/m at w = sqrt(g K), g given), A33, B33.
 * Returns 0 or -1 (bad input, singular system, out of memory). */
int meem_cylinder(double a, double d, double h, double K, double g, double rho, int N,
                  double *A11, double *B11, double *A33, double *B33);

#endif
