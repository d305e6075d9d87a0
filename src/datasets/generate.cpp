// Certified dataset generation (generate.hpp; docs/datasets.md, "generate").
//
// Pipeline: the shard's records are cut into batches of batch_records; the
// batch is cut into chunks of at most 256 records (fewer when the batch is
// small, so that a batch of k >= T records keeps T threads busy) that the
// program's worker pool (core/parallel.hpp) hands out dynamically.  A worker
// solves its chunk's queries (record G is a pure function of (seed, family,
// G mod count), so workers share nothing but the pool's counter) and formats
// them into the chunk's own text buffer.  A helper thread of the pool writes
// batch b (chunks in order) and folds its bytes into the XXH3-64 checksum
// (checksum.hpp: a streaming hash of the bytes in output order)
// while the workers compute batch b+1; at most two batches of text exist at
// any time, so memory does not grow with the record count.  The output
// bytes depend only on the options, never on the thread count, the chunk
// size or a thread that could not start (fewer workers, docs/threads.md).
// Each worker's counters live on cache lines of their own.
// Degenerate cases: an empty family list means all families; count 0 or a
// shard beyond the records yields an empty part; a solver exception becomes an
// error record naming the reason ("memory exhausted" for std::bad_alloc); a
// write error stops the run (write_failed).
#include "datasets/generate.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "core/parallel.hpp"
#include "datasets/checksum.hpp"
#include "datasets/dataset_record.hpp"
#include "datasets/fast_format.hpp"

namespace alhazen::datasets {

namespace {

constexpr std::size_t max_chunk_records = 256;

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

// CPU time of the calling thread (not wall time: on a shared machine the
// workers are descheduled, and the split solve/format is about work done).
double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One family's counters of one worker, alone on its cache line(s): the
// counters are written on every record, and counters of two workers on one
// line would bounce it between the cores.
struct alignas(64) PaddedCounts {
    FamilyCounts c;
};

struct alignas(64) WorkerTotals {
    CertifiedStats stats;
    std::vector<PaddedCounts> counts;  // indexed like the chosen families
    std::uint64_t errors = 0;
    double solve_s = 0, format_s = 0;
};

struct Batch {
    std::uint64_t first = 0, end = 0;
    std::vector<std::string> chunks;
};

class Producer {
public:
    Producer(const GenerateOptions& opt, const std::vector<Family>& fams) : opt_(opt), fams_(fams) {}

