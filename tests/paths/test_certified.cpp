// Tests of the certified path (src/paths/certified.cpp, krawczyk.hpp) against the exact path:
// certified == exact bit for bit (status, flags, rounded N, n_exact; point enclosures equal as
// text) and, when the certified path answered itself, its enclosures contain the exact N
// (decided by exact sign tests, core/exact_solver.hpp) and have width <= 2^-bits (GMP).
// Coverage: every dataset family (exact degenerate constructions and ulp perturbations), seeded
// random inputs of every mixture kind, rational-N constructions (exact answers), option
// variants (bits, enclosures off, algebraic on), non-double inputs, batches with 1 and 2
// threads, both instantiations (FMA and portable).  The number of compared cases is printed;
// the default run compares more than 100,000 (ALHAZEN_TEST_MULTIPLIER scales it).
#define BOOST_TEST_MODULE paths_certified
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "core/exact_solver.hpp"
#include "datasets/families.hpp"
#include "paths/paths_internal.hpp"
#include "support/exact_input.hpp"
#include "support/random.hpp"
#include "support/random_cases.hpp"
#include "support/rational_n.hpp"

using namespace alhazen;

namespace {

long compared = 0, self_answered = 0;

// Compares certified with exact for q under opt; returns false on a mismatch (reported).
bool compare(const Query& q, const SolveOptions& opt, const std::string& what, bool check_containment,
             bool generic_instance = false) {
    CertifiedStats st;
    const Result c = generic_instance ? paths::solve_certified_generic(q, opt, &st) : solve_certified(q, opt, &st);
    const Result e = solve_exact(q, opt);
    ++compared;
    BOOST_TEST_CONTEXT(what) {
        if (c.classification.status != e.classification.status || c.classification.flags.bits != e.classification.flags.bits) {
            BOOST_ERROR("classification differs: " << int(c.classification.status) << "/" << c.classification.flags.bits
                                                    << " vs " << int(e.classification.status) << "/"
                                                    << e.classification.flags.bits);
            return false;
        }
        if (std::memcmp(c.n.data(), e.n.data(), sizeof(double) * 3) != 0 || c.n_exact != e.n_exact ||
            c.has_algebraic != e.has_algebraic) {
            BOOST_ERROR("rounded N or exactness differs: " << c.n[0] << " " << c.n[1] << " " << c.n[2] << " vs "
                                                            << e.n[0] << " " << e.n[1] << " " << e.n[2]);
            return false;
        }
        if (st.queries != 1) {
            BOOST_ERROR("stats.queries = " << st.queries);
            return false;
        }
        if (e.classification.status != Status::reflects || !opt.want_enclosure) return true;
        bool same_text = true;
        for (int i = 0; i < 3; ++i)
            same_text = same_text && c.enclosure[i].lo == e.enclosure[i].lo && c.enclosure[i].hi == e.enclosure[i].hi;
        if (same_text) return true;
        if (e.n_exact) {
            BOOST_ERROR("exact point enclosure reported differently");
            return false;
        }
        ++self_answered;
        if (!check_containment) return true;
        core::ExactSolution sol = core::exact_solution(q);
        const mpq_class width = mpq_class(1) / mpq_class(mpz_class(1) << opt.bits);
        for (int i = 0; i < 3; ++i) {
            const auto lo = alhazen_test::parse_exact_text(c.enclosure[i].lo);
            const auto hi = alhazen_test::parse_exact_text(c.enclosure[i].hi);
            if (!lo || !hi) {
                BOOST_ERROR("unparsable enclosure " << c.enclosure[i].lo << " " << c.enclosure[i].hi);
                return false;
            }
            if (c.enclosure[i].lo == c.enclosure[i].hi) {
                // A point: must be the exact value (coordinate with S_i = L_i = C_i).
                if (core::coordinate_sign(sol, i, *lo) != 0) {
                    BOOST_ERROR("point enclosure is not the exact coordinate");
                    return false;
                }
                continue;
            }
            if (!(*hi - *lo <= width) || !(*lo <= *hi)) {
                BOOST_ERROR("enclosure wider than 2^-bits: " << c.enclosure[i].lo << " " << c.enclosure[i].hi);
                return false;
            }
            if (core::coordinate_sign(sol, i, *lo) < 0 || core::coordinate_sign(sol, i, *hi) > 0) {
                BOOST_ERROR("enclosure does not contain N_" << i << ": [" << c.enclosure[i].lo << ", "
                                                            << c.enclosure[i].hi << "]");
                return false;
            }
        }
    }
    return true;
}

DoubleQuery dq_of(const alhazen_test::ExactCase& e) {
    DoubleQuery dq;
    for (int j = 0; j < 3; ++j) {
        dq.s[j] = e.s[j].get_d();
        dq.l[j] = e.l[j].get_d();
        dq.center[j] = e.c[j].get_d();
    }
    dq.radius = e.r.get_d();
    return dq;
}

}  // namespace

