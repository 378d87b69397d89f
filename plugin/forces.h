/* hydrode (internal) — the sim's force modules: their instances, where each
 * one's slices live in the sim's state vector, and every operation the
 * engine runs over all of them (forces, derivatives, the sampled and
 * committing updates, added mass). The integrators and the equilibrium
 * solver reach the modules only through this file; it knows the module
 * interface (hd_force.h), not the modules' physics. */
#ifndef HYDRODE_PLUGIN_FORCES_H
#define HYDRODE_PLUGIN_FORCES_H

#include <hydrode/hd_force.h>

typedef struct hd_module {
  const hd_force_ops *ops;
  void *user;
  void *self;
  hd_force_layout lay;
  int xoff, hoff, uoff; /* its slices: offsets in the modules' x, history and input blocks */
  int aoff;             /* its first alias among all modules' aliases */
  int user_added;       /* 1: added by hd_sim_add_force (re-created by hd_sim_copy) */
  double *wrench;       /* 6 per body: its wrench at the recorded state (at the CM) */
} hd_module;

typedef struct hd_forces {
  const hd_model *m;
  int n, cap;
  hd_module *mod;
  int nx, nhist, nu, nalias; /* block sizes */
  /* The blocks in the sim's state vector (set by the sim whenever that
   * vector is allocated): x the modules' continuous states as committed,
   * hist and u their history and inputs; warnings counts compute's
   * recoverable troubles. */
  double *x, *hist, *u, *warnings;
  double *scratch;      /* 6 per body */
  /* Linearisation (plugin/linearize.c, on a copy of a sim): when lin_z is
   * set, a module k with lin_n[k] > 0 states there contributes through its
   * lin_eval with its states at lin_z + lin_off[k], writing their
   * derivative to lin_zdot + lin_off[k] (and, when lin_u is set, the
   * inputs its closed loop would hold to lin_u + the module's uoff). */
  const double *lin_z;
  double *lin_zdot, *lin_u;
  const int *lin_off, *lin_n;
  int closed_loop;
  char err[640];        /* message of the last failure */
} hd_forces;

void hd_forces_init(hd_forces *f, const hd_model *m);
/* Destroy every instance and free the arrays. */
void hd_forces_free(hd_forces *f);

/* Create an instance of ops (user passed to ops->create) and append it;
 * its slices get offsets at the end of each block. HD_E... with f->err. */
int hd_forces_add(hd_forces *f, const hd_force_ops *ops, void *user, int user_added);
/* Index of the module made from ops, or -1 (modules are found by their
 * ops, never by name). */
int hd_forces_find(const hd_forces *f, const hd_force_ops *ops);

/* Initial x, history and inputs of every module into the blocks. */
int hd_forces_init_state(hd_forces *f);

/* Describe entry i of module k's slice `kind` (defaults when the module
 * gives none). */
void hd_forces_entry(const hd_forces *f, int k, hd_entry_kind kind, int i, hd_entry_info *out);

/* The evaluation point of module k at (t, bodies) with continuous states
 * x (the whole modules' block; NULL: the committed f->x). */
hd_force_at hd_forces_at(const hd_forces *f, int k, double t, const hd_body_state *bodies, const double *x);

/* Sum of every module's wrench (6 per body, at the CMs) into out; with
 * record = 1 each module's own wrench is kept too (its channels). Only the
 * modules with every bit of `flags` set take part (0: all). 0, or
 * HD_ENUMERIC with f->err naming the module and the time. */
int hd_forces_eval(hd_forces *f, double t, const hd_body_state *bodies, const double *x, double *out,
                   int record, unsigned flags);

/* Derivatives of all modules' continuous states (nx doubles); SUNDIALS'
 * return contract. */
int hd_forces_derivatives(hd_forces *f, double t, const hd_body_state *bodies, const double *x, double *xdot);

/* The sampled updates at the committed state; *changed is set when a
 * module's wrench changed. 0, or HD_ESTATE with f->err. */
int hd_forces_discrete(hd_forces *f, double t, const hd_body_state *bodies, int *changed);

/* Commit every module's history at the committed state. 0 or HD_ENUMERIC. */
int hd_forces_advance(hd_forces *f, double t, const hd_body_state *bodies);

/* The bodies the modules' added mass acts on at (t, bodies): has[b] = 1
 * when body b appears in a block (0 otherwise); returns how many do, or
 * HD_E... (the set is the model's, the same at every state). */
int hd_forces_added_mass_bodies(hd_forces *f, double t, const hd_body_state *bodies, int *has);

/* 1 when a module's added mass couples two bodies in different slots
 * (bodies *bi and *bj), else 0; HD_E... on failure. */
int hd_forces_added_mass_split(hd_forces *f, double t, const hd_body_state *bodies, const int *slot_of, int *bi,
                               int *bj);

/* Added mass assembled over "slots" (groups of bodies integrated as one:
 * an ODE body, a composite body): slot_of[b] is body b's slot or -1 (its
 * blocks are left out), points[3 b] the point its blocks are taken about
 * (its slot's centre of mass). Adds every module's blocks into A (n x n,
 * row-major, n = 6 slots; slot s has rows 6 s .. 6 s + 5) and their biases
 * into bias (n) — both as the caller prepared them. */
int hd_forces_added_mass(hd_forces *f, double t, const hd_body_state *bodies, const double *x, const int *slot_of,
                         const double *points, int n, double *A, double *bias);

/* Each body's share of the added-mass wrench -A a + bias for the slots'
 * accelerations acc (6 per slot, at the slots' points), moved to the
 * body's CM (6 per body into out, zeroed here). */
int hd_forces_added_mass_shares(hd_forces *f, double t, const hd_body_state *bodies, const double *x,
                                const int *slot_of, const double *points, const double *acc, double *out);

/* 1 when module k's state can be saved and copied; else 0 and why. */
int hd_forces_saveable(const hd_forces *f, char *why, size_t n);

#endif
