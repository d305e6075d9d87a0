// alhazen_bench_degenerate — ns/query of solve_certified (default options,
// as `alhazen bench` times it) and solve_fast on the dataset families, in
// process, for profiles: `valgrind --tool=callgrind` runs it (the CLI stops
// there at Highway's start-up probe), and --reps 1 keeps the profile short.
// Prints per family: median ns/query of certified and fast over the reps,
// their ratio, and the certified fallbacks / continuations / expansion
// classifications of the first rep.
// Usage: alhazen_bench_degenerate [--count N] [--reps R] [--seed S]
//        [--path certified|fast|both] [FAMILY,...]
// (default: 2000 queries, 3 reps, seed 1, both paths, the degenerate families
// parallel, antiparallel, on_sphere, shadow_boundary, pole, repeated_root).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "datasets/families.hpp"

using namespace alhazen;

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

template <class Fn>
double time_ns(std::size_t n, Fn fn) {
    const auto t0 = Clock::now();
    fn();
    const auto t1 = Clock::now();
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n ? n : 1);
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t count = 2000, reps = 3;
    std::uint64_t seed = 1;
    std::string path = "both", list = "parallel,antiparallel,on_sphere,shadow_boundary,pole,repeated_root";
    for (int i = 1; i < argc; ++i) {
        const bool more = i + 1 < argc;
        if (!std::strcmp(argv[i], "--count") && more) count = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--reps") && more) reps = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--seed") && more) seed = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--path") && more) path = argv[++i];
        else if (argv[i][0] != '-') list = argv[i];
        else {
            std::fprintf(stderr, "usage: %s [--count N] [--reps R] [--seed S] [--path certified|fast|both] [FAMILIES]\n",
                         argv[0]);
            return 2;
        }
    }
    std::vector<datasets::Family> fams;
    std::string err;
    if (!datasets::parse_family_list(list, fams, err) || count == 0 || reps == 0 ||
        (path != "both" && path != "certified" && path != "fast")) {
        std::fprintf(stderr, "%s: bad arguments %s\n", argv[0], err.c_str());
        return 2;
    }
    const bool cert = path != "fast", fast = path != "certified";
    std::printf("%-21s %10s %10s %8s %9s %9s %9s\n", "family", "cert_ns", "fast_ns", "cert/fs", "fallback", "continued",
                "expansion");
    for (datasets::Family f : fams) {
        std::vector<DoubleQuery> dq;
        std::vector<Query> qs;
        for (std::size_t i = 0; i < count; ++i) {
            dq.push_back(datasets::make_case(f, seed, i));
            qs.push_back(to_query(dq.back()));
        }
        std::vector<double> tc, tf;
        CertifiedStats st0;
        volatile double sink = 0;
        for (std::size_t r = 0; r < reps; ++r) {
            if (cert) {
                CertifiedStats st;
                tc.push_back(time_ns(qs.size(), [&] {
                    for (const Query& q : qs) sink = sink + solve_certified(q, SolveOptions{}, &st).n[0];
                }));
                if (r == 0) st0 = st;
            }
            if (fast)
                tf.push_back(time_ns(dq.size(), [&] {
                    for (const DoubleQuery& q : dq) sink = sink + solve_fast(q).n[0];
                }));
        }
        const double c = median(tc), fs = median(tf);
        std::printf("%-21s %10.1f %10.1f %8.2f %9llu %9llu %9llu\n", datasets::family_name(f), c, fs,
                    cert && fast ? c / fs : 0.0, static_cast<unsigned long long>(st0.solve_fallbacks),
                    static_cast<unsigned long long>(st0.continued),
                    static_cast<unsigned long long>(st0.expansion_classified));
    }
    return 0;
}
