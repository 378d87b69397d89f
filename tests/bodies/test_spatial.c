/* Unit tests of bodies/spatial.c. Every expected value is derived by hand or
 * by a naive reimplementation written differently here (explicit loops,
 * explicit block matrices, Rodrigues' formula, Hamilton products), never
 * taken from the code under test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "bodies/spatial.h"
#include "test_util.h"

#define DEG (M_PI / 180.0)

/* ---- helpers written independently of spatial.c ---- */

/* Deterministic pseudo-random numbers in [-1, 1] (LCG), so failures repeat. */
static double rnd(unsigned long *seed) {
  *seed = *seed * 6364136223846793005UL + 1442695040888963407UL;
  return ((double)((*seed >> 11) & ((1UL << 52) - 1)) / (double)(1UL << 52)) * 2.0 - 1.0;
}

static double max_abs(const double *a, int n) {
  double m = 0;
  for (int i = 0; i < n; i++)
    if (fabs(a[i]) > m) m = fabs(a[i]);
  return m;
}

/* Assert |a - b| <= tol * max(1, max|b|) elementwise. */
static void assert_close_n(const double *a, const double *b, int n, double tol) {
  double scale = max_abs(b, n);
  if (scale < 1) scale = 1;
  for (int i = 0; i < n; i++) {
    if (!(fabs(a[i] - b[i]) <= tol * scale)) {
      fprintf(stderr, "entry %d: got %.17g, expected %.17g (tol %.3g)\n", i, a[i], b[i], tol * scale);
      fail();
    }
  }
}

static void assert_near(double a, double b, double tol) {
  if (!(fabs(a - b) <= tol)) {
    fprintf(stderr, "got %.17g, expected %.17g (tol %.3g)\n", a, b, tol);
    fail();
  }
}

/* Rotation matrix about a unit axis by angle a (Rodrigues), row-major. */
static void axis_angle_mat(const double u[3], double a, double R[9]) {
  double c = cos(a), s = sin(a), C = 1 - c;
  double x = u[0], y = u[1], z = u[2];
  double M[9] = {c + x * x * C,     x * y * C - z * s, x * z * C + y * s,
                 y * x * C + z * s, c + y * y * C,     y * z * C - x * s,
                 z * x * C - y * s, z * y * C + x * s, c + z * z * C};
  memcpy(R, M, sizeof M);
}

static void axis_angle_quat(const double u[3], double a, double q[4]) {
  q[0] = cos(a / 2);
  for (int i = 0; i < 3; i++) q[1 + i] = sin(a / 2) * u[i];
}

/* Hamilton product out = a (x) b. */
static void quat_mul(const double a[4], const double b[4], double out[4]) {
  double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  out[0] = w, out[1] = x, out[2] = y, out[3] = z;
}

/* C = A B for n x n row-major, plain triple loop. */
static void matmul_n(const double *A, const double *B, double *C, int n) {
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double s = 0;
      for (int k = 0; k < n; k++) s += A[i * n + k] * B[k * n + j];
      C[i * n + j] = s;
    }
}

static void transpose_n(const double *A, double *T, int n) {
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) T[j * n + i] = A[i * n + j];
}

static void normalize3(double v[3]) {
  double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; i++) v[i] /= n;
}

/* Quaternions q and -q are the same rotation: compare up to sign. */
static void assert_quat_same_rotation(const double a[4], const double b[4], double tol) {
  double dp = 0, dm = 0;
  for (int i = 0; i < 4; i++) {
    dp = fmax(dp, fabs(a[i] - b[i]));
    dm = fmax(dm, fabs(a[i] + b[i]));
  }
  if (!(fmin(dp, dm) <= tol)) {
    fprintf(stderr, "quat (%.17g %.17g %.17g %.17g) vs (%.17g %.17g %.17g %.17g)\n", a[0], a[1], a[2], a[3],
            b[0], b[1], b[2], b[3]);
    fail();
  }
}

