/* The free-surface Green function in water of finite depth h (bem_internal.h,
 * docs/theory/bem.md "Finite depth"). Time factor exp(-i w t), z up, free
 * surface z = 0, seabed z = -h, K = w^2/g, k0 tanh(k0 h) = K.
 *
 * Integral form (John 1950; Wehausen & Laitone 1960, eq. 13.18), with
 * r2 the distance to the seabed image of xi, (R, -2h - zeta):
 *   G = 1/r + 1/r2 + PV int_0^inf (k + K) E(k) / D(k) J0(kR) dk + i pi Res_k0,
 *   D(k) = (k - K) - (k + K) e^{-2kh},
 *   E(k) = e^{k v1} + e^{k v2} + e^{k v3} + e^{k v4},
 *   v1 = z + zeta, v2 = z - zeta - 2h, v3 = zeta - z - 2h, v4 = -z - zeta - 4h
 * (2 (k+K) e^{-kh} cosh k(z+h) cosh k(zeta+h) / (k sinh kh - K cosh kh)
 * written out). The infinite-depth function has the same form with
 * (k + K) e^{k v1} / (k - K), so
 *   Gw_h = G - 1/r - 1/r1 = Re Gw_deep + 1/r2 + PV int_0^inf W dk + i pi Res_k0,
 *   W = (k + K) E J0 / D - (k + K) e^{k v1} J0 / (k - K),
 * W decaying at least like e^{-kh} (v2, v3 <= -h, v1 - 2h <= -2h) and
 * smooth but for the simple poles k0 and K, which are subtracted and
 * integrated in closed form over [0, L]; the rest by composite 8-point
 * Gauss-Legendre (panels of width 2/h) with breakpoints at K and k0. Res_k0 = (k0 + K) E(k0)
 * J0(k0 R) / D'(k0).
 *
 * Eigenfunction series (John 1950; Wehausen & Laitone eq. 13.19), R > 0:
 *   G = i pi (k0 + K) E(k0) / D'(k0) H0^(1)(k0 R)
 *     + 4 sum_n (k_n^2 + K^2) / (h (k_n^2 + K^2) - K) cos k_n(z+h) cos k_n(zeta+h) K0(k_n R),
 *   k_n tan(k_n h) = -K, k_n in ((n - 1/2) pi/h, n pi/h),
 * converging like e^{-k_n R}: used for R >= h/2. No tables, no state. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* j0, j1, y0, y1 */
#endif
#include "hydro/bem/bem_internal.h"

#include <math.h>
#include <stddef.h>

static const double gl8_x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                0.9602898564975363};
static const double gl8_w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                0.1012285362903763};

int hd_bem_depth_kpanels(double K, double h, double k0, double a, double R, double bp[4], double *L,
                         double *wmax) {
  double km = K > k0 ? K : k0;
  *L = km * a > 72.0 ? 36.0 / a : km + 36.0 / a; /* poles beyond 2L: e^{-72} */
  *wmax = 2.0 / h;
  if (R > 0 && 2.5 / R < *wmax) *wmax = 2.5 / R;
  /* Breakpoints 0, the poles below L, L. */
  int nb = 0;
  bp[nb++] = 0;
  double p1 = K < k0 ? K : k0, p2 = K < k0 ? k0 : K;
  if (p1 < *L) bp[nb++] = p1;
  if (p2 < *L && p2 - p1 > 1e-9 * p2) bp[nb++] = p2;
  bp[nb++] = *L;
  return nb;
}

void hd_bem_gl8(int g, double mid, double w, double *k, double *wk) {
  *k = mid + 0.5 * w * (g < 4 ? -gl8_x[g] : gl8_x[g - 4]);
  *wk = 0.5 * w * gl8_w[g & 3];
}

double hd_bem_wavenumber(double K, double h) {
  if (!(K > 0)) return 0.0;
  if (isinf(h)) return K;
  double kap = K * h, u = kap > 1.0 ? kap : sqrt(kap);
  for (int it = 0; it < 60; it++) {
    double t = tanh(u), f = u * t - kap, fp = t + u * (1.0 - t * t);
    double du = f / fp;
    u -= du;
    if (fabs(du) < 1e-15 * u) break;
  }
  return u / h;
}

