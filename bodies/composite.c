/* Joint trees, rigid clusters and composite mass properties (composite.h). */
#include "bodies/composite.h"

#include <hydrode/hd_error.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/spatial.h"

static int find_root(int *parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

int hd_clusters_build(const hd_model *m, hd_grouping how, hd_clusters *out) {
  memset(out, 0, sizeof *out);
  int n = m->nbody;
  int *parent = malloc(sizeof(int) * (size_t)n);
  int *grounded = calloc((size_t)n, sizeof(int));
  out->cluster_of = malloc(sizeof(int) * (size_t)n);
  if (!parent || !grounded || !out->cluster_of) goto nomem;
  for (int i = 0; i < n; i++) parent[i] = i;
  for (int j = 0; j < m->njoint; j++) {
    const hd_joint_def *jd = &m->joint[j];
    if (how == HD_GROUP_FIXED && jd->type != HD_JOINT_FIXED) continue;
    if (how == HD_GROUP_FIXED_SPIN && jd->type != HD_JOINT_FIXED && hd_joint_spinner(m, j, NULL, NULL) < 0) continue;
    if (jd->body1 == HD_WORLD || jd->body2 == HD_WORLD) {
      int b = jd->body1 == HD_WORLD ? jd->body2 : jd->body1;
      if (b >= 0 && jd->type == HD_JOINT_FIXED) grounded[b] = 1;
      continue;
    }
    if (how == HD_GROUP_NONE) continue;
    int a = find_root(parent, jd->body1), b = find_root(parent, jd->body2);
    if (a != b) parent[b] = a;
  }
  /* Number the clusters in order of their first body so results are stable. */
  int *id = malloc(sizeof(int) * (size_t)n);
  if (!id) goto nomem;
  for (int i = 0; i < n; i++) id[i] = -1;
  for (int i = 0; i < n; i++) {
    int r = find_root(parent, i);
    if (id[r] < 0) id[r] = out->ncluster++;
    out->cluster_of[i] = id[r];
  }
  free(id);
  out->cluster = calloc((size_t)out->ncluster, sizeof(hd_cluster));
  if (!out->cluster) goto nomem;
  for (int i = 0; i < n; i++) out->cluster[out->cluster_of[i]].nmember++;
  for (int c = 0; c < out->ncluster; c++) {
    out->cluster[c].member = malloc(sizeof(int) * (size_t)out->cluster[c].nmember);
    if (!out->cluster[c].member) goto nomem;
    out->cluster[c].nmember = 0;
  }
  for (int i = 0; i < n; i++) {
    hd_cluster *c = &out->cluster[out->cluster_of[i]];
    c->member[c->nmember++] = i;
    if (grounded[i]) c->grounded = 1;
  }
  for (int c = 0; c < out->ncluster; c++) {
    hd_cluster *cl = &out->cluster[c];
    for (int k = 0; k < cl->nmember; k++) {
      const hd_body_def *b = &m->body[cl->member[k]];
      cl->mass += b->mass;
      for (int d = 0; d < 3; d++) cl->com[d] += b->mass * b->com[d];
    }
    for (int d = 0; d < 3; d++) cl->com[d] /= cl->mass;
    /* Parallel-axis theorem: I_c = sum I_i + m_i (|r|^2 1 - r r^T), r = com_i - com_c. */
    for (int k = 0; k < cl->nmember; k++) {
      const hd_body_def *b = &m->body[cl->member[k]];
      double r[3] = {b->com[0] - cl->com[0], b->com[1] - cl->com[1], b->com[2] - cl->com[2]};
      double r2 = hd_dot3(r, r);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
          cl->inertia[3 * i + j] += b->inertia[3 * i + j] + b->mass * ((i == j ? r2 : 0.0) - r[i] * r[j]);
    }
  }
  free(parent);
  free(grounded);
  return HD_OK;
nomem:
  free(parent);
  free(grounded);
  hd_clusters_free(out);
  return HD_ENOMEM;
}

void hd_clusters_free(hd_clusters *c) {
  if (!c) return;
  if (c->cluster)
    for (int i = 0; i < c->ncluster; i++) free(c->cluster[i].member);
  free(c->cluster);
  free(c->cluster_of);
  memset(c, 0, sizeof *c);
}

void hd_body_add_spin(const hd_body_def *b, hd_body_state *s) {
  double ws[3], rs[3], wsxr[3];
  hd_mat3_vec(s->R, b->spin0, ws);
  double arm[3] = {b->com[0] - b->spin_point[0], b->com[1] - b->spin_point[1], b->com[2] - b->spin_point[2]};
  hd_mat3_vec(s->R, arm, rs);
  hd_cross(ws, rs, wsxr);
  for (int d = 0; d < 3; d++) {
    s->vel[d] += wsxr[d];
    s->omega[d] += ws[d];
  }
}

int hd_initial_states(const hd_model *m, hd_body_state *out) {
  hd_clusters trees;
  int rc = hd_clusters_build(m, HD_GROUP_TREES, &trees);
  if (rc) return rc;
  for (int t = 0; t < trees.ncluster; t++) {
    const hd_cluster *c = &trees.cluster[t];
    const hd_body_def *src = NULL;
    for (int k = 0; k < c->nmember; k++)
      if (m->body[c->member[k]].has_initial) src = &m->body[c->member[k]];
    double R0[9], t0[3] = {0, 0, 0}, v0[3] = {0, 0, 0}, w0[3] = {0, 0, 0};
    double rpy[3] = {0, 0, 0};
    if (src) {
      memcpy(t0, src->disp0, sizeof t0);
      memcpy(rpy, src->disp0 + 3, sizeof rpy);
      memcpy(v0, src->vel0, sizeof v0);
      memcpy(w0, src->vel0 + 3, sizeof w0);
    }
    hd_rpy_to_mat(rpy, R0);
    for (int k = 0; k < c->nmember; k++) {
      const hd_body_def *b = &m->body[c->member[k]];
      hd_body_state *s = &out[c->member[k]];
      memcpy(s->R, R0, sizeof R0);
      hd_mat_to_quat(R0, s->quat);
      memcpy(s->origin, t0, sizeof t0);
      double rc_[3];
      hd_mat3_vec(R0, b->com, rc_);
      double wxr[3];
      hd_cross(w0, rc_, wxr);
      for (int d = 0; d < 3; d++) {
        s->com[d] = rc_[d] + t0[d];
        s->vel[d] = v0[d] + wxr[d];
        s->omega[d] = w0[d];
      }
      hd_body_add_spin(b, s);
    }
  }
  hd_clusters_free(&trees);
  return HD_OK;
}

void hd_cluster_member_state(const hd_cluster *c, const hd_body_def *b, const double com[3],
                             const double q[4], const double vel[3], const double omega[3],
                             hd_body_state *s) {
  /* All frames coincide when undisplaced, so a member's orientation is the
   * cluster's, and its points move as R (p0 - com0) + com. */
  memcpy(s->quat, q, sizeof s->quat);
  hd_quat_to_mat(q, s->R);
  double r0[3] = {b->com[0] - c->com[0], b->com[1] - c->com[1], b->com[2] - c->com[2]};
  double r[3], o0[3] = {-c->com[0], -c->com[1], -c->com[2]}, ro[3], wxr[3];
  hd_mat3_vec(s->R, r0, r);
  hd_mat3_vec(s->R, o0, ro);
  hd_cross(omega, r, wxr);
  for (int d = 0; d < 3; d++) {
    s->com[d] = com[d] + r[d];
    s->origin[d] = com[d] + ro[d];
    s->vel[d] = vel[d] + wxr[d];
    s->omega[d] = omega[d];
  }
}

void hd_body_state_point(const hd_body_state *s, const double p0[3], double out[3]) {
  if (!s || !p0 || !out) return; /* public: NULL leaves out untouched */
  double r[3];
  hd_mat3_vec(s->R, p0, r);
  for (int d = 0; d < 3; d++) out[d] = r[d] + s->origin[d];
}

void hd_body_state_point_velocity(const hd_body_state *s, const double p[3], double out[3]) {
  if (!s || !p || !out) return;
  double r[3] = {p[0] - s->com[0], p[1] - s->com[1], p[2] - s->com[2]}, wxr[3];
  hd_cross(s->omega, r, wxr);
  for (int d = 0; d < 3; d++) out[d] = s->vel[d] + wxr[d];
}

/* Does body b spin on hinge j (axis through its CM, axisymmetric about it)? */
static int spins_on(const hd_model *m, int b, int j, double a[3], double *axial) {
  const hd_joint_def *jd = &m->joint[j];
  if (b < 0 || jd->type != HD_JOINT_HINGE || (jd->body1 != b && jd->body2 != b)) return 0;
  const hd_body_def *bd = &m->body[b];
  double n = sqrt(hd_dot3(jd->axis, jd->axis));
  for (int k = 0; k < 3; k++) a[k] = jd->axis[k] / n;
  double r[3] = {bd->com[0] - jd->anchor[0], bd->com[1] - jd->anchor[1], bd->com[2] - jd->anchor[2]}, x[3];
  hd_cross(r, a, x);
  if (sqrt(hd_dot3(x, x)) > 1e-6 * (1.0 + sqrt(hd_dot3(r, r)))) return 0;
  return hd_inertia_axisymmetric(bd->inertia, a, 1e-6, axial);
}

int hd_body_spin_joint(const hd_model *m, int b, double axis[3], double *J) {
  int found = -1;
  if (axis) axis[0] = axis[1] = axis[2] = 0.0;
  for (int j = 0; j < m->njoint; j++) {
    double a[3], axial;
    if (!spins_on(m, b, j, a, &axial)) continue;
    found = j;
    if (axis) memcpy(axis, a, sizeof a);
    if (J) *J = axial;
  }
  return found;
}

/* A body held by no joint but j (a spinner turns on its hinge only). */
static int only_joint(const hd_model *m, int b, int j) {
  for (int k = 0; k < m->njoint; k++)
    if (k != j && (m->joint[k].body1 == b || m->joint[k].body2 == b)) return 0;
  return 1;
}

int hd_joint_spinner(const hd_model *m, int j, double axis[3], double *J) {
  const hd_joint_def *jd = &m->joint[j];
  double a[3], axial;
  int b = spins_on(m, jd->body2, j, a, &axial) && only_joint(m, jd->body2, j)   ? jd->body2
          : spins_on(m, jd->body1, j, a, &axial) && only_joint(m, jd->body1, j) ? jd->body1
                                                                                : -1;
  if (b >= 0 && axis) memcpy(axis, a, sizeof a);
  if (b >= 0 && J) *J = axial;
  return b;
}

void hd_spin_kinematics(const double a[3], const hd_body_state *parent, const hd_body_state *child, double shaft[3],
                        double *speed, double *angle) {
  hd_mat3_vec(parent->R, a, shaft);
  double dw[3] = {child->omega[0] - parent->omega[0], child->omega[1] - parent->omega[1],
                  child->omega[2] - parent->omega[2]};
  *speed = hd_dot3(dw, shaft);
  /* up0: the part of +z normal to the axis in the undisplaced configuration;
   * the child's rotation relative to the parent is about the axis, so its
   * angle is the one it turned up0 by. */
  double up0[3] = {-a[2] * a[0], -a[2] * a[1], 1.0 - a[2] * a[2]};
  double n = sqrt(hd_dot3(up0, up0));
  for (int k = 0; k < 3; k++) up0[k] /= n;
  double Rrel[9], Pt[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Pt[3 * i + j] = parent->R[3 * j + i];
  hd_mat3_mul(Pt, child->R, Rrel);
  double v[3], c[3];
  hd_mat3_vec(Rrel, up0, v);
  hd_cross(up0, v, c);
  double psi = atan2(hd_dot3(c, a), hd_dot3(up0, v));
  *angle = psi < 0 ? psi + 2 * HD_PI : psi;
}

void hd_body_origin_acceleration(const hd_body_state *b, const double c[3], const double acc6[6], double out[6]) {
  double r[3] = {b->origin[0] - c[0], b->origin[1] - c[1], b->origin[2] - c[2]};
  double axr[3], wr[3], wwr[3];
  hd_cross(acc6 + 3, r, axr);
  hd_cross(b->omega, r, wr);
  hd_cross(b->omega, wr, wwr);
  for (int d = 0; d < 3; d++) {
    out[d] = acc6[d] + axr[d] + wwr[d];
    out[3 + d] = acc6[3 + d];
  }
}