static double wrap_angle(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

/* ---- vectors and 3x3 ---- */

static void test_cross_dot(void **state) {
  double x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1}, out[3];
  hd_cross(x, y, out);
  assert_close_n(out, z, 3, 0);
  hd_cross(y, x, out);
  double mz[3] = {0, 0, -1};
  assert_close_n(out, mz, 3, 0);
  hd_cross(y, z, out);
  assert_close_n(out, x, 3, 0);
  hd_cross(z, x, out);
  assert_close_n(out, y, 3, 0);

  /* (1,2,3) x (4,5,6) = (2*6-3*5, 3*4-1*6, 1*5-2*4) */
  double a[3] = {1, 2, 3}, b[3] = {4, 5, 6}, ab[3] = {-3, 6, -3};
  hd_cross(a, b, out);
  assert_close_n(out, ab, 3, 0);
  /* a x a = 0 and a x b is orthogonal to both. */
  double zero[3] = {0, 0, 0};
  hd_cross(a, a, out);
  assert_close_n(out, zero, 3, 0);
  hd_cross(a, b, out);
  assert_near(hd_dot3(out, a), 0, 0);
  assert_near(hd_dot3(out, b), 0, 0);

  assert_near(hd_dot3(a, b), 32, 0);
  assert_near(hd_dot3(x, y), 0, 0);
  double c[3] = {-1.5, 0.25, 4};
  assert_near(hd_dot3(a, c), -1.5 + 0.5 + 12, 1e-15);
}

static void test_mat3_vec(void **state) {
  double M[9] = {1, 2, 3, 4, 5, 6, 7, 8, 10};
  double v[3] = {1, -1, 2}, out[3];
  /* rows: 1-2+6, 4-5+12, 7-8+20 */
  double Mv[3] = {5, 11, 19};
  hd_mat3_vec(M, v, out);
  assert_close_n(out, Mv, 3, 0);
  /* columns: 1-4+14, 2-5+16, 3-6+20 */
  double Mtv[3] = {11, 13, 17};
  hd_mat3t_vec(M, v, out);
  assert_close_n(out, Mtv, 3, 0);

  /* Random matrices against explicit loops; M^T v == (transpose M) v. */
  unsigned long seed = 7;
  for (int trial = 0; trial < 20; trial++) {
    double A[9], At[9], w[3], e[3] = {0, 0, 0}, et[3] = {0, 0, 0};
    for (int i = 0; i < 9; i++) A[i] = 10 * rnd(&seed);
    for (int i = 0; i < 3; i++) w[i] = 10 * rnd(&seed);
    transpose_n(A, At, 3);
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++) {
        e[i] += A[i * 3 + k] * w[k];
        et[i] += At[i * 3 + k] * w[k];
      }
    hd_mat3_vec(A, w, out);
    assert_close_n(out, e, 3, 1e-14);
    hd_mat3t_vec(A, w, out);
    assert_close_n(out, et, 3, 1e-14);

    double B[9], AB[9], got[9];
    for (int i = 0; i < 9; i++) B[i] = 10 * rnd(&seed);
    matmul_n(A, B, AB, 3);
    hd_mat3_mul(A, B, got);
    assert_close_n(got, AB, 9, 1e-14);
  }
}

/* ---- roll-pitch-yaw ---- */