double hd_bem_evanescent(double K, double h, int n) {
  /* k h = n pi - d: (n pi - d) tan d = K h, d in (0, pi/2); g increasing. */
  double kap = K * h, lo = 0.0, hi = 0.5 * M_PI, d = atan(kap / (n * M_PI));
  for (int it = 0; it < 100; it++) {
    double g = (n * M_PI - d) * sin(d) - kap * cos(d);
    if (g > 0) hi = d;
    else lo = d;
    double gp = -sin(d) + (n * M_PI - d) * cos(d) + kap * sin(d);
    double dn = d - g / gp;
    if (!(dn > lo && dn < hi)) dn = 0.5 * (lo + hi);
    if (fabs(dn - d) < 1e-16 * (1.0 + n * M_PI)) {
      d = dn;
      break;
    }
    d = dn;
  }
  return (n * M_PI - d) / h;
}

void hd_bem_bessel_k01(double x, double *k0, double *k1) {
  if (x <= 2.0) { /* A&S 9.6.13 and 9.6.11 */
    double q = 0.25 * x * x, l = log(0.5 * x) + 0.57721566490153286;
    double t = 1.0, hk = 0.0, i0 = 0, i1 = 0, s0 = 0, s1 = 0, psi = -0.57721566490153286;
    for (int k = 0; k < 40; k++) {
      /* t = q^k / (k!)^2, psi = psi(k + 1); psi(k + 2) = psi + 1/(k+1) */
      double t1 = t / (k + 1); /* q^k / (k! (k+1)!) */
      i0 += t;
      i1 += t1;
      s0 += t * hk;
      s1 += (2.0 * psi + 1.0 / (k + 1)) * t1;
      hk += 1.0 / (k + 1);
      psi += 1.0 / (k + 1);
      t *= q / ((k + 1.0) * (k + 1.0));
      if (t < 1e-18 * i0) break;
    }
    *k0 = -l * i0 + s0;
    *k1 = 1.0 / x + (l - 0.57721566490153286) * 0.5 * x * i1 - 0.25 * x * s1;
    return;
  }
  /* K_nu(x) = int_0^inf e^{-x cosh t} cosh(nu t) dt by the trapezoidal rule
   * (exponentially convergent; step 0.1 gives 1e-14 for x <= 40). */
  const double s = 0.1;
  double a0 = 0.5, a1 = 0.5;
  for (int j = 1; j < 400; j++) {
    double t = j * s, c = cosh(t), e = exp(-x * (c - 1.0));
    a0 += e;
    a1 += e * c;
    if (e < 1e-18) break;
  }
  double ex = exp(-x) * s;
  *k0 = a0 * ex;
  *k1 = a1 * ex;
}

