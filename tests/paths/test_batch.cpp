// Batches: input order, identical results for any thread count, the same
// documented exception for any thread count when the options are wrong (a
// worker thread must never terminate the process), and per-record outcomes:
// a record whose solve throws gets Result::error and every other record
// keeps its answer (issue 14, item 3), for 1, 2 and 8 threads.
#define BOOST_TEST_MODULE batch
#include <boost/test/unit_test.hpp>

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"

using namespace alhazen;

namespace {

std::vector<Query> sample(std::size_t n) {
    std::vector<Query> qs;
    for (std::size_t i = 0; i < n; ++i) {
        DoubleQuery d;
        d.s = {2.0 + static_cast<double>(i % 7), static_cast<double>(i % 5) - 2.0, 0.5};
        d.l = {-1.0, 3.0 + static_cast<double>(i % 3), 1.0};
        qs.push_back(to_query(d));
    }
    return qs;
}

std::string message_of(const std::vector<Query>& qs, Path path, const SolveOptions& opt, unsigned threads) {
    try {
        (void)solve_batch(qs, path, opt, threads);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "no exception";
}

}  // namespace

BOOST_AUTO_TEST_CASE(order_and_thread_independence) {
    const auto qs = sample(1500);
    SolveOptions opt;
    const auto one = solve_batch(qs, Path::certified, opt, 1);
    for (unsigned t : {2u, 3u, 8u}) {
        const auto many = solve_batch(qs, Path::certified, opt, t);
        BOOST_REQUIRE_EQUAL(many.size(), qs.size());
        for (std::size_t i = 0; i < qs.size(); ++i) {
            BOOST_TEST((many[i].classification.status == one[i].classification.status));
            BOOST_TEST(many[i].classification.flags.bits == one[i].classification.flags.bits);
            for (int k = 0; k < 3; ++k) {
                BOOST_TEST(many[i].n[k] == one[i].n[k]);
                BOOST_TEST(many[i].enclosure[k].lo == one[i].enclosure[k].lo);
                BOOST_TEST(many[i].enclosure[k].hi == one[i].enclosure[k].hi);
            }
        }
    }
    // Input order: record i of the batch is the answer to query i alone.
    for (std::size_t i = 0; i < qs.size(); i += 97) {
        const Result r = solve_exact(qs[i], opt);
        BOOST_TEST((r.classification.status == one[i].classification.status));
        for (int k = 0; k < 3; ++k) BOOST_TEST(r.n[k] == one[i].n[k]);
    }
}

BOOST_AUTO_TEST_CASE(options_error_is_the_same_for_any_thread_count) {
    const auto qs = sample(600);
    SolveOptions bad;
    bad.bits = 0;
    const std::string expected = "bits must be between 1 and 100000, got 0";
    for (Path p : {Path::exact, Path::certified})
        for (unsigned t : {1u, 2u, 8u}) BOOST_TEST(message_of(qs, p, bad, t) == expected);
}

// The fast path given a non-binary64 input throws std::invalid_argument in
// solve(); in a batch that is this record's outcome only.
// The message names the first input that is not binary64.
std::string fast_path_error(const char* field) {
    return std::string("the fast path takes binary64 inputs only: input ") + field + " is not a binary64 value";
}

Number non_double_tenth() {
    NumberParse tenth = parse_number("0.1");
    BOOST_REQUIRE(tenth.ok);
    BOOST_REQUIRE(!tenth.value.is_double());
    return tenth.value;
}

bool same_answer(const Result& a, const Result& b) {
    if (a.classification.status != b.classification.status ||
        a.classification.flags.bits != b.classification.flags.bits)
        return false;
    for (int k = 0; k < 3; ++k)
        if (!(a.n[k] == b.n[k]) && !(a.n[k] != a.n[k] && b.n[k] != b.n[k])) return false;
    return true;
}

BOOST_AUTO_TEST_CASE(a_failing_record_keeps_the_others_answers) {
    // Records 700 and 1200 are not binary64: the fast path refuses them.
    auto qs = sample(1500);
    qs[700].s[0] = non_double_tenth();
    qs[1200].l[1] = non_double_tenth();
    // The answer of each good record, one query at a time (not a batch).
    std::vector<Result> alone(qs.size());
    for (std::size_t i = 0; i < qs.size(); ++i)
        if (i != 700 && i != 1200) alone[i] = solve(qs[i], Path::fast);
    for (unsigned t : {1u, 2u, 8u}) {
        std::vector<Result> r;
        BOOST_REQUIRE_NO_THROW(r = solve_batch(qs, Path::fast, SolveOptions{}, t));
        BOOST_REQUIRE_EQUAL(r.size(), qs.size());
        BOOST_TEST(r[700].error == fast_path_error("sx"));
        BOOST_TEST(r[1200].error == fast_path_error("ly"));
        std::size_t bad = 0;
        for (std::size_t i = 0; i < qs.size(); ++i)
            if (i != 700 && i != 1200) bad += !r[i].error.empty() || !same_answer(r[i], alone[i]);
        BOOST_TEST(bad == 0u, t << " threads: " << bad << " good records lost or changed");
    }
}

BOOST_AUTO_TEST_CASE(a_failing_record_in_a_small_batch) {
    // Four records, the second fails: with 1, 2 and 8 threads (8 is capped at
    // the 4 records) the three others are answered, and the certified answer
    // of record 0, (2,0,0)/(0,2,0), is N = (sqrt(1/2), sqrt(1/2), 0).
    std::vector<Query> qs;
    for (int i = 0; i < 4; ++i) {
        DoubleQuery d;
        d.s = {2.0, 0.0, 0.0};
        d.l = {0.0, 2.0, 0.0};
        if (i == 3) d.l = {0.0, 0.5, 0.0};  // L inside the sphere: invalid, an answer, not an error
        qs.push_back(to_query(d));
    }
    qs[1].s[2] = non_double_tenth();
    for (Path p : {Path::fast, Path::certified, Path::exact})
        for (unsigned t : {1u, 2u, 8u}) {
            std::vector<Result> r;
            BOOST_REQUIRE_NO_THROW(r = solve_batch(qs, p, SolveOptions{}, t));
            BOOST_REQUIRE_EQUAL(r.size(), 4u);
            const bool fast = p == Path::fast;
            BOOST_TEST(r[1].error == (fast ? fast_path_error("sz") : std::string()));
            for (std::size_t i : {std::size_t(0), std::size_t(2), std::size_t(3)}) BOOST_TEST(r[i].error.empty());
            for (std::size_t i : {std::size_t(0), std::size_t(2)}) {
                BOOST_TEST((r[i].classification.status == Status::reflects));
                BOOST_TEST(r[i].n[0] == 0x1.6a09e667f3bcdp-1);  // sqrt(1/2) rounded to nearest
                BOOST_TEST(r[i].n[1] == 0x1.6a09e667f3bcdp-1);
                BOOST_TEST(r[i].n[2] == 0.0);
            }
            BOOST_TEST((r[3].classification.status == Status::invalid));
        }
}

BOOST_AUTO_TEST_CASE(to_double_query_keeps_every_value_or_declines) {
    // Every binary64 value, -0 and the subnormals included, is kept bit for
    // bit; one non-binary64 input (0.1 as the rational 1/10) in any of the
    // ten fields gives std::nullopt.
    DoubleQuery d;
    d.s = {-0.0, 0x1p-1074, 0x1.fffffffffffffp+1023};
    d.l = {3.0, -0x1.8p-1022, 0.1};
    d.center = {1.0, -2.0, 0x1p-20};
    d.radius = 0.75;
    const std::optional<DoubleQuery> back = to_double_query(to_query(d));
    BOOST_REQUIRE(back.has_value());
    const double* a[10] = {&d.s[0], &d.s[1], &d.s[2], &d.l[0], &d.l[1], &d.l[2], &d.center[0], &d.center[1], &d.center[2], &d.radius};
    const double* b[10] = {&back->s[0], &back->s[1], &back->s[2], &back->l[0], &back->l[1], &back->l[2],
                           &back->center[0], &back->center[1], &back->center[2], &back->radius};
    for (int i = 0; i < 10; ++i) {
        BOOST_TEST(std::memcmp(a[i], b[i], sizeof(double)) == 0, "field " << input_field_names[i]);
    }
    for (std::size_t i = 0; i < 10; ++i) {
        Query q = to_query(d);
        Number* slot[10] = {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2], &q.center[0], &q.center[1], &q.center[2], &q.radius};
        *slot[i] = non_double_tenth();
        BOOST_TEST(!to_double_query(q).has_value(), "field " << input_field_names[i]);
        BOOST_TEST(std::string(non_double_field(q)) == input_field_names[i]);
    }
}

