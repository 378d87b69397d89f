/* ARKODE explicit Runge-Kutta owner (erk_integrator.h). */
#include "plugin/erk_integrator.h"

#include <arkode/arkode_erkstep.h>
#include <hydrode/hd_error.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <sundials/sundials_context.h>

struct hd_erk {
  SUNContext ctx;
  N_Vector y;
  void *mem;
  hd_rhs_fn f;
  void *user;
  char msg[256]; /* ARKODE's last error message (its handler writes here, never to stderr) */
};

static int rhs(realtype t, N_Vector y, N_Vector ydot, void *ud) {
  hd_erk *e = ud;
  return e->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), e->user);
}

/* ARKODE's messages go to the integrator, and from there to the sim's
 * error text; nothing is printed. */
static void on_error(int code, const char *module, const char *function, char *msg, void *ud) {
  hd_erk *e = ud;
  snprintf(e->msg, sizeof e->msg, "%s (%s, %s, flag %d)", msg, module, function, code);
}

hd_erk *hd_erk_create(int n, hd_rhs_fn f, void *user, double rtol, double atol, char *err, size_t errlen) {
  hd_erk *e = calloc(1, sizeof *e);
  if (!e) return NULL;
  e->f = f;
  e->user = user;
  int ok = n > 0 && SUNContext_Create(NULL, &e->ctx) == 0;
  /* ERKStepCreate copies an initial state: a zero vector of its own, gone
   * once created; from then on e->y wraps the caller's array (advance). */
  N_Vector y0 = ok ? N_VNew_Serial(n, e->ctx) : NULL;
  if (ok) ok = y0 && (e->y = N_VNewEmpty_Serial(n, e->ctx)) != NULL;
  if (ok) N_VConst(0.0, y0);
  if (ok) ok = (e->mem = ERKStepCreate(rhs, 0.0, y0, e->ctx)) != NULL;
  if (y0) N_VDestroy(y0);
  if (ok) ok = ERKStepSetErrHandlerFn(e->mem, on_error, e) == ARK_SUCCESS;
  if (ok) ok = ERKStepSetTableNum(e->mem, ARKODE_DORMAND_PRINCE_7_4_5) == ARK_SUCCESS;
  if (ok) ok = ERKStepSStolerances(e->mem, rtol, atol) == ARK_SUCCESS;
  if (ok) ok = ERKStepSetUserData(e->mem, e) == ARK_SUCCESS;
  if (ok) ok = ERKStepSetMaxNumSteps(e->mem, 1000000) == ARK_SUCCESS;
  if (!ok) {
    if (err && errlen) snprintf(err, errlen, "ARKODE could not be set up for %d states", n);
    hd_erk_destroy(e);
    return NULL;
  }
  return e;
}

void hd_erk_destroy(hd_erk *e) {
  if (!e) return;
  if (e->mem) ERKStepFree(&e->mem);
  if (e->y) N_VDestroy(e->y);
  if (e->ctx) SUNContext_Free(&e->ctx);
  free(e);
}

int hd_erk_advance(hd_erk *e, double *y, double t0, double t1, double *h, char *err, size_t errlen) {
  realtype tret;
  e->msg[0] = 0;
  N_VSetArrayPointer(y, e->y);
  /* A restart at every call: ARKODE keeps no history from one sim step
   * to the next, the step size to begin with comes from the caller. */
  int ok = ERKStepReInit(e->mem, rhs, t0, e->y) == ARK_SUCCESS && ERKStepSetInitStep(e->mem, *h) == ARK_SUCCESS &&
           ERKStepSetStopTime(e->mem, t1) == ARK_SUCCESS;
  int flag = ok ? ERKStepEvolve(e->mem, t1, e->y, &tret, ARK_NORMAL) : -1;
  if (flag < 0) {
    if (err && errlen) snprintf(err, errlen, "ARKODE: %s", e->msg[0] ? e->msg : "set-up failed");
    return HD_ENUMERIC;
  }
  realtype hn = 0;
  ERKStepGetCurrentStep(e->mem, &hn);
  *h = hn;
  return HD_OK;
}
