// The hot path of `solve` and `classify` (docs/threads.md, "The record
// pipeline"): what a worker does per record — formats::parse_record_line,
// paths::solve_certified_into (certified; its Result reused) / alhazen::solve
// / classify, the buffer writers — makes no heap allocation
// in steady state (after one warm-up pass has grown the buffers), on the fast
// and the certified path, JSON Lines and CSV, hex-float input and decimal
// input read as binary64.  Allocations are counted by interposing malloc,
// calloc, realloc and free in this executable (every operator new, GMP and
// MPFR allocation goes through them); skipped under sanitizers, which
// interpose them themselves.  The buffer writers' bytes are also compared
// with the string-building writers (result_json, result_csv_row, ...), the
// definition of the format.
#define BOOST_TEST_MODULE formats_hot_path
#include <boost/test/unit_test.hpp>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "core/number_text.hpp"
#include "formats/csv_writer.hpp"
#include "formats/json_writer.hpp"
#include "formats/record_reader.hpp"
#include "paths/paths_internal.hpp"
#include "hardening/process.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ALHAZEN_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define ALHAZEN_COUNT_MALLOC 0
#endif
#endif
#ifndef ALHAZEN_COUNT_MALLOC
#define ALHAZEN_COUNT_MALLOC 1
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

#if ALHAZEN_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
    if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
    return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t k) {
    if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
    return __libc_calloc(n, k);
}
void* realloc(void* p, std::size_t n) {
    if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
    return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

using namespace alhazen;

namespace {

// 2,000 generic records: S and L uniform in [-6, 6]^3 outside |x| >= 1.5
// (a fixed xorshift generator), as hex floats or as shortest decimals.
std::vector<std::string> records(bool decimal) {
    std::uint64_t x = 0x9e3779b97f4a7c15ull;
    auto uniform = [&x] {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        return -6.0 + 12.0 * static_cast<double>(x >> 11) * 0x1p-53;
    };
    std::vector<std::string> out;
    while (out.size() < 2000) {
        double v[6];
        for (double& c : v) c = uniform();
        if (std::hypot(v[0], v[1], v[2]) < 1.5 || std::hypot(v[3], v[4], v[5]) < 1.5) continue;
        std::string line;
        for (int i = 0; i < 6; ++i) {
            if (i) line += i == 3 ? "  " : " ";
            line += decimal ? core::shortest_decimal(v[i]) : core::hex_double(v[i]);
        }
        out.push_back(line);
    }
    return out;
}

enum class Writer { json, csv };

// One pass over `lines` as a pipeline worker runs it: returns the output.
void pass(const std::vector<std::string>& lines, Path path, NumberMode mode, Writer w, bool classify_only,
          formats::Record& rec, Result& res, std::string& out, std::string* reference) {
    SolveOptions opt;
    opt.want_enclosure = path != Path::fast;
    out.clear();
    std::uint64_t n = 0;
    for (const std::string& l : lines) {
        bool header = false;
        if (!formats::parse_record_line(l, ++n, mode, false, rec, header)) continue;
        BOOST_REQUIRE(rec.ok);
        if (classify_only) {
            const Classification c = classify(rec.query);
            if (w == Writer::json)
                formats::append_classification_json(out, rec.line, c);
            else
                formats::append_classification_csv_row(out, rec.line, c);
            if (reference)
                *reference += (w == Writer::json ? formats::classification_json(rec.line, c)
                                                 : formats::classification_csv_row(rec.line, c)) + "\n";
        } else {
            if (path == Path::certified)
                paths::solve_certified_into(rec.query, opt, nullptr, true, res);  // what solve's worker calls
            else
                res = solve(rec.query, path, opt);
            if (w == Writer::json)
                formats::append_result_json(out, rec.line, res, opt.want_enclosure);
            else
                formats::append_result_csv_row(out, rec.line, res, opt.want_enclosure);
            if (reference)
                *reference += (w == Writer::json ? formats::result_json(rec.line, res, opt.want_enclosure)
                                                 : formats::result_csv_row(rec.line, res, opt.want_enclosure)) +
                              "\n";
        }
        out.push_back('\n');
    }
}

void check_no_allocation(Path path, NumberMode mode, Writer w, bool classify_only) {
    const auto lines = records(mode == NumberMode::binary64);
    formats::Record rec;
    Result res;
    std::string out, reference, again;
    pass(lines, path, mode, w, classify_only, rec, res, out, &reference);  // warm-up: buffers grow
    BOOST_TEST((out == reference), "the buffer writer differs from the string writer");
    again.reserve(out.size());
    allocations = 0;
    counting = true;
    pass(lines, path, mode, w, classify_only, rec, res, again, nullptr);
    counting = false;
    BOOST_TEST((again == out));
    BOOST_TEST(allocations.load() == 0, allocations.load() << " heap allocations in " << lines.size()
                                                           << " records (path " << static_cast<int>(path)
                                                           << ", writer " << static_cast<int>(w) << ")");
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_counter_counts) {
    if (!ALHAZEN_COUNT_MALLOC || alhazen_test::sanitized_build()) return;
    allocations = 0;
    counting = true;
    std::string* s = new std::string(100, 'x');  // one allocation for the object, one for its text
    counting = false;
    delete s;
    BOOST_TEST(allocations.load() == 2);
}

BOOST_AUTO_TEST_CASE(no_heap_allocation_per_record_in_steady_state) {
    if (!ALHAZEN_COUNT_MALLOC || alhazen_test::sanitized_build()) {
        BOOST_TEST_MESSAGE("skipped under a sanitizer (it interposes malloc itself)");
        return;
    }
    for (Writer w : {Writer::json, Writer::csv}) {
        check_no_allocation(Path::fast, NumberMode::exact, w, false);
        check_no_allocation(Path::certified, NumberMode::exact, w, false);
        check_no_allocation(Path::certified, NumberMode::binary64, w, false);
        check_no_allocation(Path::fast, NumberMode::binary64, w, false);
        // classify's body (alhazen::classify, the exact predicates in GMP)
        // still allocates: not checked here (docs/threads.md, "The record pipeline").
    }
}

BOOST_AUTO_TEST_CASE(binary_endpoint_texts) {
    // The dyadic_rational text equals the canonical rational, derived by hand.
    BOOST_TEST(core::double_endpoint(0.75).text() == "3/4");
    BOOST_TEST(core::double_endpoint(-2.0).text() == "-2");
    BOOST_TEST(core::double_endpoint(-0.0).text() == "0");
    BOOST_TEST(core::double_endpoint(0x1p-3).text() == "1/8");
    BOOST_TEST(core::double_endpoint(0x1p64).text() == "18446744073709551616");
    const std::string tiny = core::double_endpoint(0x1p-1074).text();  // 1/2^1074, 2^1074 = 2.024...e323
    BOOST_TEST(tiny.size() == 2u + 324u);
    BOOST_TEST(tiny.rfind("1/20240225330731", 0) == 0u);
    BOOST_TEST(core::double_endpoint(0x1.fffffffffffffp+1023).text().size() == 309u);
    // hex_dyadic: the MPFR "%Ra" texts of the README's example.
    BOOST_TEST(core::dyadic_endpoint(static_cast<core::i128>(0xb504f333f9de6484ull) * 4 + 1, -66).text() ==
               core::hex_dyadic(static_cast<core::i128>(0xb504f333f9de6484ull) * 4 + 1, -66));
    BOOST_TEST(core::dyadic_endpoint(0, 5).text() == "0x0p+0");
    BOOST_TEST(core::dyadic_endpoint(-3, 0).text() == "-0x3p+0");
    BOOST_TEST(core::dyadic_endpoint(1, -4).text() == "0x1p-4");
    // A 127-bit mantissa (the old writer's limit was 2^125 with a shift).
    const core::i128 big = (static_cast<core::i128>(1) << 126) + 1;
    BOOST_TEST(core::dyadic_endpoint(big, 0).text() == "0x4.0000000000000000000000000000001p+124");
    // Equality is equality of texts.
    BOOST_TEST((core::dyadic_endpoint(2, -1) == core::dyadic_endpoint(1, 0)));
    BOOST_TEST((core::dyadic_endpoint(2, -1) == Endpoint("0x1p+0")));
    BOOST_TEST((core::double_endpoint(0.5) == Endpoint("1/2")));
    BOOST_TEST((core::double_endpoint(0.5) != core::dyadic_endpoint(1, -1)));  // "1/2" vs "0x8p-4"
}
