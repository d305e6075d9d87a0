// `alhazen bench`: one fixed, seeded workload per dataset family, every path
// measured in one run, medians over repeated runs, side by side
// (docs/paths.md, "Benchmark").
//
// Paths: the seed's method as written in double (Ferrari's quartic solver,
// selection x > 0, y > 0, no polish; src/paths/seed_method.cpp), fast,
// certified (default options: enclosures of 64 bits) and exact (on a smaller
// sample).  Figures per family: ns/query of each path (median of --reps runs;
// exact: one run on --exact-count queries), the ratios, certified's fallback
// rate, fast's and the seed's ulp error against exact (median, p99, max over
// the coordinates of the exact sample) and misclassified cases, and the
// throughput of fast and certified batches with 1 and --threads threads (the
// workload repeated to about 50 ms per single-thread batch).
// Degenerate cases: --count and --exact-count are capped at 100,000 (the
// workload is held in memory), --reps at 1000; --threads 0 (the default)
// means all cores, as on every command; a write error stops the table and
// gives exit 1.
#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "cli/app.hpp"
#include "cli/command.hpp"
#include "core/number_text.hpp"
#include "core/parallel.hpp"
#include "datasets/families.hpp"
#include "paths/paths_internal.hpp"

namespace alhazen::cli {

namespace {

constexpr std::uint64_t max_count = 100000;  // queries per family: bounds the workload's memory
constexpr std::uint64_t max_reps = 1000;

const char* const bench_text =
    "Usage: alhazen bench [OPTIONS]\n"
    "\n"
    "Measures the seed's method (double, Ferrari), fast, certified and exact on a\n"
    "fixed seeded workload per dataset family and prints one table.\n";

const char* const bench_epilog = "Exit status: 0 measured and written; 1 a write error; 2 usage error.\n";

// printf into a std::string.
__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return n < 0 ? std::string() : std::string(buf, std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf - 1));
}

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

struct Err {
    std::vector<long long> u;
    long mis = 0;
    std::string summary() {
        std::sort(u.begin(), u.end());
        if (u.empty()) return "-";
        auto at = [&](double q) { return u[static_cast<std::size_t>(q * static_cast<double>(u.size() - 1))]; };
        auto fmt = [](long long v) {
            char t[24];
            if (v >= 1000000) std::snprintf(t, sizeof t, "%.0e", static_cast<double>(v));
            else std::snprintf(t, sizeof t, "%lld", v);
            return std::string(t);
        };
        return fmt(at(0.5)) + "/" + fmt(at(0.99)) + "/" + fmt(u.back());
    }
};

