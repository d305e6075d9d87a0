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
// workload repeated to about 50 ms per single-thread batch), the certified
// fallbacks per reason, and the targets of docs/paths.md "Benchmark" with the
// figure measured in this run and met / MISSED.  --format json prints one
// object per family per line instead (keys documented there).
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
#include "cli/bench_e2e.hpp"
#include "cli/command.hpp"
#include "core/number_text.hpp"
#include "core/parallel.hpp"
#include "datasets/families.hpp"
#include "paths/paths_internal.hpp"
#include "paths/simd_fast.hpp"

namespace alhazen::cli {

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return n < 0 ? std::string() : std::string(buf, std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf - 1));
}

namespace {

constexpr std::uint64_t max_count = 100000;  // queries per family: bounds the workload's memory
constexpr std::uint64_t max_reps = 1000;

const char* const bench_text =
    "Usage: alhazen bench [OPTIONS]\n"
    "       alhazen bench --end-to-end [FILE] [OPTIONS]   (see 'alhazen bench --end-to-end --help')\n"
    "\n"
    "Measures the seed's method (double, Ferrari), fast, certified and exact on a\n"
    "fixed seeded workload per dataset family and prints one table.  --end-to-end\n"
    "measures the whole program instead (solve run as a child process).\n";

const char* const bench_epilog = "Exit status: 0 measured and written; 1 a write error; 2 usage error.\n";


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

bool is_generic_family(datasets::Family f) {
    const std::string n = datasets::family_name(f);
    return n.rfind("generic_", 0) == 0 || n.rfind("gnss_", 0) == 0;
}

// The exactly degenerate families of the targets (docs/paths.md, "Benchmark").
bool is_degenerate_family(datasets::Family f) {
    using F = datasets::Family;
    return f == F::parallel || f == F::antiparallel || f == F::on_sphere || f == F::shadow_boundary || f == F::pole ||
           f == F::repeated_root;
}

// One family's figures (ns/query single thread; speedups = 1-thread time / T-thread time).
struct Row {
    datasets::Family family{};
    double seed_ns = 0, fast_ns = 0, fast_batch_ns = 0, cert_ns = 0, exact_ns = 0;
    double fallback = 0, fast_xT = 0, cert_xT = 0;
    CertifiedStats stats;
    std::string fast_ulp, seed_ulp;
    long fast_mis = 0, seed_mis = 0;
    std::string missed;  // letters of the per-family targets missed
};

std::string reasons_text(const CertifiedStats& st) {
    std::string t;
    for (int r = 0; r < fallback_reason_count; ++r)
        if (st.fallback_by_reason[r])
            t += format("%s%s %llu", t.empty() ? "" : ", ", to_string(static_cast<FallbackReason>(r)),
                        static_cast<unsigned long long>(st.fallback_by_reason[r]));
    return t.empty() ? "-" : t;
}

std::string json_row(const Row& r) {
    std::string reasons;
    for (int k = 0; k < fallback_reason_count; ++k)
        reasons += format("%s\"%s\": %llu", k ? ", " : "", to_string(static_cast<FallbackReason>(k)),
                          static_cast<unsigned long long>(r.stats.fallback_by_reason[k]));
    return format("{\"family\": \"%s\", \"seed_ns\": %.1f, \"fast_ns\": %.1f, \"fast_batch_ns\": %.1f, "
                  "\"certified_ns\": %.1f, \"exact_ns\": %.0f, \"fallback_rate\": %.3e, "
                  "\"fast_speedup_2t\": %.3f, \"certified_speedup_2t\": %.3f, \"fast_over_seed\": %.3f, "
                  "\"fast_batch_over_seed\": %.3f, \"certified_over_fast\": %.3f, \"queries\": %llu, "
                  "\"classify_fallbacks\": %llu, \"expansion_classified\": %llu, \"continued\": %llu, \"fallback_by_reason\": {%s}, "
                  "\"fast_ulp_med_p99_max\": \"%s\", \"fast_misclassified\": %ld, \"seed_ulp_med_p99_max\": \"%s\", "
                  "\"seed_misclassified\": %ld, \"targets_missed\": \"%s\"}\n",
                  datasets::family_name(r.family), r.seed_ns, r.fast_ns, r.fast_batch_ns, r.cert_ns, r.exact_ns,
                  r.fallback, r.fast_xT, r.cert_xT, r.fast_ns / r.seed_ns, r.fast_batch_ns / r.seed_ns,
                  r.cert_ns / r.fast_ns, static_cast<unsigned long long>(r.stats.queries),
                  static_cast<unsigned long long>(r.stats.classify_fallbacks),
                  static_cast<unsigned long long>(r.stats.expansion_classified),
                  static_cast<unsigned long long>(r.stats.continued), reasons.c_str(), r.fast_ulp.c_str(),
                  r.fast_mis, r.seed_ulp.c_str(), r.seed_mis, r.missed.c_str());
}

enum class BenchFormat { text, json };

int run(int argc, char** argv) {
    for (int i = 1; i < argc && std::strcmp(argv[i], "--") != 0; ++i)
        if (std::strcmp(argv[i], "--end-to-end") == 0) return run_bench_end_to_end(argc, argv);
    std::uint64_t count = 4000, exact_count = 100, reps = 5, seed = 1;
    unsigned threads = 0;
    std::string fam_list = "all", output = "-";
    BenchFormat fmt = BenchFormat::text;
    App app("bench", bench_text);
    app.number("--count", "N", count, 1, max_count, "queries per family, 1..100000 (default 4000)");
    app.number("--exact-count", "N", exact_count, 1, max_count,
               "queries per family for exact and the error figures (default 100)");
    app.number("--seed", "S", seed, 0, UINT64_MAX, "workload seed, decimal or 0x hex (default 1)", Radix::hex_too);
    app.add_threads(threads);
    app.number("--reps", "R", reps, 1, max_reps, "repetitions, 1..1000; medians are reported (default 5)");
    app.text("--families", "LIST", fam_list, "comma-separated families or groups (default all)");
    app.choice("--format", "F", fmt, {{"text", BenchFormat::text}, {"json", BenchFormat::json}},
               "text (default: the table and the targets) or json (one object per family per line)");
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
    const bool text = fmt == BenchFormat::text;
    auto emit = [&](const std::string& t) { write_ok = write_ok && out.write(t); };
    if (text) {
        emit(format("alhazen bench: %llu queries/family (exact and errors: %llu), seed %llu, medians of %llu runs, "
                    "batch threads %u\n",
                    static_cast<unsigned long long>(count),
                    static_cast<unsigned long long>(std::min(exact_count, count)),
                    static_cast<unsigned long long>(seed), static_cast<unsigned long long>(reps), batch_threads));
        emit(format("ns/query single thread (batch: solve_fast_batch on 1 thread, per query, SIMD target %s); "
                    "ratios are time "
                    "ratios of the same run;\nfallback = certified answers that needed the exact path; ulp = "
                    "med/p99/max over coordinates; mis = misclassified\n(fast: status or flags; seed: pair found vs "
                    "reflects); xT = batch speedup with %u threads; miss = per-family targets missed\n(F fast/seed > "
                    "0.6, B batch/seed > 0.15, C cert/fast > 2, D fast > 1 us, E cert > 2 us, X fallback > 1e-3,\nT "
                    "a speedup < 1.85 with 2+ threads)\n\n",
                    paths::simd_target_name(), batch_threads));
        emit(format("%-21s %8s %8s %8s %8s %9s %7s %7s %7s %8s %9s %13s %4s %13s %4s %6s %6s %s\n", "family", "seed",
                    "fast", "batch", "cert", "exact", "fast/sd", "bat/sd", "cert/fs", "exact/ct", "fallback",
                    "fast ulp", "mis", "seed ulp", "mis", "fastxT", "certxT", "miss"));
    }
    std::vector<Row> rows;
    for (datasets::Family f : fams) {
        if (!write_ok) break;
        std::vector<DoubleQuery> dq;
        std::vector<Query> qs;
        for (std::uint64_t i = 0; i < count; ++i) {
            dq.push_back(datasets::make_case(f, seed, i));
            qs.push_back(to_query(dq.back()));
        }
        const std::size_t n = dq.size();
        std::vector<double> t_seed, t_fast, t_fastb, t_cert, t_fb1, t_fbT, t_cb1, t_cbT;
        volatile double sink = 0;
        Row row;
        row.family = f;
        std::vector<FastResult> fb1(n);  // reused by every rep (solve_fast_batch_into)
        for (std::uint64_t r = 0; r < reps; ++r) {
            t_seed.push_back(time_ns(n, [&] {
                for (const auto& q : dq) sink = sink + paths::solve_seed(q).n[0];
            }));
            t_fast.push_back(time_ns(n, [&] {
                for (const auto& q : dq) sink = sink + solve_fast(q).n[0];
            }));
            t_fastb.push_back(time_ns(n, [&] { solve_fast_batch_into(dq, fb1, 1); sink = sink + fb1.back().n[0]; }));
            CertifiedStats st;
            t_cert.push_back(time_ns(n, [&] {
                for (const auto& q : qs) sink = sink + solve_certified(q, SolveOptions{}, &st).n[0];
            }));
            if (r == 0) row.stats = st;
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
        // The output vectors are built before the timing and reused by every
        // call (solve_*_into): what is timed is the solving, not the first
        // touch of fresh output memory, whose page faults (~5 us per 4 KiB
        // page on the development VM) would otherwise be most of a cheap
        // family's batch time, and serial (docs/paths.md, "Benchmark").
        std::vector<FastResult> fout(dqb.size());
        std::vector<Result> cres(qsb.size());
        for (std::uint64_t r = 0; r < reps; ++r) {
            t_fb1.push_back(time_ns(dqb.size(), [&] { solve_fast_batch_into(dqb, fout, 1); sink = sink + fout.back().n[0]; }));
            t_fbT.push_back(time_ns(dqb.size(), [&] { solve_fast_batch_into(dqb, fout, batch_threads); sink = sink + fout.back().n[0]; }));
            t_cb1.push_back(time_ns(qsb.size(), [&] { solve_batch_into(qsb, cres, Path::certified, {}, 1); sink = sink + cres.back().n[0]; }));
            t_cbT.push_back(time_ns(qsb.size(), [&] { solve_batch_into(qsb, cres, Path::certified, {}, batch_threads); sink = sink + cres.back().n[0]; }));
        }
        // Exact on the sample, and the error figures against it.
        const std::size_t ne = static_cast<std::size_t>(std::min(exact_count, count));
        std::vector<Result> ex(ne);
        SolveOptions noenc;
        noenc.want_enclosure = false;
        row.exact_ns = time_ns(ne, [&] {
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
        row.seed_ns = median(t_seed);
        row.fast_ns = median(t_fast);
        row.fast_batch_ns = median(t_fastb);
        row.cert_ns = median(t_cert);
        const CertifiedStats& stats = row.stats;
        row.fallback = stats.queries ? static_cast<double>(stats.solve_fallbacks + stats.non_double_inputs) /
                                           static_cast<double>(stats.queries)
                                     : 0.0;
        row.fast_xT = median(t_fb1) / median(t_fbT);
        row.cert_xT = median(t_cb1) / median(t_cbT);
        row.fast_ulp = ef.summary();
        row.seed_ulp = es.summary();
        row.fast_mis = ef.mis;
        row.seed_mis = es.mis;
        if (is_generic_family(f)) {
            if (row.fast_ns > 0.6 * row.seed_ns) row.missed += 'F';
            if (row.fast_batch_ns > 0.15 * row.seed_ns) row.missed += 'B';
            if (row.cert_ns > 2.0 * row.fast_ns) row.missed += 'C';
        }
        if (is_degenerate_family(f)) {
            if (row.fast_ns > 1000.0) row.missed += 'D';
            if (row.cert_ns > 2000.0) row.missed += 'E';
        }
        if ((f == datasets::Family::extreme_large || f == datasets::Family::extreme_offset) && row.fallback > 1e-3)
            row.missed += 'X';
        if (batch_threads >= 2 && (row.fast_xT < 1.85 || row.cert_xT < 1.85)) row.missed += 'T';
        if (text)
            emit(format("%-21s %8.1f %8.1f %8.1f %8.1f %9.0f %7.2f %7.3f %7.2f %8.0f %9.2e %13s %4ld %13s %4ld %6.2f "
                        "%6.2f %s\n",
                        datasets::family_name(f), row.seed_ns, row.fast_ns, row.fast_batch_ns, row.cert_ns,
                        row.exact_ns, row.fast_ns / row.seed_ns, row.fast_batch_ns / row.seed_ns,
                        row.cert_ns / row.fast_ns, row.exact_ns / row.cert_ns, row.fallback, row.fast_ulp.c_str(),
                        row.fast_mis, row.seed_ulp.c_str(), row.seed_mis, row.fast_xT, row.cert_xT,
                        row.missed.empty() ? "-" : row.missed.c_str()));
        else
            emit(json_row(row));
        rows.push_back(row);
    }
    if (text && write_ok && !rows.empty()) {
        emit("\ncertified fallbacks by reason (the step that failed; docs/paths.md, \"Certified path\"):\n");
        for (const Row& r : rows)
            if (r.stats.solve_fallbacks || r.stats.classify_fallbacks || r.stats.expansion_classified || r.stats.continued)
                emit(format("  %-21s solve: %s; continued in MPFR: %llu; classify: GMP %llu, expansions %llu\n",
                            datasets::family_name(r.family), reasons_text(r.stats).c_str(),
                            static_cast<unsigned long long>(r.stats.continued),
                            static_cast<unsigned long long>(r.stats.classify_fallbacks),
                            static_cast<unsigned long long>(r.stats.expansion_classified)));
        // The table-wide targets (the issue's rows), each with the measured figure.
        std::vector<double> gen_cert, gen_exact;
        double worst_cert = 0;
        const char* worst = "-";
        for (const Row& r : rows) {
            const std::string nm = datasets::family_name(r.family);
            if (nm.rfind("generic_", 0) == 0) {
                gen_cert.push_back(r.cert_ns);
                gen_exact.push_back(r.exact_ns);
            }
            if (r.family != datasets::Family::invalid && r.cert_ns > worst_cert) {
                worst_cert = r.cert_ns;
                worst = datasets::family_name(r.family);
            }
        }
        emit("\ntargets (this run):\n");
        auto verdict = [](bool met) { return met ? "met" : "MISSED"; };
        auto range_of = [&](auto pick, auto pred, double& lo, double& hi) {
            lo = HUGE_VAL;
            hi = -HUGE_VAL;
            for (const Row& r : rows)
                if (pred(r.family)) {
                    lo = std::min(lo, pick(r));
                    hi = std::max(hi, pick(r));
                }
            return lo <= hi;
        };
        double lo, hi;
        if (range_of([](const Row& r) { return r.fast_ns / r.seed_ns; }, is_generic_family, lo, hi))
            emit(format("  fast / seed, generic and gnss        %.2f-%.2f  (target <= 0.6)   %s\n", lo, hi, verdict(hi <= 0.6)));
        if (range_of([](const Row& r) { return r.fast_batch_ns / r.seed_ns; }, is_generic_family, lo, hi))
            emit(format("  fast batch / seed scalar             %.3f-%.3f (target <= 0.15)  %s\n", lo, hi, verdict(hi <= 0.15)));
        if (range_of([](const Row& r) { return r.cert_ns / r.fast_ns; }, is_generic_family, lo, hi))
            emit(format("  certified / fast, generic            %.2f-%.2f  (target <= 2)     %s\n", lo, hi, verdict(hi <= 2.0)));
        if (range_of([](const Row& r) { return r.fast_ns; }, is_degenerate_family, lo, hi))
            emit(format("  degenerate families, fast            %.0f-%.0f ns (target <= 1000) %s\n", lo, hi, verdict(hi <= 1000)));
        if (range_of([](const Row& r) { return r.cert_ns; }, is_degenerate_family, lo, hi))
            emit(format("  degenerate families, certified       %.0f-%.0f ns (target <= 2000) %s\n", lo, hi, verdict(hi <= 2000)));
        auto extreme = [](datasets::Family f) {
            return f == datasets::Family::extreme_large || f == datasets::Family::extreme_offset;
        };
        if (range_of([](const Row& r) { return r.fallback; }, extreme, lo, hi))
            emit(format("  fallback, extreme_large / _offset    %.2e-%.2e (target <= 1e-3) %s\n", lo, hi, verdict(hi <= 1e-3)));
        if (!gen_cert.empty()) {
            const double g = median(gen_cert), ratio = worst_cert / g;
            emit(format("  certified worst family / generic     %.1f (%s; target <= 20)  %s\n", ratio, worst, verdict(ratio <= 20)));
            emit(format("  exact, generic median                %.0f ns (target <= 25000)  %s\n", median(gen_exact),
                        verdict(median(gen_exact) <= 25000)));
        }
        // Always one line (the report has the same shape for any --threads).
        if (batch_threads < 2)
            emit("  batch speedup with 2 threads         not measured (--threads 1)\n");
        else if (range_of([](const Row& r) { return std::min(r.fast_xT, r.cert_xT); },
                          [](datasets::Family) { return true; }, lo, hi))
            emit(format("  %u-thread batch speedup (min of fast, certified) %.2f-%.2f (target >= 1.85) %s\n",
                        batch_threads, lo, hi, verdict(lo >= 1.85)));
    }
    if (!out.finish()) return exit_failure;
    return exit_ok;
}

const Registration reg{{"bench", "benchmark the seed's method, fast, certified and exact paths", &run}};

}  // namespace

}  // namespace alhazen::cli
