/* hydrode CLI — a load-case sweep: the sweep file (YAML, docs/sweeps.md)
 * compiled into the list of cases, each a base scene plus `--set`
 * overrides, with the statistics to keep and the lifetime weighting.
 *
 *   app_sweep_load (sweep_file.c): parse and check the file, expand groups,
 *     products and explicit cases into cases (ids 1..n in file order);
 *   app_sweep_probabilities (sweep_prob.c): each case's share of the
 *     lifetime (Weibull wind bins, weights, group fractions);
 *   the runners (sweep_case.c, sweep_local.c, sweep_mpi.c) and the summary
 *     (sweep_summary.c) read this struct and never change it. */
#ifndef HYDRODE_APP_SWEEP_H
#define HYDRODE_APP_SWEEP_H

#include <stddef.h>

#include <hydrode/hd_model.h>

#include "app/rainflow.h"

#define APP_SWEEP_MAX_WOHLER 8   /* Wohler exponents per channel */
#define APP_SWEEP_MAX_CASES 100000

/* Statistics a summary keeps (bits of app_sweep.keep), in column order. */
enum {
  APP_STAT_MEAN = 1 << 0,
  APP_STAT_STD = 1 << 1,
  APP_STAT_MIN = 1 << 2,
  APP_STAT_MAX = 1 << 3,
  APP_STAT_SKEWNESS = 1 << 4,
  APP_STAT_KURTOSIS = 1 << 5,
  APP_STAT_TMIN = 1 << 6,
  APP_STAT_TMAX = 1 << 7,
  APP_STAT_ALL = (1 << 8) - 1
};
#define APP_STAT_COUNT 8
/* Names of the statistics by bit position ("mean" ... "tmax"), then NULL. */
extern const char *const app_stat_names[APP_STAT_COUNT + 1];

/* One scene override of a case. */
typedef struct app_override {
  char *key;     /* key path, e.g. "wind.speed" */
  char *text;    /* "key=value" as `--set` takes it (value in YAML flow form) */
  int drop;      /* 1: the value is null: the key's block is removed from the scene */
  int varies;    /* 1: from product: or cases: (the case's label), 0: from set: */
  int line, col; /* where the sweep file gives it (0 for the command line) */
} app_override;

typedef struct app_sweep_case {
  int id;              /* 1-based, the order of the file */
  int group;           /* index into app_sweep.group */
  app_override *ov;    /* overrides in the order they apply (owned) */
  int nov;
  double weight;       /* relative weight within its group (a case's `weight:`), >= 0 */
  double wind;         /* m/s, the value of its group's wind key; NaN without wind bins */
  int line;            /* sweep file line the case comes from */
} app_sweep_case;

typedef struct app_sweep_group {
  char name[HD_NAME_MAX];
  double fraction;     /* share of the lifetime, >= 0 (default 1) */
  int wind_bins;       /* 1: case probabilities from the Weibull bins of wind_key */
  char wind_key[256];  /* override whose value is the hub-height wind speed */
  double wind_lo, wind_hi; /* m/s, outer bin edges; NaN: half a step beyond the end speeds */
  int first, ncase;    /* its cases: case[first .. first + ncase) */
  int line;
} app_sweep_group;

typedef struct app_sweep_channel {
  char name[HD_NAME_MAX];
  int nwohler;                          /* Wohler exponents, 0 = no DEL */
  double wohler[APP_SWEEP_MAX_WOHLER];  /* - */
  int line, col;                        /* in the sweep file */
  int entry;                            /* its place in channels: (for messages) */
} app_sweep_channel;

typedef struct app_sweep {
  char path[HD_PATH_MAX];    /* the sweep file */
  char name[HD_NAME_MAX];    /* `name:`, or the file's stem */
  char scene[HD_PATH_MAX];   /* the base scene, relative to the sweep file's folder */
  int scene_line;
  int ngroup;
  app_sweep_group *group;    /* owned */
  int ncase;
  app_sweep_case *cases;     /* owned, by id */
  int nchannel;
  app_sweep_channel *channel; /* owned */

  unsigned keep;             /* APP_STAT_* bits kept in the summary */
  double start;              /* s: statistics from this simulated time on */
  app_rf_method method;      /* rainflow rule */
  app_rf_residue residue;    /* what the residue counts as */
  double neq;                /* > 0: equivalent cycles of every case's DEL; 0: neq_frequency x window */
  double neq_frequency;      /* Hz (default 1: pCrunch's N_eq = record length in s) */

  int lifetime;              /* 1 with a lifetime: block */
  double years;              /* lifetime, years of 365.25 days (default 20) */
  int weibull;               /* 1 with lifetime.weibull */
  double weibull_k;          /* shape, - */
  double weibull_c;          /* scale, m/s */
  double weibull_mean;       /* m/s (from mean, or c Gamma(1 + 1/k)) */
  int power;                 /* channel index of lifetime.power (AEP), -1 for none */
  double neq_life;           /* lifetime equivalent cycles; 0: neq_frequency x lifetime */
} app_sweep;

/* Load, check and expand a sweep file. `sets` ("key=value", e.g. from the
 * command line) apply to every case after the file's own overrides. NULL
 * with "FILE:LINE:COL: key: what" in err on failure. */
app_sweep *app_sweep_load(const char *path, const char *const *sets, int nset, char *err, size_t errlen);

/* Free a sweep. Accepts NULL. */
void app_sweep_free(app_sweep *s);

/* The case's label: its varying overrides, "k=v k=v" (into buf, cap bytes). */
void app_sweep_case_label(const app_sweep_case *c, char *buf, size_t cap);

/* Probability of each case (p[ncase]): its share of the lifetime's time.
 * Groups with wind bins: the group's fraction x the Weibull probability of
 * the case's wind bin, split among the cases of that bin by weight; other
 * groups: the fraction split among the group's cases by weight. 0, or -1
 * with a message (a group with wind bins but no lifetime.weibull, speeds
 * that make no bins) naming the sweep file's line. */
int app_sweep_probabilities(const app_sweep *s, double *p, char *err, size_t errlen);

/* The lifetime in seconds. */
double app_sweep_lifetime_seconds(const app_sweep *s);

#endif
