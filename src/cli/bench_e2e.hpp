// `alhazen bench --end-to-end`: the whole program measured as a user runs
// it (docs/paths.md, "End-to-end benchmark"); cmd_bench_e2e.cpp.
#pragma once

#include <string>

namespace alhazen::cli {

/// Returns printf's text for fmt and its arguments, cut at 1,023 bytes (the
/// benchmarks' report lines); defined in cmd_bench.cpp.
__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...);

/// Runs `alhazen bench --end-to-end ...` (argv[0] is "bench"); returns the
/// exit code.
int run_bench_end_to_end(int argc, char** argv);

}  // namespace alhazen::cli
