/* hydrode CLI — rainflow cycle counting (ASTM E1049-85, section 5.4.4),
 * streamed sample by sample, with a choice of what to do with the residue.
 *
 * Samples first pass a turning-point filter: a run of equal values counts
 * once, and only the extremes of monotone runs (plus the first and the last
 * sample) reach the counter. Two counters, which give the same closed
 * cycles and the same residue (McInnes and Meehan, Int. J. Fatigue 30
 * (2008) 547-559, prove the equivalence; tests/app/test_rainflow.c checks
 * it on random series):
 *  - four-point: on the last four reversals A B C D, when B and C lie within
 *    [min(A, D), max(A, D)] the pair B C closes a cycle of range |B - C| and
 *    is removed;
 *  - three-point (the standard's own wording): with X the latest range and Y
 *    the one before, X >= Y closes Y as a cycle, unless Y holds the first
 *    reversal still on the stack; then that reversal leaves the stack as a
 *    residue point (the standard counts Y as half a cycle there).
 * What stays open at the end, the residue (a sequence of reversals whose
 * ranges first grow, then shrink), is counted as
 *  - APP_RF_HALF: each range between consecutive residue reversals as half a
 *    cycle (the standard's rule; MLife's default, UCMult 0.5);
 *  - APP_RF_FULL: each as a whole cycle (conservative);
 *  - APP_RF_REPEATED: the cycles the residue closes when the history repeats
 *    (the residue followed by itself through the four-point counter, closed
 *    cycles only: the result of the standard's section 5.4.5 for repeating
 *    histories; fatpack's and pCrunch's treatment).
 * Cycles keep range and mean (for a later mean-stress correction); no
 * binning. Engine-free; memory grows with the count of cycles.
 *
 * Ties: when neighbouring ranges are equal (a sampled pure sine) the
 * three-point rule leaves some cycles the four-point rule closes in the
 * residue, as two halves: the same damage under APP_RF_HALF. FULL and
 * REPEATED first close what the residue still holds with the four-point
 * rule, so that both counters give the same cycles there too. */
#ifndef HYDRODE_APP_RAINFLOW_H
#define HYDRODE_APP_RAINFLOW_H

typedef enum app_rf_method {
  APP_RF_FOUR_POINT = 0,
  APP_RF_THREE_POINT = 1
} app_rf_method;

typedef enum app_rf_residue {
  APP_RF_HALF = 0,
  APP_RF_FULL = 1,
  APP_RF_REPEATED = 2
} app_rf_residue;

typedef struct app_cycle {
  double range;   /* peak-to-valley range, unit of the signal, >= 0 */
  double mean;    /* (peak + valley) / 2, unit of the signal */
  double count;   /* 1 for a closed cycle, 0.5 for half a cycle */
} app_cycle;

typedef struct app_rainflow {
  app_rf_method method;
  long nsample;        /* samples pushed */
  double cand;         /* extreme of the current monotone run */
  int dir;             /* +1 rising, -1 falling, 0 not known yet */
  double *stack;       /* reversals still open, oldest first */
  int nstack, capstack;
  double *front;       /* three-point: reversals that left the bottom of the stack (residue) */
  int nfront, capfront;
  app_cycle *cycle;    /* cycles counted, in the order they closed */
  int ncycle, capcycle;
  int nomem;           /* 1 once an allocation failed (then every call returns -1) */
} app_rainflow;

/* Empty counter. */
void app_rainflow_init(app_rainflow *rf, app_rf_method method);

/* One more sample. 0, or -1 when out of memory. */
int app_rainflow_push(app_rainflow *rf, double x);

/* End of the series: the last sample becomes a reversal and the residue is
 * counted as `how` says. Afterwards rf->cycle[0 .. ncycle) holds every
 * cycle. 0, or -1 when out of memory. */
int app_rainflow_finish(app_rainflow *rf, app_rf_residue how);

/* Free the arrays (the struct itself is the caller's). */
void app_rainflow_free(app_rainflow *rf);

#endif
