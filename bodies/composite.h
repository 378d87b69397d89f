/* Groups of bodies: joint trees (for initial conditions) and rigid clusters
 * (bodies welded by fixed joints, lumped into one rigid body by the
 * single-body formulation), with their composite mass properties. */
#ifndef HYDRODE_BODIES_COMPOSITE_H
#define HYDRODE_BODIES_COMPOSITE_H

#include <hydrode/hd_force.h>
#include <hydrode/hd_model.h>

typedef struct hd_cluster {
  int nmember;
  int *member;           /* body indices */
  int grounded;          /* 1 when welded to the world */
  double mass;           /* kg */
  double com[3];         /* m, composite CM, undisplaced frame */
  double inertia[9];     /* kg m^2, about the composite CM, undisplaced axes */
} hd_cluster;

typedef struct hd_clusters {
  int ncluster;
  hd_cluster *cluster;
  int *cluster_of;       /* nbody: cluster index of each body */
} hd_clusters;

typedef enum hd_grouping {
  HD_GROUP_FIXED = 1,  /* bodies welded by fixed joints (rigid clusters) */
  HD_GROUP_TREES = 0,  /* bodies connected by any joint (joint trees) */
  HD_GROUP_NONE = 2,   /* every body alone (fixed joints to the world still ground it) */
  HD_GROUP_FIXED_SPIN = 3 /* as FIXED, and every body spinning on a hinge (hd_joint_spinner) with
                             the body it spins on (the single-body formulation, which keeps each
                             spin as a degree of freedom of its own) */
} hd_grouping;

/* Lump bodies connected by joints as `how` says. Returns 0 or HD_ENOMEM. */
int hd_clusters_build(const hd_model *m, hd_grouping how, hd_clusters *out);
void hd_clusters_free(hd_clusters *c);

/* Initial kinematics of every body: each joint tree moves rigidly with the
 * displacement and velocity of the one body in it that has them. */
int hd_initial_states(const hd_model *m, hd_body_state *out);

/* Adds a body's own initial spin (spin0 about spin_point, relative to its
 * tree) to its state, whose orientation is the tree's at the start. */
void hd_body_add_spin(const hd_body_def *b, hd_body_state *s);

/* A body that spins on a hinge without changing its mass distribution: the
 * hinge's axis passes through the body's CM and its inertia is axisymmetric
 * about it (a rotor, a flywheel). hd_body_spin_joint: the last such hinge of
 * body b (-1 if none) with its unit axis (undisplaced frame, zeros if none)
 * and the body's inertia about it (kg m^2; either may be NULL).
 * hd_joint_spinner: the body spinning on hinge j and held by no other joint
 * (its second body if that one spins, else its first), or -1. */
int hd_body_spin_joint(const hd_model *m, int b, double axis[3], double *J);
int hd_joint_spinner(const hd_model *m, int j, double axis[3], double *J);

/* Relative spin of `child` on `parent` about a (unit, undisplaced frame):
 * shaft = the axis now (inertial), speed (rad/s) about it, and the angle
 * in [0, 2 pi) the child has turned (measured on the part of +z normal to
 * a: the azimuth of a rotor's blade 1). */
void hd_spin_kinematics(const double a[3], const hd_body_state *parent, const hd_body_state *child, double shaft[3],
                        double *speed, double *angle);

/* Acceleration (linear, angular; 6) of body b's frame origin when it moves
 * rigidly with a body whose CM is at c with CM acceleration acc6. */
void hd_body_origin_acceleration(const hd_body_state *b, const double c[3], const double acc6[6], double out[6]);

/* Kinematics of a member body from its cluster's rigid motion: composite CM
 * position, orientation, CM velocity and angular velocity. */
void hd_cluster_member_state(const hd_cluster *c, const hd_body_def *b, const double com[3],
                             const double q[4], const double vel[3], const double omega[3],
                             hd_body_state *out);

#endif
