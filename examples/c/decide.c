/* The paper's Fig. 6 push through the omnicap C API.
 *
 *   cargo build -p omnicap-capi            # target/debug/libomnicap.{so,a}
 *   cargo run -- compute                   # nao-paper-m20-disk.ocdb
 *   gcc -std=c11 -Wall -Wextra -Werror -Iinclude examples/c/decide.c \
 *       -Ltarget/debug -lomnicap -Wl,-rpath,"$PWD/target/debug" -o decide
 *   ./decide nao-paper-m20-disk.ocdb
 *
 * Exits 0 when the controller says two steps are needed (the paper's
 * analysis), 1 otherwise, 2 on a usage or library error. */
#include <math.h>
#include <stdio.h>

#include "omnicap.h"

static const char *outcome_name(omnicap_outcome outcome) {
  switch (outcome) {
    case OMNICAP_OUTCOME_INVALID: return "invalid";
    case OMNICAP_OUTCOME_BALANCED: return "balanced";
    case OMNICAP_OUTCOME_STEP: return "step";
    case OMNICAP_OUTCOME_NOT_CAPTURABLE: return "not-capturable";
    default: return "unknown";
  }
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s DATABASE.ocdb\n", argv[0]);
    return 2;
  }
  printf("omnicap %s\n", omnicap_version());

  omnicap_database *db = NULL;
  omnicap_status status = omnicap_database_load(argv[1], &db);
  if (status != OMNICAP_OK) {
    fprintf(stderr, "error %u: %s\n", (unsigned)status, omnicap_last_error_message());
    return 2;
  }
  omnicap_controller *ctl = NULL;
  status = omnicap_controller_new(db, NULL /* exact lookup, refine 1 */, &ctl);
  omnicap_database_free(db); /* the controller keeps its own copy */
  if (status != OMNICAP_OK) {
    fprintf(stderr, "error %u: %s\n", (unsigned)status, omnicap_last_error_message());
    return 2;
  }

  /* right foot at the origin, CoM above it, pushed to (-0.26, -0.14) m/s,
   * left foot lifted at (0, 0.10) m, the planner wants it back there */
  omnicap_situation s = {
      .com = {0.0, 0.0},
      .com_vel = {-0.26, -0.14},
      .support_side = OMNICAP_SIDE_RIGHT,
      .support_pos = {0.0, 0.0},
      .swing = {0.0, 0.10},
      .reference = {0.0, 0.10},
  };
  /* struct_size set to this header's sizeof: the library writes only the
   * fields this program knows */
  omnicap_decision d = OMNICAP_DECISION_INIT;
  status = omnicap_controller_decide(ctl, &s, &d);
  if (status != OMNICAP_OK) {
    fprintf(stderr, "error %u: %s\n", (unsigned)status, omnicap_last_error_message());
    omnicap_controller_free(ctl);
    return 2;
  }
  printf("outcome %s, capturable %s, steps %d\n", outcome_name(d.outcome),
         d.capturable ? "yes" : "no", (int)d.steps);
  printf("landing (%.4f, %.4f) m after %.4f s; ICP (%.4f, %.4f) m\n", d.landing[0],
         d.landing[1], d.step_duration_s, d.icp[0], d.icp[1]);
  printf("CoP (%.4f, %.4f) m (choice %d) held during the step; double support %.3f s\n",
         d.cop[0], d.cop[1], (int)d.cop_choice, d.double_support_s);

  /* a non-finite input is an error with an invalid decision, never an answer */
  omnicap_situation bad = s;
  bad.com_vel[0] = NAN;
  omnicap_decision e = OMNICAP_DECISION_INIT;
  omnicap_status bad_status = omnicap_controller_decide(ctl, &bad, &e);
  printf("NaN velocity: error %u (%s), outcome %s\n", (unsigned)bad_status,
         omnicap_last_error_message(), outcome_name(e.outcome));

  /* a decision whose struct_size was never set is refused, not overrun */
  omnicap_decision unset = {0};
  omnicap_status unset_status = omnicap_controller_decide(ctl, &s, &unset);
  printf("unset struct_size: error %u (%s)\n", (unsigned)unset_status,
         omnicap_last_error_message());
  omnicap_controller_free(ctl);

  /* the paper's model: its CoP (choice 0) on the support foot's rim, no
   * double support */
  double cop_r2 = d.cop[0] * d.cop[0] + d.cop[1] * d.cop[1];
  int ok = d.outcome == OMNICAP_OUTCOME_STEP && d.capturable && d.steps == 2 &&
           d.struct_size == sizeof d && d.cop_choice >= 0 && cop_r2 <= 0.04 * 0.04 + 1e-9 &&
           d.double_support_s >= 0.0 && bad_status == OMNICAP_NON_FINITE_INPUT &&
           e.outcome == OMNICAP_OUTCOME_INVALID && !e.capturable && isnan(e.cop[0]) &&
           unset_status == OMNICAP_INVALID_ARGUMENT;
  if (!ok) {
    fprintf(stderr, "unexpected decision: the paper's analysis says 2 steps\n");
    return 1;
  }
  return 0;
}