// solve_batch_into / solve_fast_batch_into (docs/paths.md, "Batches"): a vector
// reused from earlier batches whose slots hold other answers (reflecting with
// enclosures, algebraic descriptions, exact points, error records) gives, slot
// for slot, every field of a fresh solve_batch; it grows and shrinks to the
// batch; an options error leaves it unchanged.
namespace {

bool identical(const Result& a, const Result& b) {
    if (!same_answer(a, b) || a.n_exact != b.n_exact || a.has_algebraic != b.has_algebraic || a.error != b.error)
        return false;
    for (int k = 0; k < 3; ++k)
        if (!(a.enclosure[k].lo == b.enclosure[k].lo) || !(a.enclosure[k].hi == b.enclosure[k].hi)) return false;
    const AlgebraicDescription &x = a.algebraic, &y = b.algebraic;
    return x.kind == y.kind && x.factor == y.factor && x.lo == y.lo && x.hi == y.hi && x.x_expression == y.x_expression;
}

// Queries unlike sample()'s: S and L on one ray from C, so N = (3/5, 4/5, 0) exactly (an
// exact point), shadowed, invalid, and a non-binary64 record (an error on the fast path).
std::vector<Query> other_batch() {
    std::vector<Query> qs;
    for (int i = 0; i < 40; ++i) {
        DoubleQuery d;
        d.s = {3.0, 4.0, 0.0};
        d.l = {6.0, 8.0, 0.0};
        if (i % 4 == 1) d.l = {-3.0, -4.0, 0.0};  // S and L on opposite sides: shadowed
        if (i % 4 == 2) d.s = {0.3, 0.4, 0.0};    // S inside the sphere: invalid
        if (i % 4 == 3) d.l = {0.0, 5.0 + i, 1.0};
        qs.push_back(to_query(d));
    }
    qs[7].s[0] = non_double_tenth();
    return qs;
}

}  // namespace

