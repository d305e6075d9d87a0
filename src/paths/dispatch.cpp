// Path selection and batches (docs/paths.md, "Batches"; docs/threads.md).
//
// A batch runs on the program's worker pool (core/parallel.hpp): small
// chunks of records are claimed by the workers from an atomic counter, so N
// threads work when there are at least N records; each result is written to
// its own slot, so the output is the same, in input order, for any thread
// count.  Each worker keeps its own CertifiedStats (on its own cache line)
// and the sums are added at the end: no shared mutable state but the chunk
// counter.  Degenerate cases: an empty batch returns an empty vector; a
// record whose solve throws (std::bad_alloc, a resource limit, the fast path
// given a non-binary64 input) gets a Result with a non-empty `error` and the
// other records are unaffected; `bits` out of range throws before any work.
#include <optional>
#include <stdexcept>
#include <string>

#include "alhazen/alhazen.hpp"
#include "core/parallel.hpp"
#include "paths/paths_internal.hpp"

namespace alhazen {

namespace {

void check_options(const SolveOptions& opt) {
    if (opt.bits < 1 || opt.bits > max_bits)
        throw std::invalid_argument("bits must be between 1 and " + std::to_string(max_bits) + ", got " +
                                    std::to_string(opt.bits));
}

}  // namespace

Result solve(const Query& q, Path path, const SolveOptions& opt, CertifiedStats* stats) {
    switch (path) {
        case Path::exact:
            return solve_exact(q, opt);
        case Path::certified:
            return solve_certified(q, opt, stats);
        case Path::fast: {
            const std::optional<DoubleQuery> d = to_double_query(q);
            if (!d)
                throw std::invalid_argument(std::string("the fast path takes binary64 inputs only: input ") +
                                            non_double_field(q) + " is not a binary64 value");
            FastResult f = solve_fast(*d);
            Result r;
            r.classification = f.classification;
            r.n = f.n;
            return r;
        }
    }
    throw std::invalid_argument("unknown path");
}

void solve_batch_into(const std::vector<Query>& queries, std::vector<Result>& out, Path path,
                      const SolveOptions& opt, unsigned threads, CertifiedStats* stats) {
    check_options(opt);  // the documented exception, before any worker starts
    // Slots kept from an earlier call are overwritten whole (solve_certified_into
    // resets what its answer does not write; the other paths assign a fresh
    // Result), so a reused vector gives the same values as a fresh one.
    out.resize(queries.size());
    unsigned t = parallel::resolve_threads(threads, queries.size());
    // One cache line per worker: the counters are written on every query,
    // and adjacent counters would bounce a shared line between the cores.
    struct alignas(64) WorkerStats {
        CertifiedStats s;
    };
    std::vector<WorkerStats> per_worker(t);
    parallel::parallel_for(queries.size(), t, [&](std::size_t i, unsigned w) {
        try {
            if (path == Path::certified)
                paths::solve_certified_into(queries[i], opt, &per_worker[w].s, true, out[i]);  // in place
            else
                out[i] = solve(queries[i], path, opt, &per_worker[w].s);
        } catch (...) {
            // This record's outcome only (types.hpp, Result::error).  Should even the
            // reason's text not fit in memory, a short one (no allocation) is kept.
            out[i] = Result{};
            try {
                out[i].error = parallel::failure_reason();
            } catch (...) {
                out[i].error = "out of memory";
            }
        }
    });
    if (stats)
        for (const auto& w : per_worker) stats->add(w.s);
}

std::vector<Result> solve_batch(const std::vector<Query>& queries, Path path, const SolveOptions& opt,
                                unsigned threads, CertifiedStats* stats) {
    check_options(opt);  // before the output vector is built
    std::vector<Result> out;
    solve_batch_into(queries, out, path, opt, threads, stats);
    return out;
}

void solve_fast_batch_into(const std::vector<DoubleQuery>& queries, std::vector<FastResult>& out, unsigned threads) {
    // Blocks of fast_block_size queries through solve_fast_soa (the SIMD path, fast_soa.cpp); a
    // block's exception is its first failing query's, so the smallest failing index's is rethrown.
    // Every slot is written by its block (FastResult has no state an earlier call could leave).
    out.resize(queries.size());
    const std::size_t bs = paths::fast_block_size, blocks = (queries.size() + bs - 1) / bs;
    parallel::parallel_for(blocks, parallel::resolve_threads(threads, blocks), [&](std::size_t b, unsigned) {
        const std::size_t i = b * bs, m = queries.size() - i < bs ? queries.size() - i : bs;
        paths::solve_fast_block(queries.data() + i, m, out.data() + i);
    });
}

std::vector<FastResult> solve_fast_batch(const std::vector<DoubleQuery>& queries, unsigned threads) {
    std::vector<FastResult> out;
    solve_fast_batch_into(queries, out, threads);
    return out;
}

}  // namespace alhazen
