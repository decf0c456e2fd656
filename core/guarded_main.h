// The body of a program's main(): an exception nothing expected (a filesystem error, bad_alloc, a
// JSON type error) ends the run with its message and exit code 1, not with std::terminate's abort
// and a core dump. Used by the `mogra` CLI and every bench.
#pragma once

#include <cstdio>
#include <exception>

namespace mogra {

// `body` is callable as int(int argc, char** argv); `name` prefixes the message on stderr.
template <class Body>
int GuardedMain(const char* name, int argc, char** argv, Body body) noexcept {
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: error: unknown exception\n", name);
  }
  return 1;
}

}  // namespace mogra
