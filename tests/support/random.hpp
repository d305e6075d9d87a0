// Test support: a printed, overridable random seed and an iteration multiplier.
//   ALHAZEN_TEST_SEED=<u64>        overrides the seed (default: fixed per test)
//   ALHAZEN_TEST_MULTIPLIER=<k>    multiplies iteration counts (default 1; k may be a fraction)
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace alhazen_test {

/// Returns the seed to use for `test_name`, printing it so a failure can be replayed.
inline std::uint64_t test_seed(const char* test_name, std::uint64_t default_seed) {
    std::uint64_t seed = default_seed;
    if (const char* e = std::getenv("ALHAZEN_TEST_SEED")) seed = std::strtoull(e, nullptr, 0);
    std::printf("[%s] seed=%llu (override with ALHAZEN_TEST_SEED)\n", test_name,
                static_cast<unsigned long long>(seed));
    std::fflush(stdout);
    return seed;
}

/// Returns ALHAZEN_TEST_MULTIPLIER: a positive decimal (default 1; unset, unparsable or not
/// positive reads as 1).  Fractions scale the randomized volume down: the sanitizer script runs
/// the suite at 0.25 (docs/hardening.md, "Sanitizers"); the full volume runs in the plain build.
inline double multiplier() {
    double k = 1.0;
    if (const char* e = std::getenv("ALHAZEN_TEST_MULTIPLIER")) {
        char* end = nullptr;
        const double v = std::strtod(e, &end);
        if (end != e && *end == '\0' && v > 0.0 && v < 1e6) k = v;
    }
    return k;
}

/// Returns `base` times ALHAZEN_TEST_MULTIPLIER, rounded down, and at least 1.
inline long iterations(long base) {
    const double n = static_cast<double>(base) * multiplier();
    return n < 1.0 ? 1 : static_cast<long>(n);
}

}  // namespace alhazen_test
