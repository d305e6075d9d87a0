// `alhazen bench --end-to-end`: the whole program measured as a user runs
// it (docs/paths.md, "End-to-end benchmark"); cmd_bench_e2e.cpp.
#pragma once

namespace alhazen::cli {

/// Runs `alhazen bench --end-to-end ...` (argv[0] is "bench"); returns the
/// exit code.
int run_bench_end_to_end(int argc, char** argv);

}  // namespace alhazen::cli