static void test_rpy_single_axis(void **state) {
  double R[9], out[3];
  double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};

  /* Pitch +90 deg (right-handed about y): x -> -z, z -> +x. */
  double p90[3] = {0, 90 * DEG, 0};
  hd_rpy_to_mat(p90, R);
  hd_mat3_vec(R, ex, out);
  double mz[3] = {0, 0, -1};
  assert_close_n(out, mz, 3, 1e-15);
  hd_mat3_vec(R, ez, out);
  assert_close_n(out, ex, 3, 1e-15);
  hd_mat3_vec(R, ey, out);
  assert_close_n(out, ey, 3, 1e-15);

  /* Roll +90 deg about x: y -> z, z -> -y. */
  double r90[3] = {90 * DEG, 0, 0};
  hd_rpy_to_mat(r90, R);
  hd_mat3_vec(R, ey, out);
  assert_close_n(out, ez, 3, 1e-15);
  hd_mat3_vec(R, ez, out);
  double my[3] = {0, -1, 0};
  assert_close_n(out, my, 3, 1e-15);

  /* Yaw +90 deg about z: x -> y, y -> -x. */
  double y90[3] = {0, 0, 90 * DEG};
  hd_rpy_to_mat(y90, R);
  hd_mat3_vec(R, ex, out);
  assert_close_n(out, ey, 3, 1e-15);
  hd_mat3_vec(R, ey, out);
  double mx[3] = {-1, 0, 0};
  assert_close_n(out, mx, 3, 1e-15);

  /* A general single-axis angle against Rodrigues' formula. */
  double axes[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; a++) {
    double rpy[3] = {0, 0, 0}, E[9];
    rpy[a] = 37 * DEG;
    hd_rpy_to_mat(rpy, R);
    axis_angle_mat(axes[a], 37 * DEG, E);
    assert_close_n(R, E, 9, 1e-15);
  }

  /* Composition order R = Rz(yaw) Ry(pitch) Rx(roll), built by hand. */
  double roll = 20 * DEG, pitch = -35 * DEG, yaw = 110 * DEG;
  double Rx[9], Ry[9], Rz[9], Rzy[9], E[9];
  axis_angle_mat(axes[0], roll, Rx);
  axis_angle_mat(axes[1], pitch, Ry);
  axis_angle_mat(axes[2], yaw, Rz);
  matmul_n(Rz, Ry, Rzy, 3);
  matmul_n(Rzy, Rx, E, 3);
  double rpy[3] = {roll, pitch, yaw};
  hd_rpy_to_mat(rpy, R);
  assert_close_n(R, E, 9, 1e-15);
}

static void test_rpy_round_trip(void **state) {
  static const int pitch[] = {-89, -75, -45, -30, -1, 0, 15, 45, 60, 89};
  int n = 0;
  for (int ir = -170; ir <= 180; ir += 25)
    for (size_t ipk = 0; ipk < sizeof pitch / sizeof pitch[0]; ipk++)
      for (int iy = -175; iy <= 180; iy += 35) {
        int ip = pitch[ipk];
        double rpy[3] = {ir * DEG, ip * DEG, iy * DEG}, R[9], back[3], R2[9];
        hd_rpy_to_mat(rpy, R);
        hd_mat_to_rpy(R, back);
        /* Near pitch 89 deg the roll/yaw split loses ~1/cos(89 deg) ~ 57x of precision. */
        for (int k = 0; k < 3; k++) assert_near(wrap_angle(back[k] - rpy[k]), 0, 1e-12);
        assert_true(back[1] >= -M_PI / 2 && back[1] <= M_PI / 2);
        assert_true(back[0] > -M_PI && back[0] <= M_PI);
        assert_true(back[2] > -M_PI && back[2] <= M_PI);
        hd_rpy_to_mat(back, R2);
        assert_close_n(R2, R, 9, 1e-14);
        n++;
      }
  assert_true(n > 500);
}

/* ---- quaternions ---- */

static void test_quat_mat_known(void **state) {
  /* 90 deg about z: q = (cos 45, 0, 0, sin 45) maps x to y. */
  double u[3] = {0, 0, 1}, q[4], R[9], out[3];
  axis_angle_quat(u, M_PI / 2, q);
  hd_quat_to_mat(q, R);
  double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
  hd_mat3_vec(R, ex, out);
  assert_close_n(out, ey, 3, 1e-15);
  double id[4] = {1, 0, 0, 0}, I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  hd_quat_to_mat(id, R);
  assert_close_n(R, I3, 9, 0);

  /* quat_to_mat agrees with Rodrigues for random axes and angles, and the
   * product of quaternions is the product of matrices. */
  unsigned long seed = 11;
  for (int trial = 0; trial < 50; trial++) {
    double a[3] = {rnd(&seed), rnd(&seed), rnd(&seed)}, b[3] = {rnd(&seed), rnd(&seed), rnd(&seed)};
    normalize3(a);
    normalize3(b);
    double ta = 3 * rnd(&seed), tb = 3 * rnd(&seed);
    double qa[4], qb[4], qab[4], Ra[9], Rb[9], Rab[9], E[9];
    axis_angle_quat(a, ta, qa);
    axis_angle_quat(b, tb, qb);
    hd_quat_to_mat(qa, Ra);
    axis_angle_mat(a, ta, E);
    assert_close_n(Ra, E, 9, 1e-14);
    hd_quat_to_mat(qb, Rb);
    quat_mul(qa, qb, qab);
    hd_quat_to_mat(qab, Rab);
    matmul_n(Ra, Rb, E, 3);
    assert_close_n(Rab, E, 9, 1e-14);
  }
}

