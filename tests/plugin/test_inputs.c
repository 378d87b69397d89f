/* Named inputs (plugin/sim_state.c) and the callback guards (plugin/sim.c).
 * The independent answer for driving a turbine from outside: the same
 * control law written as a turbine controller callback, whose measurements
 * the sim hands it; a C loop that reads the channels and sets GenTq and
 * BldPitchC between steps must reproduce its run. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "test_util.h"

#define FIXED HD_TEST_SCENES "/nrel5mw_fixed.yaml"

static hd_model *fixed_turbine(const char *controller) {
  char ctrl[64];
  snprintf(ctrl, sizeof ctrl, "turbine.controller.type=%s", controller);
  const char *sets[4] = {ctrl, "wind.type=steady", "wind.speed=16", "simulation.duration=60"};
  char err[1024] = "";
  hd_model *m = hd_model_load(FIXED, sets, 4, err, sizeof err);
  if (!m) fprintf(stderr, "%s\n", err);
  assert_non_null(m);
  return m;
}

/* The law: k w^2 torque below rated power, constant power above, and a PI
 * pitch loop on the generator speed with its integrator in `law`. */
typedef struct law {
  double integral, t_last;
  int started;
} law;

#define GEAR 97.0
#define REF_SPEED 122.9096 /* rad/s, generator */

static void control_law(law *c, double t, double gen_speed, double *torque, double *pitch) {
  double dt = c->started ? t - c->t_last : 0.0;
  c->started = 1;
  c->t_last = t;
  double err = gen_speed - REF_SPEED;
  c->integral += err * dt;
  *torque = fmin(2.332287 * gen_speed * gen_speed, 5.0e6 / fmax(gen_speed, 1.0));
  *pitch = fmin(fmax(0.006275604 * err + 0.0008965149 * c->integral, 0.0), 1.5);
}

static int callback(const hd_turbine_meas *in, hd_turbine_cmd *out, void *user, char *err, size_t n) {
  control_law(user, in->t, in->gen_speed, &out->gen_torque, &out->pitch[0]);
  out->pitch[1] = out->pitch[2] = out->pitch[0];
  return 0;
}

static void test_loop_matches_callback(void **state) {
  hd_model *m = fixed_turbine("external");
  hd_sim *a = tu_sim(m), *b = tu_sim(m);
  law la = {0, 0, 0}, lb = {0, 0, 0};
  assert_int_equal(hd_sim_set_turbine_controller(a, callback, &la), 0);
  int itq = hd_sim_input_index(b, "GenTq"), ipc = hd_sim_input_index(b, "BldPitchC");
  int ispeed = hd_sim_channel_index(b, "GenSpeed"), irot = hd_sim_channel_index(a, "RotSpeed");
  assert_true(itq >= 0 && ipc >= hd_sim_input_count(b) && ispeed >= 0 && irot >= 0);
  double worst = 0, worst_pitch = 0;
  for (int k = 0; k < 4000; k++) {
    /* The loop: measure, decide, set, step; the sim's own controller call
     * happens at the same point of the step. */
    double tq, pc;
    control_law(&lb, hd_sim_time(b), hd_sim_channel_value(b, ispeed) * 2 * M_PI / 60, &tq, &pc);
    assert_int_equal(hd_sim_set_input(b, itq, tq), 0);
    assert_int_equal(hd_sim_set_input(b, ipc, pc), 0);
    assert_int_equal(hd_sim_step(a), 0);
    assert_int_equal(hd_sim_step(b), 0);
    double wa = hd_sim_channel_value(a, irot), wb = hd_sim_channel_value(b, irot);
    worst = fmax(worst, fabs(wa - wb) / fabs(wa));
    double pa = hd_sim_channel_value(a, hd_sim_channel_index(a, "BldPitch2"));
    double pb = hd_sim_channel_value(b, hd_sim_channel_index(b, "BldPitch2"));
    worst_pitch = fmax(worst_pitch, fabs(pa - pb) / fmax(fabs(pa), 1.0));
  }
  double p;
  assert_int_equal(hd_sim_get_input(b, hd_sim_input_index(b, "BldPitch3"), &p), 0);
  printf("set_input loop vs callback, 50 s at 16 m/s: rotor speed %.2e, pitch %.2e relative; final pitch %.2f deg\n",
         worst, worst_pitch, p * 180 / M_PI);
  assert_true(p > 0.05); /* the pitch loop was working */
  assert_true(worst < 1e-12);
  assert_true(worst_pitch < 1e-12);
  hd_sim_destroy(a);
  hd_sim_destroy(b);
  hd_model_free(m);
}

