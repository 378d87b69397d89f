/* CVODE owner (cvode_integrator.h). */
#include "plugin/cvode_integrator.h"

#include <cvode/cvode.h>
#include <hydrode/hd_error.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct hd_cvode {
  SUNContext ctx;
  N_Vector y;
  SUNMatrix J;
  SUNLinearSolver ls;
  void *mem;
  hd_rhs_fn f;
  void *user;
  double t;
};

static int rhs(realtype t, N_Vector y, N_Vector ydot, void *ud) {
  hd_cvode *c = ud;
  return c->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), c->user);
}

hd_cvode *hd_cvode_create(int n, double *y, double t0, hd_rhs_fn f, void *user, double rtol,
                          double atol, char *err, size_t errlen) {
  hd_cvode *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->f = f;
  c->user = user;
  c->t = t0;
  int ok = SUNContext_Create(NULL, &c->ctx) == 0;
  if (ok) ok = (c->y = N_VMake_Serial(n, y, c->ctx)) != NULL;
  if (ok) ok = (c->mem = CVodeCreate(CV_ADAMS, c->ctx)) != NULL;
  if (ok) ok = CVodeInit(c->mem, rhs, t0, c->y) == CV_SUCCESS;
  if (ok) ok = CVodeSStolerances(c->mem, rtol, atol) == CV_SUCCESS;
  if (ok) ok = CVodeSetUserData(c->mem, c) == CV_SUCCESS;
  if (ok) ok = CVodeSetMaxNumSteps(c->mem, 1000000) == CV_SUCCESS;
  if (ok) ok = (c->J = SUNDenseMatrix(n, n, c->ctx)) != NULL;
  if (ok) ok = (c->ls = SUNLinSol_Dense(c->y, c->J, c->ctx)) != NULL;
  if (ok) ok = CVodeSetLinearSolver(c->mem, c->ls, c->J) == CV_SUCCESS;
  if (!ok) {
    if (err && errlen) snprintf(err, errlen, "CVODE could not be set up for %d states", n);
    hd_cvode_destroy(c);
    return NULL;
  }
  return c;
}

void hd_cvode_destroy(hd_cvode *c) {
  if (!c) return;
  if (c->mem) CVodeFree(&c->mem);
  if (c->ls) SUNLinSolFree(c->ls);
  if (c->J) SUNMatDestroy(c->J);
  if (c->y) N_VDestroy(c->y);
  if (c->ctx) SUNContext_Free(&c->ctx);
  free(c);
}

int hd_cvode_reinit(hd_cvode *c, double t0) {
  c->t = t0;
  return CVodeReInit(c->mem, t0, c->y) == CV_SUCCESS ? HD_OK : HD_ENUMERIC;
}

int hd_cvode_advance(hd_cvode *c, double t1) {
  realtype tret;
  if (CVodeSetStopTime(c->mem, t1) != CV_SUCCESS) return HD_ENUMERIC;
  int flag = CVode(c->mem, t1, c->y, &tret, CV_NORMAL);
  if (flag < 0) return HD_ENUMERIC;
  c->t = tret;
  return HD_OK;
}
