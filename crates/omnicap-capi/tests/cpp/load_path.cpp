// omnicap::Database::load(std::string) refuses a path with an embedded NUL
// byte: passing c_str() would end the path at the NUL and load
// another file without a word. Built and run by tests/cpp_wrapper.rs with
// the path of a valid database as its argument.
#include <cstdio>
#include <string>

#include "omnicap.hpp"

int main(int argc, char **argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DATABASE\n", argv[0]);
    return 64;
  }
  const std::string good = argv[1];
  try {
    omnicap::Database::load(good);
  } catch (const omnicap::Error &e) {
    std::fprintf(stderr, "the valid database did not load: %s\n", e.what());
    return 10;
  }
  // the valid path, then a NUL and more: must not load the valid file
  const std::string bad = good + std::string("\0.other", 7);
  try {
    omnicap::Database::load(bad);
    std::fprintf(stderr, "loaded %s: the path was cut at its NUL byte\n", good.c_str());
    return 1;
  } catch (const omnicap::Error &e) {
    if (e.status() != OMNICAP_INVALID_ARGUMENT) {
      std::fprintf(stderr, "status %u, want OMNICAP_INVALID_ARGUMENT: %s\n",
                   static_cast<unsigned>(e.status()), e.what());
      return 2;
    }
    if (std::string(e.what()).find("NUL") == std::string::npos) {
      std::fprintf(stderr, "the message does not say NUL: %s\n", e.what());
      return 3;
    }
  }
  std::puts("ok");
  return 0;
}
