/* Rainflow counting (see rainflow.h). */
#include "app/rainflow.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void app_rainflow_init(app_rainflow *rf, app_rf_method method) {
  memset(rf, 0, sizeof *rf);
  rf->method = method;
}

void app_rainflow_free(app_rainflow *rf) {
  free(rf->stack);
  free(rf->front);
  free(rf->cycle);
  rf->stack = rf->front = NULL;
  rf->cycle = NULL;
  rf->nstack = rf->nfront = rf->ncycle = 0;
  rf->capstack = rf->capfront = rf->capcycle = 0;
}

/* Grows *a (elements of `size` bytes) to hold one more beyond *n. */
static int reserve(void **a, int n, int *cap, size_t size) {
  if (n < *cap) return 0;
  int ncap = *cap ? 2 * *cap : 64;
  void *p = realloc(*a, (size_t)ncap * size);
  if (!p) return -1;
  *a = p;
  *cap = ncap;
  return 0;
}

static int add_cycle(app_rainflow *rf, double a, double b, double count) {
  if (reserve((void **)&rf->cycle, rf->ncycle, &rf->capcycle, sizeof *rf->cycle)) return -1;
  app_cycle *c = &rf->cycle[rf->ncycle++];
  c->range = fabs(a - b);
  c->mean = 0.5 * (a + b);
  c->count = count;
  return 0;
}

/* Four-point rule on the top of the stack, repeated while it closes cycles. */
static int close_four_point(app_rainflow *rf) {
  while (rf->nstack >= 4) {
    double *s = rf->stack + rf->nstack - 4;
    double lo = fmin(s[0], s[3]), hi = fmax(s[0], s[3]);
    if (!(fmin(s[1], s[2]) >= lo && fmax(s[1], s[2]) <= hi)) break;
    if (add_cycle(rf, s[1], s[2], 1.0)) return -1;
    s[1] = s[3];
    rf->nstack -= 2;
  }
  return 0;
}

/* Three-point rule of ASTM E1049 5.4.4 (steps 2 to 4). */
static int close_three_point(app_rainflow *rf) {
  while (rf->nstack >= 3) {
    double *s = rf->stack + rf->nstack - 3;
    double X = fabs(s[2] - s[1]), Y = fabs(s[1] - s[0]);
    if (X < Y) break;
    if (rf->nstack == 3) {
      /* Y holds the starting point: it becomes residue (half a cycle). */
      if (reserve((void **)&rf->front, rf->nfront, &rf->capfront, sizeof *rf->front)) return -1;
      rf->front[rf->nfront++] = rf->stack[0];
      memmove(rf->stack, rf->stack + 1, 2 * sizeof *rf->stack);
      rf->nstack = 2;
      continue;
    }
    if (add_cycle(rf, s[0], s[1], 1.0)) return -1;
    s[0] = s[2];
    rf->nstack -= 2;
  }
  return 0;
}

static int add_reversal(app_rainflow *rf, double x) {
  if (reserve((void **)&rf->stack, rf->nstack, &rf->capstack, sizeof *rf->stack)) return -1;
  rf->stack[rf->nstack++] = x;
  return rf->method == APP_RF_THREE_POINT ? close_three_point(rf) : close_four_point(rf);
}

int app_rainflow_push(app_rainflow *rf, double x) {
  if (rf->nomem) return -1;
  int rc = 0;
  if (rf->nsample++ == 0) {
    rf->cand = x;
    rf->dir = 0;
    rc = add_reversal(rf, x); /* the first sample starts the history */
  } else if (x != rf->cand) {
    /* The run's extreme is a reversal once the direction turns; before
     * the first turn cand only moves the end of the run that the first
     * sample (already on the stack) started. */
    int d = x > rf->cand ? 1 : -1;
    if (rf->dir != 0 && d != rf->dir) rc = add_reversal(rf, rf->cand);
    rf->dir = d;
    rf->cand = x;
  }
  if (rc) rf->nomem = 1;
  return rc;
}

/* The last sample ends the history (unless it was the only one). */
static int end_history(app_rainflow *rf) {
  int rc = rf->nsample > 1 && rf->dir != 0 ? add_reversal(rf, rf->cand) : 0;
  rf->dir = 0;
  return rc;
}

static int copy_closed(app_rainflow *dst, const app_rainflow *src) {
  for (int i = 0; i < src->ncycle; i++) {
    if (reserve((void **)&dst->cycle, dst->ncycle, &dst->capcycle, sizeof *dst->cycle)) return -1;
    dst->cycle[dst->ncycle++] = src->cycle[i];
  }
  return 0;
}

/* Whole-cycle treatments of the residue r[0 .. n). The four-point rule
 * first closes what r still holds: nothing after the four-point counter,
 * but the three-point rule leaves cycles of equal neighbouring ranges in
 * the residue (as two halves), which repeating or doubling would count
 * twice. Then FULL counts the ranges of the reduced residue as cycles, and
 * REPEATED counts what the reduced residue followed by itself closes. */
static int count_whole(app_rainflow *rf, const double *r, int n, app_rf_residue how) {
  app_rainflow red, twice;
  app_rainflow_init(&red, APP_RF_FOUR_POINT);
  app_rainflow_init(&twice, APP_RF_FOUR_POINT);
  int rc = 0;
  for (int i = 0; i < n && !rc; i++) rc = app_rainflow_push(&red, r[i]);
  if (!rc) rc = end_history(&red);
  if (!rc) rc = copy_closed(rf, &red);
  if (!rc && how == APP_RF_FULL) {
    for (int i = 0; i + 1 < red.nstack && !rc; i++) rc = add_cycle(rf, red.stack[i], red.stack[i + 1], 1.0);
  } else if (!rc) {
    for (int pass = 0; pass < 2 && !rc; pass++)
      for (int i = 0; i < red.nstack && !rc; i++) rc = app_rainflow_push(&twice, red.stack[i]);
    if (!rc) rc = end_history(&twice);
    if (!rc) rc = copy_closed(rf, &twice);
  }
  app_rainflow_free(&red);
  app_rainflow_free(&twice);
  return rc;
}

int app_rainflow_finish(app_rainflow *rf, app_rf_residue how) {
  if (rf->nomem) return -1;
  int rc = end_history(rf);
  /* Residue, oldest first: what left the stack's bottom, then the stack. */
  int n = rf->nfront + rf->nstack;
  double *r = n > 0 ? malloc((size_t)n * sizeof *r) : NULL;
  if (!rc && n > 0 && !r) rc = -1;
  if (!rc && n > 0) {
    if (rf->nfront) memcpy(r, rf->front, (size_t)rf->nfront * sizeof *r);
    if (rf->nstack) memcpy(r + rf->nfront, rf->stack, (size_t)rf->nstack * sizeof *r);
    if (how == APP_RF_HALF) {
      for (int i = 0; i + 1 < n && !rc; i++) rc = add_cycle(rf, r[i], r[i + 1], 0.5);
    } else {
      rc = count_whole(rf, r, n, how);
    }
  }
  free(r);
  rf->nfront = rf->nstack = 0;
  if (rc) rf->nomem = 1;
  return rc;
}