BOOST_AUTO_TEST_CASE(certified_equals_exact_on_every_family) {
    const std::uint64_t seed = alhazen_test::test_seed("certified_equals_exact_on_every_family", 0xce47);
    // Degenerate families are dominated by the exact path's own cost; the generic ones are
    // cheap, so they carry most of the 100,000 cases.
    long n_total = 0;
    for (datasets::Family f : datasets::all_families()) {
        const long n = alhazen_test::iterations(datasets::family_is_constructed(f) ? 600 : 6000);
        CertifiedStats fam;
        long local_fail = 0;
        for (long i = 0; i < n && local_fail < 5; ++i) {
            const DoubleQuery dq = datasets::make_case(f, seed, static_cast<std::uint64_t>(i));
            const Query q = to_query(dq);
            // Containment is checked exactly on every 8th self-answered case (it costs an extra
            // exact solve); the rounded N of all cases is compared bit for bit.
            if (!compare(q, SolveOptions{}, std::string(datasets::family_name(f)) + " #" + std::to_string(i), i % 8 == 0))
                ++local_fail;
            solve_certified(q, SolveOptions{}, &fam);
        }
        n_total += n;
        std::printf("  %-22s %6ld cases, fallbacks: classify %llu, solve %llu\n", datasets::family_name(f), n,
                    static_cast<unsigned long long>(fam.classify_fallbacks),
                    static_cast<unsigned long long>(fam.solve_fallbacks));
        BOOST_TEST(fam.queries == static_cast<std::uint64_t>(n));
    }
    std::printf("certified vs exact: %ld cases compared, %ld answered by the certificate\n", compared, self_answered);
    if (alhazen_test::multiplier() >= 1.0) BOOST_TEST(n_total >= 100000);  // the stated volume
}

BOOST_AUTO_TEST_CASE(certified_equals_exact_on_random_and_rational_inputs) {
    const std::uint64_t seed = alhazen_test::test_seed("certified_equals_exact_on_random_and_rational_inputs", 0xce48);
    alhazen_test::RandomCases g(seed);
    const long n = alhazen_test::iterations(300);
    for (int k = 0; k < static_cast<int>(alhazen_test::RandomKind::count); ++k) {
        const auto kind = static_cast<alhazen_test::RandomKind>(k);
        for (long i = 0; i < n; ++i)
            compare(to_query(dq_of(g.next(kind))), SolveOptions{},
                    std::string(alhazen_test::kind_name(kind)) + " #" + std::to_string(i), true);
    }
    // Rational N (built backwards, integer inputs): the exact path reports exact points; the
    // certified path must too (its irrationality proof must not pass).
    long exact_points = 0;
    for (long i = 0; i < n; ++i) {
        const alhazen_test::RationalNCase rc = alhazen_test::make_rational_n(g, true);
        const Query q = alhazen_test::to_query(rc.e);
        compare(q, SolveOptions{}, "rational_n #" + std::to_string(i), true);
        exact_points += solve_certified(q).n_exact ? 1 : 0;
    }
    std::printf("rational-N cases reported exactly: %ld of %ld\n", exact_points, n);
    BOOST_TEST(exact_points == n);
}