    // Fills b.chunks for the records [b.first, b.end) on `threads` workers.
    void compute(Batch& b, unsigned threads, std::vector<WorkerTotals>& totals) {
        const std::size_t n = static_cast<std::size_t>(b.end - b.first);
        const std::size_t per = std::max<std::size_t>(
            1, std::min<std::size_t>(max_chunk_records, n / (8 * static_cast<std::size_t>(threads))));
        const std::size_t nchunks = (n + per - 1) / per;
        b.chunks.assign(nchunks, std::string());
        parallel::parallel_for(nchunks, threads, [&](std::size_t c, unsigned w) {
            WorkerTotals& t = totals[w];
            std::uint64_t g0 = b.first + c * per;
            std::uint64_t g1 = std::min<std::uint64_t>(b.end, g0 + per);
            double t0 = thread_cpu_seconds();
            std::size_t m = static_cast<std::size_t>(g1 - g0);
            std::vector<DoubleQuery> queries(m);
            std::vector<Result> results(m);
            std::vector<std::string> errors(m);
            std::vector<Point> axes;  // the ellipsoid families' semi-axes (empty for spheres)
            for (std::size_t k = 0; k < m; ++k) {
                std::uint64_t g = g0 + k;
                const Family fam = fams_[static_cast<std::size_t>(g / opt_.count)];
                try {
                    if (is_ellipsoid_family(fam)) {
                        Case ec = make_case_with_intent(fam, opt_.seed, g % opt_.count);
                        queries[k] = ec.query;
                        if (axes.empty()) axes.resize(m);
                        axes[k] = ec.axes;
                        results[k] = solve_ellipsoid(to_ellipsoid_query(ec.query, ec.axes), opt_.path, opt_.solve, &t.stats);
                        continue;
                    }
                    queries[k] = make_case(fam, opt_.seed, g % opt_.count);
                    results[k] = solve(to_query(queries[k]), opt_.path, opt_.solve, &t.stats);
                } catch (...) {
                    errors[k] = std::string("record ") + std::to_string(g) + ": solver failed: " +
                                parallel::failure_reason();
                }
            }
            double t1 = thread_cpu_seconds();
            std::string text;  // the worker's own buffer, moved into the chunk's slot at the end
            for (std::size_t k = 0; k < m; ++k) {
                std::uint64_t g = g0 + k;
                std::size_t fi = static_cast<std::size_t>(g / opt_.count);
                RecordKey key{g, fams_[fi], g % opt_.count};
                FamilyCounts& fc = t.counts[fi].c;
                const Point* ax = is_ellipsoid_family(key.family) ? &axes[k] : nullptr;
                if (!errors[k].empty()) {
                    ++fc.errors;
                    ++t.errors;
                    if (opt_.format == DataFormat::csv)
                        append_error_record_csv(text, key, queries[k], errors[k]);
                    else
                        append_error_record_jsonl(text, key, queries[k], errors[k], ax);
                    continue;
                }
                switch (results[k].classification.status) {
                    case Status::reflects: ++fc.reflects; break;
                    case Status::shadowed: ++fc.shadowed; break;
                    case Status::invalid: ++fc.invalid; break;
                }
                if (ax)
                    append_record_jsonl(text, key, queries[k], results[k], ax);  // schema 2 (JSONL only)
                else if (opt_.format == DataFormat::csv)
                    append_record_csv_fast(text, key, queries[k], results[k]);
                else
                    append_record_jsonl_fast(text, key, queries[k], results[k]);
            }
            b.chunks[c] = std::move(text);
            double t2 = thread_cpu_seconds();
            t.solve_s += t1 - t0;
            t.format_s += t2 - t1;
        });
    }

private:
    const GenerateOptions& opt_;
    const std::vector<Family>& fams_;
};

}  // namespace

const char* to_string(DataFormat f) noexcept { return f == DataFormat::csv ? "csv" : "jsonl"; }

void shard_range(std::uint64_t total, std::uint64_t k, std::uint64_t n, std::uint64_t& first, std::uint64_t& end) {
    __extension__ typedef unsigned __int128 u128;
    first = static_cast<std::uint64_t>(static_cast<u128>(total) * (k - 1) / n);
    end = static_cast<std::uint64_t>(static_cast<u128>(total) * k / n);
}

GenerateSummary generate(const GenerateOptions& opt_in, std::FILE* out, const ProgressFn& progress) {
    GenerateOptions opt = opt_in;
    if (opt.families.empty()) opt.families = all_families();
    if (opt.shard_n == 0 || opt.shard_k == 0 || opt.shard_k > opt.shard_n)
        throw std::invalid_argument("shard must be K/N with 1 <= K <= N");
    if (opt.count > (UINT64_MAX / 64)) throw std::invalid_argument("count too large");
    if (opt.path == Path::fast) throw std::invalid_argument("datasets hold certified answers: path must be certified or exact");
    if (opt.batch_records == 0) opt.batch_records = 8192;
    if (opt.format == DataFormat::csv)
        for (Family f : opt.families)
            if (is_ellipsoid_family(f))
                throw std::invalid_argument(std::string("family ") + family_name(f) +
                                            ": the ellipsoid families are written in JSONL only (schema 2)");

    GenerateSummary s;
    auto start = Clock::now();
    s.total_records = opt.count * opt.families.size();
    shard_range(s.total_records, opt.shard_k, opt.shard_n, s.first, s.end);
    // Workers per batch (a batch has at most batch_records records); the totals are per worker.
    const unsigned threads =
        parallel::resolve_threads(opt.threads, static_cast<std::size_t>(std::min<std::uint64_t>(opt.batch_records, s.end - s.first)));
    for (std::size_t i = 0; i < opt.families.size(); ++i) {
        FamilyCounts fc;
        fc.family = opt.families[i];
        std::uint64_t f0 = std::max<std::uint64_t>(s.first, i * opt.count);
        std::uint64_t f1 = std::min<std::uint64_t>(s.end, (i + 1) * opt.count);
        fc.first_index = f0;
        fc.records = f1 > f0 ? f1 - f0 : 0;
        s.families.push_back(fc);
    }
    std::vector<WorkerTotals> totals(threads);
    for (auto& t : totals) {
        t.counts.resize(s.families.size());
        for (std::size_t i = 0; i < s.families.size(); ++i) t.counts[i].c.family = s.families[i].family;
    }

    Xxh3Stream h;
    auto write = [&](const std::string& text) {
        if (s.write_failed || text.empty()) return;
        if (std::fwrite(text.data(), 1, text.size(), out) != text.size()) {
            s.write_failed = true;
            return;
        }
        h.update(text.data(), text.size());
        s.bytes += text.size();
    };
    if (opt.format == DataFormat::csv && opt.shard_k == 1) {
        std::string header;
        append_csv_header(header);
        write(header);
    }

    Producer producer(opt, opt.families);
    Batch batches[2];
    std::uint64_t done = 0;
    const std::uint64_t part = s.end - s.first;
    std::uint64_t pos = s.first;
    int cur = 0;
    bool have_prev = false;
    auto flush = [&](Batch& b) {
        for (const auto& c : b.chunks) write(c);
        done += b.end - b.first;
        if (progress) progress(done, part);
    };
    while (pos < s.end && !s.write_failed) {
        Batch& b = batches[cur];
        b.first = pos;
        b.end = std::min<std::uint64_t>(s.end, pos + opt.batch_records);
        pos = b.end;
        if (have_prev) {
            // Write the previous batch while this one is computed.
            Batch& prev = batches[1 - cur];
            parallel::run_beside([&] { flush(prev); }, [&] { producer.compute(b, threads, totals); });
        } else {
            producer.compute(b, threads, totals);
        }
        have_prev = true;
        cur = 1 - cur;
    }
    if (have_prev && !s.write_failed) flush(batches[1 - cur]);

    for (const auto& t : totals) {
        s.stats.add(t.stats);
        s.errors += t.errors;
        s.solve_seconds += t.solve_s;
        s.format_seconds += t.format_s;
        for (std::size_t i = 0; i < s.families.size(); ++i) {
            s.families[i].reflects += t.counts[i].c.reflects;
            s.families[i].shadowed += t.counts[i].c.shadowed;
            s.families[i].invalid += t.counts[i].c.invalid;
            s.families[i].errors += t.counts[i].c.errors;
        }
    }
    s.checksum = h.digest();
    s.seconds = seconds_between(start, Clock::now());
    return s;
}

}  // namespace alhazen::datasets
