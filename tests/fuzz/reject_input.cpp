// alhazen_fuzz::reject_input (reject_input.hpp).  The linker defines __start___sancov_cntrs and
// __stop___sancov_cntrs around the output section that holds the inline 8-bit counters of every
// instrumented translation unit (the executable is one module: the library components are static
// archives); libFuzzer registers the same range (__sanitizer_cov_8bit_counters_init) and reads it
// after each execution.  Weak: absent (null) in a build without coverage, then nothing is cleared.
// This file must not be instrumented (tests/fuzz/CMakeLists.txt compiles it without
// -fsanitize=fuzzer-no-link).
#include "fuzz/reject_input.hpp"

#include <cstdint>
#include <cstring>

extern "C" {
__attribute__((weak, visibility("hidden"))) extern std::uint8_t __start___sancov_cntrs[];
__attribute__((weak, visibility("hidden"))) extern std::uint8_t __stop___sancov_cntrs[];
}

namespace alhazen_fuzz {

void reject_input() noexcept {
    if (__start___sancov_cntrs && __stop___sancov_cntrs > __start___sancov_cntrs)
        std::memset(__start___sancov_cntrs, 0, static_cast<std::size_t>(__stop___sancov_cntrs - __start___sancov_cntrs));
}

}  // namespace alhazen_fuzz
