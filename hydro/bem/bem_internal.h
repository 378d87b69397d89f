/* hydrode — internals of the panel BEM solver (hydro/bem/): the free-surface
 * Green function in infinite depth and the exact integrals of the Rankine
 * kernel over flat panels. Engine-free, no state: every function is pure. */
#ifndef HYDRODE_BEM_INTERNAL_H
#define HYDRODE_BEM_INTERNAL_H

#include <complex.h>

/* Struve functions H0(x), H1(x), x >= 0 (power series below 16, the
 * asymptotic expansion of H_n - Y_n above). */
double hd_bem_struve_h0(double x);
double hd_bem_struve_h1(double x);

/* The principal-value wave integral of the infinite-depth Green function in
 * nondimensional form, X = K R >= 0, Y = -K (z + zeta) >= 0:
 *   F(X, Y) = PV int_0^inf exp(-t Y) J0(t X) / (t - 1) dt,
 * with dF/dX (dF/dY = -F - 1/sqrt(X^2 + Y^2) follows). */
void hd_bem_wave_integral(double X, double Y, double *F, double *FX);

/* Wave part of the infinite-depth Green function (time factor exp(-i w t)),
 *   G = 1/r + 1/r1 + Gw,  Gw = 2 K F(K R, -K (z + zeta)) + 2 pi i K exp(K (z + zeta)) J0(K R),
 * with K = w^2 / g (1/m), field point x and source point xi below the free
 * surface (m). Writes Gw (1/m) and its gradient with respect to x (1/m^2);
 * grad may be NULL. */
void hd_bem_green_wave(double K, const double x[3], const double xi[3], double complex *gw,
                       double complex grad[3]);

/* Fast versions of hd_bem_wave_integral and hd_bem_green_wave (green_table.c),
 * same arguments and meaning, for the solver's N^2 calls per frequency: the
 * logarithmic part near the origin in closed form, tabulated smooth
 * remainders (bicubic, built once at first use, thread-safe), the far-field
 * expansion beyond sqrt(X^2 + Y^2) = 20. Error below 1e-6 max(1, |F|) in F
 * and dF/dX (docs/theory/bem.md). Y < 0 is taken as 0; at X = Y = 0 F is
 * +infinity. */
void hd_bem_wave_integral_fast(double X, double Y, double *F, double *FX);
void hd_bem_green_wave_fast(double K, const double x[3], const double xi[3], double complex *gw,
                            double complex grad[3]);

/* J0(x), J1(x) from the same cubic Hermite table (|x| < 200; libm beyond),
 * 6e-9 absolute (measured on [0, 200]): enough for a term of G, not for
 * quadrature nodes next to a subtracted pole. */
void hd_bem_bessel_j01_fast(double x, double *J0, double *J1);

/* ---- finite depth h (green_finite.c) ---------------------------------------
 * G = 1/r + 1/r1 + Gw_h (time factor exp(-i w t), seabed z = -h, r1 the image
 * in z = 0), K = w^2/g, k0 tanh(k0 h) = K; method in docs/theory/bem.md
 * ("Finite depth"). */
typedef void (*bem_green_deep_fn)(double K, const double x[3], const double xi[3],
                                  double complex *gw, double complex grad[3]);

/* k0, the real root of k tanh(k h) = K (K for h = infinity; 0 for K <= 0). */
double hd_bem_wavenumber(double K, double h);
/* k_n, n >= 1, the root of k tan(k h) = -K in ((n - 1/2) pi/h, n pi/h). */
double hd_bem_evanescent(double K, double h, int n);
/* Modified Bessel functions K0(x), K1(x), x > 0 (series below 2, trapezoidal
 * rule on int_0^inf exp(-x cosh t) cosh(nu t) dt above; about 1e-14). */
void hd_bem_bessel_k01(double x, double *k0, double *k1);

/* Gw_h and its gradient with respect to x, as hd_bem_green_wave with the depth
 * h (m) added; x and xi in -h < z <= 0. The integral form (the deep-water
 * wave part plus a principal-value integral decaying like e^{-kh}) for R < h/2,
 * the eigenfunction series for R >= h/2; h = INFINITY or K h > 1000 give
 * hd_bem_green_wave. */
void hd_bem_green_wave_depth(double K, double h, const double x[3], const double xi[3],
                             double complex *gw, double complex grad[3]);