/* Round trip through every Shepperd branch: near identity (w largest), and
 * ~180 deg about x, y and z (x, y, z largest). Expected quaternion from
 * axis-angle, independent of hd_mat_to_quat. */
static void test_quat_mat_round_trip(void **state) {
  double cases[][4] = {
      /* axis, angle (deg) */
      {1, 0, 0, 179.0},  {0, 1, 0, 179.0},  {0, 0, 1, 179.0},   {1, 0, 0, 180.0},
      {0, 1, 0, 180.0},  {0, 0, 1, 180.0},  {1, 0.1, -0.05, 178}, {0.05, 1, 0.1, -178},
      {-0.1, 0.05, 1, 178}, {0.3, -0.5, 0.8, 10}, {0, 0, 1, 0},   {0.6, 0.8, 0, 0.001},
      {1, 1, 1, 120},    {1, -1, 1, 240},
  };
  int ncase = (int)(sizeof cases / sizeof cases[0]);
  for (int c = 0; c < ncase; c++) {
    double u[3] = {cases[c][0], cases[c][1], cases[c][2]};
    normalize3(u);
    double ang = cases[c][3] * DEG, R[9], q[4], qe[4], R2[9];
    axis_angle_mat(u, ang, R);
    axis_angle_quat(u, ang, qe);
    hd_mat_to_quat(R, q);
    assert_quat_same_rotation(q, qe, 1e-14);
    assert_near(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1, 1e-15);
    assert_true(q[0] >= 0); /* canonical sign */
    hd_quat_to_mat(q, R2);
    assert_close_n(R2, R, 9, 1e-14);
  }
  /* Random rotations, both directions. */
  unsigned long seed = 3;
  for (int trial = 0; trial < 200; trial++) {
    double q[4] = {rnd(&seed), rnd(&seed), rnd(&seed), rnd(&seed)}, R[9], back[4];
    hd_quat_normalize(q);
    assert_near(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1, 1e-15);
    hd_quat_to_mat(q, R);
    hd_mat_to_quat(R, back);
    assert_quat_same_rotation(back, q, 1e-14);
  }
}

static void test_quat_derivative(void **state) {
  /* q(t) = exp(omega t) (x) q0 for a constant world-frame omega; its
   * derivative at t = 0 by central differences. */
  unsigned long seed = 5;
  for (int trial = 0; trial < 20; trial++) {
    double q0[4] = {rnd(&seed), rnd(&seed), rnd(&seed), rnd(&seed)};
    double n = sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    for (int i = 0; i < 4; i++) q0[i] /= n;
    double w[3] = {2 * rnd(&seed), 2 * rnd(&seed), 2 * rnd(&seed)};
    double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double u[3] = {w[0] / wn, w[1] / wn, w[2] / wn};
    double h = 1e-5, qp[4], qm[4], ep[4], em[4], fd[4], qd[4];
    axis_angle_quat(u, wn * h, ep);
    axis_angle_quat(u, -wn * h, em);
    quat_mul(ep, q0, qp);
    quat_mul(em, q0, qm);
    for (int i = 0; i < 4; i++) fd[i] = (qp[i] - qm[i]) / (2 * h);
    hd_quat_derivative(q0, w, qd);
    assert_close_n(qd, fd, 4, 1e-9);
    /* A unit quaternion's derivative is orthogonal to it. */
    assert_near(qd[0] * q0[0] + qd[1] * q0[1] + qd[2] * q0[2] + qd[3] * q0[3], 0, 1e-15);
  }
  /* Hand case: q = identity, omega = (0, 0, 2) -> qdot = (0, 0, 0, 1). */
  double id[4] = {1, 0, 0, 0}, w[3] = {0, 0, 2}, qd[4], e[4] = {0, 0, 0, 1};
  hd_quat_derivative(id, w, qd);
  assert_close_n(qd, e, 4, 0);
}

