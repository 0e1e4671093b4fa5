// Sample sizes for a sanitizer build (IRD_SANITIZE, docs/robustness.md).
//
// Under AddressSanitizer + UndefinedBehaviorSanitizer the arm's kinematics and trajectory
// optimiser run 10-20× slower in CPU time than in a Release build (perf: Eigen's small
// fixed-size expressions become out-of-line calls, and ASan checks every copy), so the tests
// that plan or check hundreds of arm trajectories took up to 44 minutes on the shared machine,
// half of CI's budget on their own. In a sanitizer build (tests/CMakeLists.txt defines
// IRD_SANITIZED) they take a smaller sample of the same sequence with the same assertions: the
// sanitizers look for memory errors and undefined behaviour, which the first scenes exercise as
// the last do; the full-size surveys and their statistical bounds are checked in the normal
// builds (g++ and clang Release), which run every test at full size.
#pragma once

namespace ird::test {

#ifdef IRD_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

/// `full` in a normal build, `sanitized` in a sanitizer build.
constexpr int full_or_sanitized(int full, int sanitized) { return kSanitized ? sanitized : full; }

}  // namespace ird::test