/* The PV integral of W and its derivatives in R and z (real). */
static void pv_integral(double K, double h, double k0, double R, double z, double zeta,
                        double out[4]) {
  double v[4] = {z + zeta, z - zeta - 2 * h, zeta - z - 2 * h, -z - zeta - 4 * h};
  double sg[4] = {1, 1, -1, -1}, st[4] = {1, -1, 1, -1};
  /* W decays like e^{-a k}, a = min(-v2, -v3, -v4, 2h - v1) >= h: cut at
   * a L = 36 (1e-16) beyond the poles. 8-point panels of width 2/h: the
   * nearest complex singularities of 1/D are the evanescent roots, more
   * than pi/(2h) off the real axis. */
  double dec = 2 * h - v[0];
  for (int m = 1; m < 4; m++)
    if (-v[m] < dec) dec = -v[m];
  double bp[4], L, wmax;
  int nb = hd_bem_depth_kpanels(K, h, k0, dec, R, bp, &L, &wmax);
  /* Residues: A(k0)/D'(k0) and B(K). */
  double e2 = exp(-2 * k0 * h);
  double Dp = 1.0 - e2 + 2 * h * (k0 + K) * e2;
  double J0a = j0(k0 * R), J1a = j1(k0 * R), E = 0, Ez = 0, Ezt = 0;
  for (int m = 0; m < 4; m++) {
    double e = exp(k0 * v[m]);
    E += e;
    Ez += sg[m] * k0 * e;
    Ezt += st[m] * k0 * e;
  }
  double ca = (k0 + K) / Dp;
  double ra[4] = {ca * E * J0a, -ca * E * k0 * J1a, ca * Ez * J0a, ca * Ezt * J0a};
  double eb = exp(K * v[0]), J0b = j0(K * R), J1b = j1(K * R);
  double rb[4] = {2 * K * eb * J0b, -2 * K * eb * K * J1b, 2 * K * K * eb * J0b,
                  2 * K * K * eb * J0b};
  /* D is even up to e^{-kh}: -k0 is a pole of A/D too, close to [0, L]
   * when k0 h is small; subtracted as well (integral ln((L + k0)/k0)). */
  double rn[4] = {0, 0, 0, 0};
  if (k0 * h < 10.0) {
    double en = exp(2 * k0 * h), En = 0, Enz = 0, Ent = 0;
    double Dn = 1.0 - en + 2 * h * (K - k0) * en;
    for (int m = 0; m < 4; m++) {
      double e = exp(-k0 * v[m]);
      En += e;
      Enz -= sg[m] * k0 * e;
      Ent -= st[m] * k0 * e;
    }
    double cn = (K - k0) / Dn;
    rn[0] = cn * En * J0a;
    rn[1] = -cn * En * k0 * J1a; /* -k J1(kR) at k = -k0: -(-k0)(-J1(k0 R)) */
    rn[2] = cn * Enz * J0a;
    rn[3] = cn * Ent * J0a;
  }
  double la = log(fabs(L - k0) / k0), lb = log(fabs(L - K) / K), ln_ = log((L + k0) / k0);
  for (int c = 0; c < 4; c++) out[c] = ra[c] * la - rb[c] * lb + rn[c] * ln_;
  for (int b = 0; b + 1 < nb; b++) {
    double a = bp[b], len = bp[b + 1] - a;
    int np = (int)ceil(len / wmax);
    if (np < 1) np = 1;
    double w = len / np;
    for (int p = 0; p < np; p++) {
      double mid = a + (p + 0.5) * w;
      for (int g = 0; g < 8; g++) {
        double k, wq;
        hd_bem_gl8(g, mid, w, &k, &wq);
        double ek = exp(-2 * k * h);
        double D = (k - K) - (k + K) * ek;
        double J0 = j0(k * R), J1 = j1(k * R);
        double Ek = 0, Ekz = 0, Ekt = 0, e1 = 0;
        for (int m = 0; m < 4; m++) {
          double e = exp(k * v[m]);
          if (m == 0) e1 = e;
          Ek += e;
          Ekz += sg[m] * k * e;
          Ekt += st[m] * k * e;
        }
        double ia = (k + K) / D, ib = 1.0 / (k - k0), ic = 1.0 / (k - K), in = 1.0 / (k + k0);
        double B0 = (k + K) * e1;
        /* A/D - ra/(k - k0) - (B - rb)/(k - K) */
        double s0 = ia * Ek * J0 - ra[0] * ib - rn[0] * in - (B0 * J0 - rb[0]) * ic;
        double s1 = -ia * Ek * k * J1 - ra[1] * ib - rn[1] * in - (-B0 * k * J1 - rb[1]) * ic;
        double s2 = ia * Ekz * J0 - ra[2] * ib - rn[2] * in - (B0 * k * J0 - rb[2]) * ic;
        out[0] += wq * s0;
        out[1] += wq * s1;
        out[2] += wq * s2;
        out[3] += wq * (ia * Ekt * J0 - ra[3] * ib - rn[3] * in - (B0 * k * J0 - rb[3]) * ic);
      }
    }
  }
}

static void green_integral(double K, double h, const double x[3], const double xi[3],
                           double complex *gw, double complex grad[3], double complex *gzeta,
                           bem_green_deep_fn deep) {
  double dx = x[0] - xi[0], dy = x[1] - xi[1], R = sqrt(dx * dx + dy * dy);
  double z = x[2], zeta = xi[2];
  double complex gd, gg[3];
  deep(K, x, xi, &gd, grad ? gg : NULL);
  double k0 = hd_bem_wavenumber(K, h);
  double I3[4];
  pv_integral(K, h, k0, R, z, zeta, I3);
  /* Residue at k0 (outgoing waves). */
  double v[4] = {z + zeta, z - zeta - 2 * h, zeta - z - 2 * h, -z - zeta - 4 * h};
  double sg[4] = {1, 1, -1, -1}, st[4] = {1, -1, 1, -1}, E = 0, Ez = 0, Ezt = 0;
  for (int m = 0; m < 4; m++) {
    double e = exp(k0 * v[m]);
    E += e;
    Ez += sg[m] * k0 * e;
    Ezt += st[m] * k0 * e;
  }
  double e2 = exp(-2 * k0 * h);
  double c = M_PI * (k0 + K) / (1.0 - e2 + 2 * h * (k0 + K) * e2);
  double J0 = j0(k0 * R), J1 = j1(k0 * R);
  double zi = z + zeta + 2 * h, r2 = sqrt(R * R + zi * zi);
  *gw = creal(gd) + 1.0 / r2 + I3[0] + I * c * E * J0;
  if (!grad) return;
  double ir3 = 1.0 / (r2 * r2 * r2);
  double complex dR = I3[1] - I * c * E * k0 * J1;
  grad[0] = creal(gg[0]) - dx * ir3 + (R > 0 ? dR * dx / R : 0);
  grad[1] = creal(gg[1]) - dy * ir3 + (R > 0 ? dR * dy / R : 0);
  grad[2] = creal(gg[2]) - zi * ir3 + I3[2] + I * c * Ez * J0;
  if (gzeta) *gzeta = creal(gg[2]) - zi * ir3 + I3[3] + I * c * Ezt * J0;
}