static void test_quat_angle_between(void **state) {
  double z[3] = {0, 0, 1}, a[4], b[4];
  axis_angle_quat(z, 0.3, a);
  axis_angle_quat(z, 1.0, b);
  assert_near(hd_quat_angle_between(a, b), 0.7, 1e-14);
  assert_near(hd_quat_angle_between(b, a), 0.7, 1e-14);
  assert_near(hd_quat_angle_between(a, a), 0, 1e-7); /* acos near 1 loses half the digits */
  /* -b is the same orientation. */
  double nb[4] = {-b[0], -b[1], -b[2], -b[3]};
  assert_near(hd_quat_angle_between(a, nb), 0.7, 1e-14);
  /* 0.3 and -2.9 rad about z are 3.2 rad apart one way, 2 pi - 3.2 the other. */
  axis_angle_quat(z, -2.9, b);
  assert_near(hd_quat_angle_between(a, b), 2 * M_PI - 3.2, 1e-13);
  /* Random base orientation, relative turn of 1.234 rad about a random axis. */
  unsigned long seed = 9;
  for (int trial = 0; trial < 20; trial++) {
    double u[3] = {rnd(&seed), rnd(&seed), rnd(&seed)}, v[3] = {rnd(&seed), rnd(&seed), rnd(&seed)};
    normalize3(u);
    normalize3(v);
    double q0[4], dq[4], q1[4];
    axis_angle_quat(u, 2 * rnd(&seed), q0);
    axis_angle_quat(v, 1.234, dq);
    quat_mul(dq, q0, q1);
    assert_near(hd_quat_angle_between(q0, q1), 1.234, 1e-13);
  }
}

/* ---- inertia and 6x6 transfers ---- */

static void test_rotate_inertia(void **state) {
  unsigned long seed = 13;
  for (int trial = 0; trial < 20; trial++) {
    double u[3] = {rnd(&seed), rnd(&seed), rnd(&seed)};
    normalize3(u);
    double R[9], Rt[9], I[9], RI[9], E[9], got[9];
    axis_angle_mat(u, 3 * rnd(&seed), R);
    double d0 = 100 + 50 * rnd(&seed), d1 = 200 + 50 * rnd(&seed), d2 = 300 + 50 * rnd(&seed);
    double o0 = 10 * rnd(&seed), o1 = 10 * rnd(&seed), o2 = 10 * rnd(&seed);
    double In[9] = {d0, o0, o1, o0, d1, o2, o1, o2, d2};
    memcpy(I, In, sizeof In);
    transpose_n(R, Rt, 3);
    matmul_n(R, I, RI, 3);
    matmul_n(RI, Rt, E, 3);
    hd_mat3_rotate_inertia(R, I, got);
    assert_close_n(got, E, 9, 1e-13);
    /* Rotation keeps the trace. */
    assert_near(got[0] + got[4] + got[8], d0 + d1 + d2, 1e-12 * (d0 + d1 + d2));
  }
  /* Hand case: diag(1, 2, 3) yawed 90 deg swaps the x and y entries. */
  double z[3] = {0, 0, 1}, R[9], got[9];
  axis_angle_mat(z, M_PI / 2, R);
  double I[9] = {1, 0, 0, 0, 2, 0, 0, 0, 3}, E[9] = {2, 0, 0, 0, 1, 0, 0, 0, 3};
  hd_mat3_rotate_inertia(R, I, got);
  assert_close_n(got, E, 9, 1e-15);
}