static void test_inputs_bad(void **state) {
  hd_model *m = fixed_turbine("baseline");
  hd_sim *s = tu_sim(m);
  int n = hd_sim_input_count(s);
  /* The turbine's eight (five commands, WindDU and the two offsets) and six
   * per body for the commanded wrenches. */
  assert_int_equal(n, 8 + 6 * m->nbody);
  int itq = hd_sim_input_index(s, "GenTq");
  assert_true(itq >= 0);
  assert_string_equal(hd_sim_input_unit(s, itq), "N m");
  /* The baseline controller drives the turbine's inputs. */
  assert_int_equal(hd_sim_set_input(s, itq, 1e4), HD_ESTATE);
  assert_non_null(strstr(hd_sim_last_error(s), "GenTq"));
  assert_non_null(strstr(hd_sim_last_error(s), "external"));
  /* The perturbations are settable whatever the controller. */
  static const char *const any[3] = {"WindDU", "GenTqOffset", "BldPitchOffset"};
  for (int k = 0; k < 3; k++) {
    int i = hd_sim_input_index(s, any[k]);
    assert_true(i >= 0);
    assert_int_equal(hd_sim_set_input(s, i, 0.1), 0);
    assert_int_equal(hd_sim_set_input(s, i, 0.0), 0);
  }
  /* A body's commanded wrench is an input like the others. */
  int ifz = hd_sim_input_index(s, "rotor.Fz");
  assert_true(ifz >= 0);
  assert_int_equal(hd_sim_set_input(s, ifz, NAN), HD_EINVAL);
  assert_int_equal(hd_sim_set_input(s, ifz, INFINITY), HD_EINVAL);
  assert_int_equal(hd_sim_set_input(s, -1, 1.0), HD_EINVAL);
  assert_int_equal(hd_sim_set_input(s, n + 99, 1.0), HD_EINVAL);
  double v = 7;
  assert_int_equal(hd_sim_get_input(s, ifz, &v), 0);
  assert_true(v == 0.0);
  double w[6] = {0, 0, 123.0, 0, 0, 4.0};
  assert_int_equal(hd_sim_set_command_wrench(s, 1, w), 0);
  assert_int_equal(hd_sim_get_input(s, ifz, &v), 0);
  assert_true(v == 123.0);
  assert_int_equal(hd_sim_get_input(s, ifz + 3, &v), 0);
  assert_true(v == 4.0);
  assert_int_equal(hd_sim_input_index(s, "nothing"), -1);
  assert_int_equal(hd_sim_input_index(NULL, "GenTq"), -1);
  assert_null(hd_sim_input_name(s, -1));
  assert_int_equal(hd_sim_get_input(s, ifz, NULL), HD_EINVAL);
  /* Inputs are state: they are in the vector, under their names. */
  int is = hd_sim_state_index(s, "rotor.Fz");
  assert_true(is >= 0 && hd_sim_state_kind(s, is) == HD_STATE_INPUT);
  hd_sim_destroy(s);
  hd_model_free(m);
}

/* From inside a callback the calls that would rebuild or move the sim
 * under it refuse. */
typedef struct probe {
  hd_sim *s;
  int codes[8];
  hd_sim *copy;
  int called;
} probe;

static int no_force(const void *self, const hd_model *m, const hd_force_at *at, double *w) { return 0; }

static int guarded(hd_sim *s, double t, void *user) {
  probe *p = user;
  if (p->called++) return 0;
  static const hd_force_ops ops = {.name = "Late", .compute = no_force};
  int n = hd_sim_state_size(s);
  double *x = calloc((size_t)n, sizeof(double));
  hd_sim_get_state(s, x, n);
  p->codes[0] = hd_sim_step(s);
  p->codes[1] = hd_sim_reset(s);
  p->codes[2] = hd_sim_destroy(s);
  p->codes[3] = hd_sim_set_state(s, x, n);
  p->codes[4] = hd_sim_restore(s, "/nonexistent.chk");
  p->codes[5] = hd_sim_equilibrium(s, NULL);
  p->codes[6] = hd_sim_add_force(s, &ops, NULL);
  char err[256] = "";
  p->copy = hd_sim_copy(s, err, sizeof err);
  p->codes[7] = strstr(err, "callback") ? HD_ESTATE : 0;
  free(x);
  /* Reading and setting inputs is what a callback is for. */
  return hd_sim_set_input(s, hd_sim_input_index(s, "rotor.Fx"), 1.0);
}

static void test_callback_guards(void **state) {
  hd_model *m = fixed_turbine("baseline");
  hd_sim *s = tu_sim(m);
  probe p = {s, {0}, NULL, 0};
  assert_int_equal(hd_sim_set_controller(s, guarded, &p, 0), 0);
  assert_int_equal(hd_sim_step(s), 0);
  assert_true(p.called == 1);
  for (int i = 0; i < 8; i++) assert_int_equal(p.codes[i], HD_ESTATE);
  assert_null(p.copy);
  /* The sim is whole and steps on; outside a callback the calls work. */
  double t = hd_sim_time(s);
  assert_int_equal(hd_sim_step(s), 0);
  assert_true(hd_sim_time(s) > t);
  assert_int_equal(hd_sim_reset(s), 0);
  assert_int_equal(hd_sim_destroy(s), 0);
  hd_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_loop_matches_callback),
      cmocka_unit_test(test_inputs_bad),
      cmocka_unit_test(test_callback_guards),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