static void series(double K, double h, const double x[3], const double xi[3], double complex *gw,
                   double complex grad[3], double complex *gzeta) {
  double dx = x[0] - xi[0], dy = x[1] - xi[1], R = sqrt(dx * dx + dy * dy);
  double z = x[2], zeta = xi[2];
  double k0 = hd_bem_wavenumber(K, h);
  double v[4] = {z + zeta, z - zeta - 2 * h, zeta - z - 2 * h, -z - zeta - 4 * h};
  double sg[4] = {1, 1, -1, -1}, st[4] = {1, -1, 1, -1}, E = 0, Ez = 0, Ezt = 0;
  for (int m = 0; m < 4; m++) {
    double e = exp(k0 * v[m]);
    E += e;
    Ez += sg[m] * k0 * e;
    Ezt += st[m] * k0 * e;
  }
  double e2 = exp(-2 * k0 * h);
  double c = M_PI * (k0 + K) / (1.0 - e2 + 2 * h * (k0 + K) * e2);
  double X = k0 * R;
  double complex H0 = j0(X) + I * y0(X), H1 = j1(X) + I * y1(X);
  double complex g = I * c * E * H0, gR = -I * c * E * k0 * H1, gz = I * c * Ez * H0,
                 gt = I * c * Ezt * H0;
  /* Evanescent modes until e^{-k_n R} < 1e-16. */
  int nmax = (int)ceil(37.0 * h / (M_PI * R)) + 2;
  for (int n = 1; n <= nmax; n++) {
    double kn = hd_bem_evanescent(K, h, n), q = kn * kn + K * K;
    double cn = 4.0 * q / (h * q - K);
    double Kz, K1;
    hd_bem_bessel_k01(kn * R, &Kz, &K1);
    double cz = cos(kn * (z + h)), cs = cos(kn * (zeta + h)), sz = sin(kn * (z + h));
    g += cn * cz * cs * Kz;
    gR += -cn * cz * cs * kn * K1;
    gz += -cn * kn * sz * cs * Kz;
    gt += -cn * kn * cz * sin(kn * (zeta + h)) * Kz;
  }
  double dz = z - zeta, z1 = z + zeta;
  double r = sqrt(R * R + dz * dz), r1 = sqrt(R * R + z1 * z1);
  *gw = g - 1.0 / r - 1.0 / r1;
  if (!grad) return;
  double i3 = 1.0 / (r * r * r), i13 = 1.0 / (r1 * r1 * r1);
  grad[0] = gR * dx / R + dx * i3 + dx * i13;
  grad[1] = gR * dy / R + dy * i3 + dy * i13;
  grad[2] = gz + dz * i3 + z1 * i13;
  if (gzeta) *gzeta = gt - dz * i3 + z1 * i13;
}

void hd_bem_green_depth_series(double K, double h, const double x[3], const double xi[3],
                               double complex *gw, double complex grad[3]) {
  series(K, h, x, xi, gw, grad, NULL);
}

void hd_bem_green_depth_integral(double K, double h, const double x[3], const double xi[3],
                                 double complex *gw, double complex grad[3]) {
  green_integral(K, h, x, xi, gw, grad, NULL, hd_bem_green_wave);
}

void hd_bem_green_wave_depth_ex(double K, double h, const double x[3], const double xi[3],
                                double complex *gw, double complex grad[3],
                                double complex *gzeta, int fast) {
  bem_green_deep_fn deep = fast ? hd_bem_green_wave_fast : hd_bem_green_wave;
  if (!(K > 0)) {
    *gw = 0;
    if (grad) grad[0] = grad[1] = grad[2] = 0;
    if (gzeta) *gzeta = 0;
    return;
  }
  if (isinf(h) || K * h > 1e3) { /* e^{-2Kh} and the seabed terms vanish */
    deep(K, x, xi, gw, grad);
    if (gzeta) *gzeta = grad[2]; /* a function of z + zeta */
    return;
  }
  double R = hypot(x[0] - xi[0], x[1] - xi[1]);
  if (R >= 0.5 * h) series(K, h, x, xi, gw, grad, gzeta);
  else green_integral(K, h, x, xi, gw, grad, gzeta, deep);
}

void hd_bem_green_wave_depth(double K, double h, const double x[3], const double xi[3],
                             double complex *gw, double complex grad[3]) {
  hd_bem_green_wave_depth_ex(K, h, x, xi, gw, grad, NULL, 0);
}
