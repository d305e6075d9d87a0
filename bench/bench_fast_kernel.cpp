// alhazen_bench_fast_kernel — the fast path's per-query cost on chosen families, for
// instruction counts (callgrind) and same-run timings (docs/paths.md, "Fast path: cost").
// Usage: alhazen_bench_fast_kernel MODE COUNT FAMILY...
//   MODE fast:  solve_fast on each query, once (in run_fast, for callgrind --toggle-collect)
//        batch: solve_fast_batch(queries, 1), once (in run_batch)
//        time:  median ns/query of 15 alternated runs of each (one line: fast, batch)
//        dump:  per query, solve_fast's and solve_fast_batch's status, flags and N in hex,
//               to compare two builds (or the two paths) byte for byte
// Queries: make_case(family, 12345, i), i < COUNT, the families in the order given.
// Instructions per query: valgrind --tool=callgrind --toggle-collect='run_fast*'
// alhazen_bench_fast_kernel fast 2000 generic_mid, "Collected" / 2000.  (libhwy's start-up
// timer uses rdtscp, which valgrind 3.19 rejects: run it with a copy of libhwy.so.1 in which
// rdtscp, 0f 01 f9, is replaced by rdtsc; nop, 0f 31 90, first in LD_LIBRARY_PATH.  Valgrind
// reports no AVX-512, so the batch then runs Highway's AVX2 target.)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "datasets/families.hpp"

using namespace alhazen;

namespace {

volatile double sink;

__attribute__((noinline)) void run_fast(const std::vector<DoubleQuery>& qs) {
    double s = 0;
    for (const auto& q : qs) s += solve_fast(q).n[0];
    sink = s;
}

__attribute__((noinline)) void run_batch(const std::vector<DoubleQuery>& qs) {
    sink = solve_fast_batch(qs, 1).back().n[0];
}

double ns_per_query(void (*f)(const std::vector<DoubleQuery>&), const std::vector<DoubleQuery>& qs) {
    const auto t0 = std::chrono::steady_clock::now();
    f(qs);
    const auto t1 = std::chrono::steady_clock::now();
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(qs.size());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s fast|batch|time|dump COUNT FAMILY...\n", argv[0]);
        return 2;
    }
    const std::string mode = argv[1];
    const long count = std::atol(argv[2]);
    if (count < 1 || count > 1000000) {
        std::fprintf(stderr, "COUNT must be 1..1000000\n");
        return 2;
    }
    std::vector<DoubleQuery> qs;
    for (int a = 3; a < argc; ++a) {
        datasets::Family f{};
        bool found = false;
        for (auto g : datasets::all_families())
            if (std::string(datasets::family_name(g)) == argv[a]) {
                f = g;
                found = true;
            }
        if (!found) {
            std::fprintf(stderr, "unknown family %s\n", argv[a]);
            return 2;
        }
        for (long i = 0; i < count; ++i) qs.push_back(datasets::make_case(f, 12345, static_cast<std::uint64_t>(i)));
    }
    if (mode == "fast") {
        run_fast(qs);
    } else if (mode == "batch") {
        run_batch(qs);
    } else if (mode == "time") {
        std::vector<double> tf, tb;
        for (int r = 0; r < 15; ++r) {
            tf.push_back(ns_per_query(run_fast, qs));
            tb.push_back(ns_per_query(run_batch, qs));
        }
        std::sort(tf.begin(), tf.end());
        std::sort(tb.begin(), tb.end());
        std::printf("fast %.1f batch %.1f\n", tf[7], tb[7]);
    } else if (mode == "dump") {
        const std::vector<FastResult> b = solve_fast_batch(qs, 1);
        for (std::size_t i = 0; i < qs.size(); ++i) {
            const FastResult r = solve_fast(qs[i]);
            std::printf("%d %u %a %a %a | %d %u %a %a %a\n", static_cast<int>(r.classification.status),
                        static_cast<unsigned>(r.classification.flags.bits), r.n[0], r.n[1], r.n[2],
                        static_cast<int>(b[i].classification.status), static_cast<unsigned>(b[i].classification.flags.bits),
                        b[i].n[0], b[i].n[1], b[i].n[2]);
        }
    } else {
        std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
        return 2;
    }
    return 0;
}