/* T = [I, -[d]x; 0, I] as a full 6x6. */
static void build_T(const double d[3], double T[36]) {
  memset(T, 0, 36 * sizeof(double));
  for (int i = 0; i < 6; i++) T[6 * i + i] = 1;
  /* -[d]x = [0 d2 -d1; -d2 0 d0; d1 -d0 0] in rows 0..2, columns 3..5 */
  T[0 * 6 + 4] = d[2];
  T[0 * 6 + 5] = -d[1];
  T[1 * 6 + 3] = -d[2];
  T[1 * 6 + 5] = d[0];
  T[2 * 6 + 3] = d[1];
  T[2 * 6 + 4] = -d[0];
}

static void test_mat6_transfer(void **state) {
  unsigned long seed = 17;
  for (int trial = 0; trial < 30; trial++) {
    double M[36], d[3], T[36], Tt[36], TtM[36], E[36], got[36];
    for (int i = 0; i < 6; i++)
      for (int j = i; j < 6; j++) M[6 * i + j] = M[6 * j + i] = 1e3 * rnd(&seed) + (i == j ? 5e3 : 0);
    for (int k = 0; k < 3; k++) d[k] = 20 * rnd(&seed);
    build_T(d, T);
    transpose_n(T, Tt, 6);
    matmul_n(Tt, M, TtM, 6);
    matmul_n(TtM, T, E, 6);
    hd_mat6_transfer(M, d, got);
    assert_close_n(got, E, 36, 1e-12);
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) assert_near(got[6 * i + j], got[6 * j + i], 1e-12 * max_abs(E, 36));
  }
  /* A non-symmetric M too (damping matrices need not be symmetric). */
  double M[36], d[3] = {1.5, -2, 0.5}, T[36], Tt[36], TtM[36], E[36], got[36];
  for (int i = 0; i < 36; i++) M[i] = rnd(&seed);
  build_T(d, T);
  transpose_n(T, Tt, 6);
  matmul_n(Tt, M, TtM, 6);
  matmul_n(TtM, T, E, 6);
  hd_mat6_transfer(M, d, got);
  assert_close_n(got, E, 36, 1e-13);
  /* d = 0 is the identity transfer. */
  double d0[3] = {0, 0, 0};
  hd_mat6_transfer(M, d0, got);
  assert_close_n(got, M, 36, 0);
}

/* Physics: a point mass m at `ref` seen from `to` (d = ref - to). Its 6x6
 * mass matrix for the velocity (v, w) of `to` follows from p = m (v + w x d)
 * and L_to = d x p: [m I, -m [d]x; m [d]x, m (|d|^2 I - d d^T)]. */
static void test_mat6_transfer_point_mass(void **state) {
  double m = 1234.5, d[3] = {3, -4, 12};
  double M[36] = {0};
  for (int i = 0; i < 3; i++) M[6 * i + i] = m;
  double got[36];
  hd_mat6_transfer(M, d, got);
  double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]; /* 169 */
  double dx[9] = {0, -d[2], d[1], d[2], 0, -d[0], -d[1], d[0], 0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      assert_near(got[6 * i + j], i == j ? m : 0, 1e-12 * m);
      assert_near(got[6 * i + 3 + j], -m * dx[3 * i + j], 1e-12 * m * 13);
      assert_near(got[6 * (3 + i) + j], m * dx[3 * i + j], 1e-12 * m * 13);
      double rot = m * ((i == j ? d2 : 0) - d[i] * d[j]);
      assert_near(got[6 * (3 + i) + 3 + j], rot, 1e-12 * m * d2);
    }
  /* Spot values by hand: Ixx = m (dy^2 + dz^2) = m * 160, Ixy = -m dx dy = 12 m. */
  assert_near(got[6 * 3 + 3], m * 160, 1e-12 * m * d2);
  assert_near(got[6 * 3 + 4], m * 12, 1e-12 * m * d2);
  assert_near(got[6 * 5 + 5], m * 25, 1e-12 * m * d2);
}

