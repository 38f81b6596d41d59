#ifndef KENNING_TESTS_FUZZ_FUZZ_CHECK_H_
#define KENNING_TESTS_FUZZ_FUZZ_CHECK_H_

#include <cstdio>
#include <cstdlib>

namespace kenning::fuzz {

//! Ends the run with an abort, which libFuzzer reports as a crash and saves
//! the input of, when a property the code under test promises does not hold.
inline void Require(bool condition, const char* property) {
  if (condition) return;
  std::fprintf(stderr, "fuzz: property violated: %s\n", property);
  std::abort();
}

}  // namespace kenning::fuzz

#endif  // KENNING_TESTS_FUZZ_FUZZ_CHECK_H_
