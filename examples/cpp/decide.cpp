// The paper's Fig. 6 push through the C++ wrapper include/omnicap.hpp.
//
//   cargo build -p omnicap-capi            # target/debug/libomnicap.{so,a}
//   cargo run -- compute                   # nao-paper-m20-disk.ocdb
//   g++ -std=c++17 -Wall -Wextra -Werror -Iinclude examples/cpp/decide.cpp
//       target/debug/libomnicap.a -lpthread -ldl -lm -o decide_cpp   (one line)
//   ./decide_cpp nao-paper-m20-disk.ocdb
//
// Exits 0 when the controller says two steps are needed, 1 otherwise, 2 on
// a usage or library error.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

#include "omnicap.hpp"

int main(int argc, char **argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " DATABASE.ocdb\n";
    return 2;
  }
  try {
    std::cout << "omnicap " << omnicap::version() << "\n";
    const omnicap::Controller ctl(omnicap::Database::load(argv[1]));

    const double com[2] = {0.0, 0.0}, com_vel[2] = {-0.26, -0.14};
    const double support[2] = {0.0, 0.0}, swing[2] = {0.0, 0.10}, reference[2] = {0.0, 0.10};
    const omnicap_situation s =
        omnicap::situation(com, com_vel, OMNICAP_SIDE_RIGHT, support, swing, reference);
    const omnicap_decision d = ctl.decide(s);  // throws on an error
    std::printf("outcome %s, capturable %s, steps %d\n", omnicap::outcome_name(d.outcome),
                d.capturable ? "yes" : "no", static_cast<int>(d.steps));
    std::printf("landing (%.4f, %.4f) m after %.4f s; ICP (%.4f, %.4f) m\n", d.landing[0],
                d.landing[1], d.step_duration_s, d.icp[0], d.icp[1]);
    std::printf("CoP (%.4f, %.4f) m (choice %d) held during the step; double support %.3f s\n",
                d.cop[0], d.cop[1], static_cast<int>(d.cop_choice), d.double_support_s);

    // the real-time form: a status, no exception
    omnicap_situation bad = s;
    bad.swing[1] = std::numeric_limits<double>::infinity();
    omnicap_decision e = OMNICAP_DECISION_INIT;
    const omnicap_status status = ctl.decide(bad, e);
    std::printf("infinite swing: status %u, outcome %s\n", static_cast<unsigned>(status),
                omnicap::outcome_name(e.outcome));

    // the throwing form of the same
    bool threw = false;
    try {
      (void)ctl.decide(bad);
    } catch (const omnicap::Error &err) {
      threw = err.status() == OMNICAP_NON_FINITE_INPUT;
      std::cout << "thrown: " << err.what() << "\n";
    }

    // a bad file is an exception naming its kind
    bool file_error = false;
    try {
      (void)omnicap::Database::load("/nonexistent/omnicap.ocdb");
    } catch (const omnicap::Error &err) {
      file_error = err.status() == OMNICAP_FILE_ERROR;
    }

    const double cop_r = std::hypot(d.cop[0], d.cop[1]);
    const bool ok = d.outcome == OMNICAP_OUTCOME_STEP && d.capturable && d.steps == 2 &&
                    d.struct_size == sizeof d && d.cop_choice >= 0 && cop_r <= 0.04 + 1e-9 &&
                    d.double_support_s >= 0.0 && std::isnan(e.cop[0]) && status == OMNICAP_NON_FINITE_INPUT && e.outcome == OMNICAP_OUTCOME_INVALID &&
                    threw && file_error;
    if (!ok) {
      std::cerr << "unexpected decision: the paper's analysis says 2 steps\n";
      return 1;
    }
    return 0;
  } catch (const omnicap::Error &err) {
    std::cerr << "error " << static_cast<unsigned>(err.status()) << ": " << err.what() << "\n";
    return 2;
  }
}