static void test_wrench_transfer(void **state) {
  /* Fx = 1 N applied 2 m above `to`: moment about `to` is (0, 2, 0). */
  double w[6] = {1, 0, 0, 0, 0, 0}, d[3] = {0, 0, 2}, out[6];
  double e[6] = {1, 0, 0, 0, 2, 0};
  hd_wrench_transfer(w, d, out);
  assert_close_n(out, e, 6, 0);

  unsigned long seed = 19;
  for (int trial = 0; trial < 20; trial++) {
    double W[6], D[3], E[6], O[6];
    for (int i = 0; i < 6; i++) W[i] = 100 * rnd(&seed);
    for (int i = 0; i < 3; i++) D[i] = 10 * rnd(&seed);
    E[0] = W[0], E[1] = W[1], E[2] = W[2];
    E[3] = W[3] + (D[1] * W[2] - D[2] * W[1]);
    E[4] = W[4] + (D[2] * W[0] - D[0] * W[2]);
    E[5] = W[5] + (D[0] * W[1] - D[1] * W[0]);
    hd_wrench_transfer(W, D, O);
    assert_close_n(O, E, 6, 1e-14);
  }
}

static void test_spd_solve(void **state) {
  unsigned long seed = 23;
  for (int n = 1; n <= 6; n++) {
    double B[36], Bt[36], A[36], b[6], x[6];
    for (int i = 0; i < n * n; i++) B[i] = rnd(&seed);
    transpose_n(B, Bt, n);
    matmul_n(B, Bt, A, n);
    for (int i = 0; i < n; i++) A[i * n + i] += 0.5;
    for (int i = 0; i < n; i++) b[i] = 10 * rnd(&seed);
    double Acopy[36], bcopy[6];
    memcpy(Acopy, A, sizeof A);
    memcpy(bcopy, b, sizeof b);
    assert_int_equal(hd_spd_solve6(A, b, n, x), 0);
    /* Inputs untouched. */
    assert_memory_equal(A, Acopy, sizeof(double) * n * n);
    assert_memory_equal(b, bcopy, sizeof(double) * n);
    double bn = 0, rn = 0;
    for (int i = 0; i < n; i++) {
      double r = -b[i];
      for (int j = 0; j < n; j++) r += A[i * n + j] * x[j];
      rn = fmax(rn, fabs(r));
      bn = fmax(bn, fabs(b[i]));
    }
    assert_true(rn < 1e-10 * bn);
  }
  /* Hand case: diag(2, 4) x = (2, 2) -> x = (1, 0.5). */
  double A2[4] = {2, 0, 0, 4}, b2[2] = {2, 2}, x2[2], e2[2] = {1, 0.5};
  assert_int_equal(hd_spd_solve6(A2, b2, 2, x2), 0);
  assert_close_n(x2, e2, 2, 1e-15);

  /* Not SPD: a negative pivot, a zero matrix, and a symmetric indefinite
   * matrix with a positive diagonal. */
  double x[6];
  double neg[36] = {0};
  for (int i = 0; i < 6; i++) neg[6 * i + i] = i == 4 ? -1 : 1;
  double b[6] = {1, 1, 1, 1, 1, 1};
  assert_int_equal(hd_spd_solve6(neg, b, 6, x), -1);
  double zero[36] = {0};
  assert_int_equal(hd_spd_solve6(zero, b, 6, x), -1);
  double indef[4] = {1, 2, 2, 1};
  assert_int_equal(hd_spd_solve6(indef, b, 2, x), -1);
  double nan6[36] = {0};
  for (int i = 0; i < 6; i++) nan6[6 * i + i] = 1;
  nan6[0] = NAN;
  assert_int_equal(hd_spd_solve6(nan6, b, 6, x), -1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cross_dot),
      cmocka_unit_test(test_mat3_vec),
      cmocka_unit_test(test_rpy_single_axis),
      cmocka_unit_test(test_rpy_round_trip),
      cmocka_unit_test(test_quat_mat_known),
      cmocka_unit_test(test_quat_mat_round_trip),
      cmocka_unit_test(test_quat_derivative),
      cmocka_unit_test(test_quat_angle_between),
      cmocka_unit_test(test_rotate_inertia),
      cmocka_unit_test(test_mat6_transfer),
      cmocka_unit_test(test_mat6_transfer_point_mass),
      cmocka_unit_test(test_wrench_transfer),
      cmocka_unit_test(test_spd_solve),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