BOOST_AUTO_TEST_CASE(batch_into_a_reused_vector_equals_a_fresh_batch) {
    const auto qs = sample(700);
    const auto dirt = other_batch();
    SolveOptions alg;
    alg.want_algebraic = true;  // algebraic descriptions in the dirty slots
    std::size_t compared = 0;
    for (Path p : {Path::certified, Path::exact, Path::fast})
        for (unsigned t : {1u, 2u, 8u}) {
            const std::size_t m = p == Path::exact ? 60 : qs.size();
            const std::vector<Query> batch(qs.begin(), qs.begin() + static_cast<std::ptrdiff_t>(m));
            const auto fresh = solve_batch(batch, p, SolveOptions{}, t);
            // Dirty slots: a bigger vector (shrinks) and a smaller one (grows).
            for (std::size_t start : {m + 25, std::size_t(10)}) {
                std::vector<Result> out;
                std::vector<Query> first;
                while (first.size() < start) first.insert(first.end(), dirt.begin(), dirt.end());
                first.resize(start);
                solve_batch_into(first, out, Path::certified, alg, t);
                BOOST_REQUIRE_EQUAL(out.size(), start);
                const auto errs = solve_batch(first, Path::fast, SolveOptions{}, t);  // record 7: an error
                for (std::size_t i = 7; i < start; i += 40) out[i] = errs[i];
                BOOST_REQUIRE(start <= 7 || !out[7].error.empty());
                BOOST_REQUIRE(out[0].has_algebraic && out[0].n_exact);
                solve_batch_into(batch, out, p, SolveOptions{}, t);
                BOOST_REQUIRE_EQUAL(out.size(), m);
                std::size_t diff = 0;
                for (std::size_t i = 0; i < m; ++i) diff += !identical(out[i], fresh[i]);
                BOOST_TEST(diff == 0u, diff << " slots differ, path " << static_cast<int>(p) << ", " << t
                                            << " threads, first batch of " << start);
                compared += m;
            }
        }
    BOOST_TEST(compared > 8000u);
    // The exception before any work: `out` keeps what it had.
    std::vector<Result> out;
    solve_batch_into(dirt, out, Path::certified);
    const std::vector<Result> before = out;
    SolveOptions bad;
    bad.bits = 0;
    BOOST_CHECK_THROW(solve_batch_into(qs, out, Path::certified, bad, 2), std::invalid_argument);
    BOOST_REQUIRE_EQUAL(out.size(), before.size());
    for (std::size_t i = 0; i < out.size(); ++i) BOOST_TEST(identical(out[i], before[i]));
}

BOOST_AUTO_TEST_CASE(fast_batch_into_a_reused_vector_is_bit_identical) {
    std::vector<DoubleQuery> dq, other;
    for (const Query& q : sample(1000)) dq.push_back(*to_double_query(q));
    for (const Query& q : other_batch())
        if (auto d = to_double_query(q)) other.push_back(*d);
    const auto fresh = solve_fast_batch(dq, 1);
    for (unsigned t : {1u, 2u, 8u}) {
        std::vector<FastResult> out;
        solve_fast_batch_into(other, out, t);  // smaller: grows
        solve_fast_batch_into(dq, out, t);
        BOOST_REQUIRE_EQUAL(out.size(), dq.size());
        std::size_t diff = 0;
        for (std::size_t i = 0; i < dq.size(); ++i) {
            diff += out[i].classification.status != fresh[i].classification.status ||
                    out[i].classification.flags.bits != fresh[i].classification.flags.bits ||
                    std::memcmp(out[i].n.data(), fresh[i].n.data(), sizeof(double) * 3) != 0;
        }
        BOOST_TEST(diff == 0u, t << " threads");
        solve_fast_batch_into(other, out, t);  // smaller again: shrinks
        BOOST_REQUIRE_EQUAL(out.size(), other.size());
        const auto fresh_other = solve_fast_batch(other, 1);
        for (std::size_t i = 0; i < other.size(); ++i)
            BOOST_TEST(std::memcmp(out[i].n.data(), fresh_other[i].n.data(), sizeof(double) * 3) == 0);
    }
}