/* The same with dGw/dzeta (the source point's depth; Gw_h is not a function of
 * z + zeta alone, unlike the deep-water one) in *gzeta (may be NULL; needs
 * grad), the deep-water part from hd_bem_green_wave_fast when fast (the
 * solver's call). */
void hd_bem_green_wave_depth_ex(double K, double h, const double x[3], const double xi[3],
                                double complex *gw, double complex grad[3],
                                double complex *gzeta, int fast);
/* The two evaluations on their own (tests): the integral form (any R; slow for
 * R >> h) and the eigenfunction series (R > 0; slow for R << h). */
void hd_bem_green_depth_integral(double K, double h, const double x[3], const double xi[3],
                                 double complex *gw, double complex grad[3]);
void hd_bem_green_depth_series(double K, double h, const double x[3], const double xi[3],
                               double complex *gw, double complex grad[3]);

/* The k quadrature of the finite-depth integral form, shared by the per-call
 * integral and the per-frequency table: [0, L] cut at the poles K and k0 that
 * lie below L into nb - 1 pieces bp[0 .. nb-1] (nb <= 4), each into panels no
 * wider than *wmax = min(2/h, 2.5/R) (R > 0) for 8-point Gauss-Legendre
 * (hd_bem_gl8); L = max(K, k0) + 36/a, or 36/a when max(K, k0) a > 72 (the
 * poles then beyond 2L, their residues cancelling), a the integrand's
 * slowest decay rate (>= h). Returns nb. */
int hd_bem_depth_kpanels(double K, double h, double k0, double a, double R, double bp[4], double *L,
                         double *wmax);
/* Node g (0 .. 7) of the 8-point Gauss-Legendre rule on [mid - w/2, mid + w/2]. */
void hd_bem_gl8(int g, double mid, double w, double *k, double *wk);

/* ---- finite depth, tabulated once per frequency (green_finite_table.c) ------
 * The smooth seabed part of Gw_h (docs/theory/bem.md, "Finite depth"): with
 * s = z + zeta and d = z - zeta,
 *   Gw_h = Re Gw_deep + 1/r2 + F1(R, s) + F2(R, |d|) + i pi c E(k0) J0(k0 R),
 * F1, F2 the principal-value integrals of the integral form (poles included)
 * on a grid over the mesh's R and depths, bicubic Hermite in (R, s or d)
 * from nodal values and derivatives; built before the solve's assembly and
 * read-only in it. */
typedef struct bem_depth_table {
  double K, h, k0, c;   /* 1/m, m, 1/m; c = pi (k0 + K) / D'(k0) */
  double e4;            /* e^{-4 k0 h} */
  double dR, ds, dd;    /* m, grid steps in R, s (from s0 = 2 zmin up to 0), |d| (from 0) */
  double s0;            /* m */
  int nR, ns, nd;       /* intervals */
  double *f1, *f2;      /* [nR + 1][ns + 1][4], [nR + 1][nd + 1][4]: F, F_R, F_s, F_Rs (F_d) */
} bem_depth_table;

/* Build the tables for K > 0 (1/m), depth h (m), horizontal distances up to
 * Rmax (m) and points down to zmin (m, -h < zmin <= 0). Returns 0 or -1 (out
 * of memory). */
int bem_depth_table_build(bem_depth_table *t, double K, double h, double Rmax, double zmin);
void bem_depth_table_free(bem_depth_table *t);
/* Gw_h, its gradient in x and dGw_h/dzeta as hd_bem_green_wave_depth_ex
 * (fast), from the table; a pair outside the table's range is evaluated
 * directly. */
void bem_green_wave_depth_tab(const bem_depth_table *t, const double x[3], const double xi[3],
                              double complex *gw, double complex grad[3], double complex *gzeta);

/* Exact integrals over the flat polygon with nv (3 or 4) vertices v[3 k + c]
 * (m) of 1/|p - q| (m) and of its gradient with respect to p (dimensionless),
 * p the field point (Newman 1986's closed forms: edge logarithms plus the
 * solid angle). Valid for p anywhere, on the panel's plane included (there the
 * normal component is the principal value, 0). */
void hd_bem_rankine_panel(const double *v, int nv, const double p[3], double *phi,
                          double grad[3]);

#endif