int run(int argc, char** argv) {
    std::uint64_t count = 4000, exact_count = 100, reps = 5, seed = 1;
    unsigned threads = 0;
    std::string fam_list = "all", output = "-";
    App app("bench", bench_text);
    app.number("--count", "N", count, 1, max_count, "queries per family, 1..100000 (default 4000)");
    app.number("--exact-count", "N", exact_count, 1, max_count,
               "queries per family for exact and the error figures (default 100)");
    app.number("--seed", "S", seed, 0, UINT64_MAX, "workload seed, decimal or 0x hex (default 1)", Radix::hex_too);
    app.add_threads(threads);
    app.number("--reps", "R", reps, 1, max_reps, "repetitions, 1..1000; medians are reported (default 5)");
    app.text("--families", "LIST", fam_list, "comma-separated families or groups (default all)");
    app.add_output(output, "the table");
    app.set_epilog(bench_epilog);
    if (int rc = app.parse(argc, argv); rc >= 0) return rc;
    std::vector<datasets::Family> fams;
    std::string err;
    if (!datasets::parse_family_list(fam_list, fams, err)) return app.usage_error(err);
    // The batch figures use the resolved thread count (0 = all cores, capped).
    const unsigned batch_threads = parallel::resolve_threads(threads, std::size_t(-1));
    Output out(app);
    if (!out.open(output)) return exit_failure;
    bool write_ok = true;
    auto emit = [&](const std::string& text) { write_ok = write_ok && out.write(text); };
    emit(format("alhazen bench: %llu queries/family (exact and errors: %llu), seed %llu, medians of %llu runs, "
                "batch threads %u\n",
                static_cast<unsigned long long>(count), static_cast<unsigned long long>(std::min(exact_count, count)),
                static_cast<unsigned long long>(seed), static_cast<unsigned long long>(reps), batch_threads));
    emit(format("ns/query single thread; fast/seed and cert/fast are time ratios; exact/cert = speedup of certified;\n"
                "fallback = certified answers that needed the exact path; ulp = med/p99/max over coordinates;\n"
                "mis = misclassified (fast: status or flags; seed: pair found vs reflects); xT = batch speedup "
                "with %u threads\n\n",
                batch_threads));
    emit(format("%-21s %8s %8s %8s %9s %8s %8s %9s %9s %13s %4s %13s %4s %6s %6s\n", "family", "seed", "fast",
                "cert", "exact", "fast/sd", "cert/fs", "exact/ct", "fallback", "fast ulp", "mis", "seed ulp",
                "mis", "fastxT", "certxT"));
    for (datasets::Family f : fams) {
        if (!write_ok) break;
        std::vector<DoubleQuery> dq;
        std::vector<Query> qs;
        for (std::uint64_t i = 0; i < count; ++i) {
            dq.push_back(datasets::make_case(f, seed, i));
            qs.push_back(to_query(dq.back()));
        }
        const std::size_t n = dq.size();
        std::vector<double> t_seed, t_fast, t_cert, t_fb1, t_fbT, t_cb1, t_cbT;
        volatile double sink = 0;
        CertifiedStats stats;
        for (std::uint64_t r = 0; r < reps; ++r) {
            t_seed.push_back(time_ns(n, [&] {
                for (const auto& q : dq) sink = sink + paths::solve_seed(q).n[0];
            }));
            t_fast.push_back(time_ns(n, [&] {
                for (const auto& q : dq) sink = sink + solve_fast(q).n[0];
            }));
            CertifiedStats st;
            t_cert.push_back(time_ns(n, [&] {
                for (const auto& q : qs) sink = sink + solve_certified(q, SolveOptions{}, &st).n[0];
            }));
            if (r == 0) stats = st;
        }
        // Batches: the workload repeated until one single-thread batch takes about 50 ms
        // (thread start-up and scheduling noise amortised), at most 64 times.
        auto repeat_of = [&](double ns_per_query) {
            const double k = 5e7 / (ns_per_query * static_cast<double>(n));
            return static_cast<std::size_t>(k < 1 ? 1 : (k > 64 ? 64 : k));
        };
        std::vector<DoubleQuery> dqb;
        std::vector<Query> qsb;
        for (std::size_t k = 0, m = repeat_of(median(t_fast)); k < m; ++k) dqb.insert(dqb.end(), dq.begin(), dq.end());
        for (std::size_t k = 0, m = repeat_of(median(t_cert)); k < m; ++k) qsb.insert(qsb.end(), qs.begin(), qs.end());
        for (std::uint64_t r = 0; r < reps; ++r) {
            t_fb1.push_back(time_ns(dqb.size(), [&] { sink = sink + solve_fast_batch(dqb, 1).back().n[0]; }));
            t_fbT.push_back(time_ns(dqb.size(), [&] { sink = sink + solve_fast_batch(dqb, batch_threads).back().n[0]; }));
            t_cb1.push_back(time_ns(qsb.size(), [&] { sink = sink + solve_batch(qsb, Path::certified, {}, 1).back().n[0]; }));
            t_cbT.push_back(time_ns(qsb.size(), [&] { sink = sink + solve_batch(qsb, Path::certified, {}, batch_threads).back().n[0]; }));
        }
        // Exact on the sample, and the error figures against it.
        const std::size_t ne = static_cast<std::size_t>(std::min(exact_count, count));
        std::vector<Result> ex(ne);
        SolveOptions noenc;
        noenc.want_enclosure = false;
        const double t_exact = time_ns(ne, [&] {
            for (std::size_t i = 0; i < ne; ++i) ex[i] = solve_exact(qs[i], noenc);
        });
        Err ef, es;
        for (std::size_t i = 0; i < ne; ++i) {
            const FastResult fr = solve_fast(dq[i]);
            const paths::SeedResult sr = paths::solve_seed(dq[i]);
            const bool refl = ex[i].classification.status == Status::reflects;
            if (fr.classification.status != ex[i].classification.status ||
                fr.classification.flags.bits != ex[i].classification.flags.bits)
                ++ef.mis;
            if (sr.found != refl) ++es.mis;
            if (!refl) continue;
            for (int k = 0; k < 3; ++k) {
                ef.u.push_back(std::llabs(core::binary64_order(fr.n[k]) - core::binary64_order(ex[i].n[k])));
                if (sr.found) {
                    const double v = sr.n[k];
                    es.u.push_back(std::isfinite(v) ? std::llabs(core::binary64_order(v) - core::binary64_order(ex[i].n[k]))
                                                    : (1LL << 62));
                }
            }
        }
        const double ms = median(t_seed), mf = median(t_fast), mc = median(t_cert);
        const double fallback = stats.queries ? static_cast<double>(stats.solve_fallbacks + stats.non_double_inputs) /
                                                    static_cast<double>(stats.queries)
                                              : 0.0;
        emit(format("%-21s %8.1f %8.1f %8.1f %9.0f %8.2f %8.2f %9.0f %9.2e %13s %4ld %13s %4ld %6.2f %6.2f\n",
                    datasets::family_name(f), ms, mf, mc, t_exact, mf / ms, mc / mf, t_exact / mc, fallback,
                    ef.summary().c_str(), ef.mis, es.summary().c_str(), es.mis, median(t_fb1) / median(t_fbT),
                    median(t_cb1) / median(t_cbT)));
    }
    if (!out.finish()) return exit_failure;
    return exit_ok;
}

const Registration reg{{"bench", "benchmark the seed's method, fast, certified and exact paths", &run}};

}  // namespace

}  // namespace alhazen::cli