BOOST_AUTO_TEST_CASE(certified_option_variants_and_instantiations) {
    const std::uint64_t seed = alhazen_test::test_seed("certified_option_variants_and_instantiations", 0xce49);
    const long n = alhazen_test::iterations(40);
    const int bit_choices[] = {1, 30, 53, 64, 96, 100, 101, 300};
    for (datasets::Family f : datasets::all_families())
        for (long i = 0; i < n; ++i) {
            const Query q = to_query(datasets::make_case(f, seed, static_cast<std::uint64_t>(i)));
            const std::string what = std::string(datasets::family_name(f)) + " #" + std::to_string(i);
            SolveOptions o;
            o.bits = bit_choices[i % 8];
            compare(q, o, what + " bits " + std::to_string(o.bits), i % 4 == 0);
            SolveOptions ne;
            ne.want_enclosure = false;
            compare(q, ne, what + " no enclosure", false);
            if (i % 5 == 0) {
                SolveOptions al;
                al.want_algebraic = true;
                const Result c = solve_certified(q, al), e = solve_exact(q, al);
                BOOST_TEST(c.algebraic.factor == e.algebraic.factor);
                BOOST_TEST(c.algebraic.lo == e.algebraic.lo);
            }
            compare(q, SolveOptions{}, what + " portable instantiation", i % 4 == 0, true);
        }
    // Hand case (docs/derivation.md): S = (2,0,0), L = (0,2,0): N = (sqrt2/2, sqrt2/2, 0).
    Query h;
    h.s = {Number(2.0), Number(0.0), Number(0.0)};
    h.l = {Number(0.0), Number(2.0), Number(0.0)};
    const Result r = solve_certified(h);
    BOOST_TEST(r.n[0] == 0x1.6a09e667f3bcdp-1);
    BOOST_TEST(r.n[1] == 0x1.6a09e667f3bcdp-1);
    BOOST_TEST(r.enclosure[2].lo == "0");
    BOOST_TEST(r.enclosure[2].hi == "0");
    BOOST_TEST(!r.n_exact);
    // Bad bits: the exact path's error.
    SolveOptions bad;
    bad.bits = 0;
    BOOST_CHECK_THROW(solve_certified(h, bad), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(certified_non_double_inputs_and_batches) {
    // A rational coordinate that no double equals: answered by the exact path, counted.
    const NumberParse third = parse_number("1/3");
    BOOST_TEST_REQUIRE(third.ok);
    Query q;
    q.s = {third.value, Number(2.0), Number(0.0)};
    q.l = {Number(0.0), Number(3.0), Number(1.0)};
    CertifiedStats st;
    const Result c = solve_certified(q, {}, &st), e = solve_exact(q);
    BOOST_TEST(st.non_double_inputs == 1u);
    BOOST_TEST(st.queries == 1u);
    BOOST_TEST(std::memcmp(c.n.data(), e.n.data(), sizeof(double) * 3) == 0);
    BOOST_TEST(c.enclosure[0].lo == e.enclosure[0].lo);

    const std::uint64_t seed = alhazen_test::test_seed("certified_non_double_inputs_and_batches", 0xce4a);
    std::vector<Query> qs;
    for (datasets::Family f : datasets::all_families())
        for (int i = 0; i < 30; ++i) qs.push_back(to_query(datasets::make_case(f, seed, static_cast<std::uint64_t>(i))));
    CertifiedStats s1, s2;
    const auto a = solve_batch(qs, Path::certified, {}, 1, &s1), b = solve_batch(qs, Path::certified, {}, 2, &s2);
    BOOST_TEST_REQUIRE(a.size() == qs.size());
    BOOST_TEST_REQUIRE(b.size() == qs.size());
    for (std::size_t i = 0; i < qs.size(); ++i) {
        BOOST_TEST(std::memcmp(a[i].n.data(), b[i].n.data(), sizeof(double) * 3) == 0);
        for (int k = 0; k < 3; ++k) BOOST_TEST(a[i].enclosure[k].lo == b[i].enclosure[k].lo);
    }
    BOOST_TEST(s1.queries == qs.size());
    BOOST_TEST(s2.queries == qs.size());
    BOOST_TEST(s1.solve_fallbacks == s2.solve_fallbacks);
    BOOST_TEST(s1.classify_fallbacks == s2.classify_fallbacks);
}

// paths::solve_certified_into (the record pipeline's and solve_batch's call) reuses one Result
// for every query: whatever the previous query left in it (enclosures of binary or text form,
// an algebraic description, a non-reflecting status), the result must be what a fresh
// solve_certified returns, member for member, and the exact path's status, flags and N.
BOOST_AUTO_TEST_CASE(certified_into_a_reused_result) {
    const std::uint64_t seed = alhazen_test::test_seed("certified_into_a_reused_result", 0xce4b);
    SolveOptions plain, no_enclosure, bits1000, algebraic, bits7;
    no_enclosure.want_enclosure = false;
    bits1000.bits = 1000;  // beyond the certificate: the exact path, text endpoints
    algebraic.want_algebraic = true;
    bits7.bits = 7;
    const SolveOptions* const options[] = {&plain, &no_enclosure, &plain, &bits7, &algebraic, &plain, &bits1000};
    std::vector<Query> qs;
    for (datasets::Family f : datasets::all_families())
        for (int i = 0; i < 6; ++i) qs.push_back(to_query(datasets::make_case(f, seed, static_cast<std::uint64_t>(i))));
    const NumberParse third = parse_number("1/3");  // not a binary64 value: the exact path
    BOOST_TEST_REQUIRE(third.ok);
    Query rational = qs.front();
    rational.s[0] = third.value;
    qs.insert(qs.begin() + static_cast<long>(qs.size() / 2), rational);
    Result reused;
    long checked = 0, with_enclosure = 0, non_reflecting = 0;
    for (std::size_t k = 0; k < qs.size(); ++k) {
        const SolveOptions& o = *options[k % (sizeof options / sizeof options[0])];
        CertifiedStats s_into, s_fresh;
        paths::solve_certified_into(qs[k], o, &s_into, true, reused);
        const Result fresh = solve_certified(qs[k], o, &s_fresh);
        const Result exact = solve_exact(qs[k], o);
        BOOST_TEST_CONTEXT("query " << k) {
            BOOST_TEST(int(reused.classification.status) == int(fresh.classification.status));
            BOOST_TEST(reused.classification.flags.bits == fresh.classification.flags.bits);
            BOOST_TEST(int(reused.classification.status) == int(exact.classification.status));
            BOOST_TEST(reused.classification.flags.bits == exact.classification.flags.bits);
            BOOST_TEST(std::memcmp(reused.n.data(), fresh.n.data(), sizeof(double) * 3) == 0);
            BOOST_TEST(std::memcmp(reused.n.data(), exact.n.data(), sizeof(double) * 3) == 0);
            BOOST_TEST(reused.n_exact == exact.n_exact);
            BOOST_TEST(reused.has_algebraic == fresh.has_algebraic);
            BOOST_TEST(reused.algebraic.kind == fresh.algebraic.kind);
            BOOST_TEST(reused.algebraic.factor == fresh.algebraic.factor);
            BOOST_TEST(reused.algebraic.lo == fresh.algebraic.lo);
            BOOST_TEST(reused.algebraic.hi == fresh.algebraic.hi);
            BOOST_TEST(reused.algebraic.x_expression == fresh.algebraic.x_expression);
            BOOST_TEST(reused.error == fresh.error);
            for (int i = 0; i < 3; ++i) {
                for (const auto& [a, b] : {std::pair<const Endpoint*, const Endpoint*>{&reused.enclosure[i].lo,
                                                                                      &fresh.enclosure[i].lo},
                                           {&reused.enclosure[i].hi, &fresh.enclosure[i].hi}}) {
                    BOOST_TEST(a->empty() == b->empty());
                    BOOST_TEST(int(a->form()) == int(b->form()));
                    BOOST_TEST(a->text() == b->text());
                }
            }
            BOOST_TEST(s_into.queries == s_fresh.queries);
            BOOST_TEST(s_into.solve_fallbacks == s_fresh.solve_fallbacks);
        }
        ++checked;
        if (fresh.classification.status != Status::reflects) ++non_reflecting;
        if (!fresh.enclosure[0].lo.empty()) ++with_enclosure;
    }
    // The sequence exercised every transition (answers with and without enclosures).
    BOOST_TEST(with_enclosure > 0);
    BOOST_TEST(non_reflecting > 0);
    BOOST_TEST_MESSAGE("reused-result queries compared: " << checked);
}
