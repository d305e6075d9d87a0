// Tests of the fast path (src/paths/fast.cpp, kernel.hpp) against the exact path:
//  - classification (status and every flag) equals alhazen::classify on every dataset family
//    and on seeded random inputs (all mixture kinds, invalid included);
//  - N is always finite for reflecting input, and obeys the stated error bound
//      |n_i - N_i| <= ulp(RN(N_i)) + 2^-90 (|C_i| + R + |S-C| + |L-C|)     (docs/paths.md)
//    checked exactly (GMP) against the exact path's 128-bit enclosure of N_i;
//  - on the generic families the error is at most 1 ulp (distance in doubles to the correctly
//    rounded exact N);
//  - the FMA and the portable instantiations both satisfy the bound;
//  - solve_fast_batch gives the same answers for 1 and 2 threads;
//  - the seed's method (baseline of the bench) reproduces its documented gaps;
//  - NaN / infinite inputs throw the same std::invalid_argument naming the field on the
//    fast and certified paths (and an invalid_argument on the exact path and classify);
//  - when the exact fallback fails (a 1-byte resource budget), solve_fast throws and never
//    returns an answer other than its unconstrained one.
// The error distribution per family is printed.
#define BOOST_TEST_MODULE paths_fast
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <stdexcept>
#include <vector>

#include "alhazen/alhazen.hpp"
#if __has_include("core/resources.hpp")
#include "core/resources.hpp"
#endif
#include "datasets/families.hpp"
#include "paths/paths_internal.hpp"
#include "support/exact_input.hpp"
#include "support/random.hpp"
#include "support/random_cases.hpp"
#include "support/tiny_sphere.hpp"

using namespace alhazen;

namespace {

long long order_key(double d) {
    long long u;
    std::memcpy(&u, &d, sizeof u);
    return u < 0 ? -(u & 0x7fffffffffffffffLL) - 1 : u;
}
long long ulp_distance(double a, double b) { return std::llabs(order_key(a) - order_key(b)); }

mpq_class ulp_of(double x) {
    const double a = std::fabs(x);
    const double up = std::nextafter(a, INFINITY);
    return mpq_class(up) - mpq_class(a);
}

bool is_generic(datasets::Family f) {
    using F = datasets::Family;
    switch (f) {
        case F::generic_near: case F::generic_mid: case F::generic_far: case F::generic_offcenter:
        case F::gnss_leo: case F::gnss_aircraft: case F::gnss_surface: case F::gnss_offcenter:
        case F::extreme_large: case F::extreme_small: case F::extreme_ratio: case F::extreme_offset:
        case F::shadowed: case F::invalid:
            return true;
        default:
            return false;
    }
}

struct Tally {
    long reflects = 0, over1 = 0;
    long long max_ulp = 0;
    std::vector<long long> ulps;
};

// Checks one query; returns false on a failed check (already reported).
bool check_query(const DoubleQuery& dq, const char* what, bool generic, Tally& t) {
    const Query q = to_query(dq);
    const Classification ex = classify(q);
    for (int inst = 0; inst < 2; ++inst) {
        const FastResult fr = inst == 0 ? solve_fast(dq) : paths::solve_fast_generic(dq);
        if (fr.classification.status != ex.status || fr.classification.flags.bits != ex.flags.bits) {
            BOOST_ERROR(what << ": classification differs (status " << int(fr.classification.status) << " vs "
                             << int(ex.status) << ", flags " << fr.classification.flags.bits << " vs "
                             << ex.flags.bits << ")");
            return false;
        }
        if (ex.status != Status::reflects) continue;
        SolveOptions opt;
        opt.bits = 128;
        static thread_local Result exr;
        if (inst == 0) exr = solve_exact(q, opt);
        // R + |S-C|_1 + |L-C|_1 (>= R + |S-C| + |L-C|), in exact arithmetic.
        mpq_class scale = abs(mpq_class(dq.radius));
        for (int i = 0; i < 3; ++i)
            scale += abs(mpq_class(dq.s[i]) - mpq_class(dq.center[i])) + abs(mpq_class(dq.l[i]) - mpq_class(dq.center[i]));
        const mpq_class two90 = mpq_class(1) / mpq_class(mpz_class(1) << 90);
        for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(fr.n[i])) {
                BOOST_ERROR(what << ": non-finite N");
                return false;
            }
            const auto lo = alhazen_test::parse_exact_text(exr.enclosure[i].lo);
            const auto hi = alhazen_test::parse_exact_text(exr.enclosure[i].hi);
            if (!lo || !hi) {
                BOOST_ERROR(what << ": unparsable exact enclosure");
                return false;
            }
            const mpq_class f(fr.n[i]);
            const mpq_class err = std::max(mpq_class(abs(f - *lo)), mpq_class(abs(f - *hi)));
            const mpq_class bound = ulp_of(exr.n[i]) + two90 * (abs(mpq_class(dq.center[i])) + scale);
            if (!(err <= bound)) {
                BOOST_ERROR(what << ": coordinate " << i << " error " << err.get_d() << " above the bound "
                                 << bound.get_d() << " (fast " << fr.n[i] << ", exact " << exr.n[i] << ")");
                return false;
            }
            if (inst == 0) {
                const long long u = ulp_distance(fr.n[i], exr.n[i]);
                t.ulps.push_back(u);
                t.max_ulp = std::max(t.max_ulp, u);
                if (u > 1) ++t.over1;
            }
        }
        if (inst == 0) ++t.reflects;
        if (generic && inst == 0)
            for (int i = 0; i < 3; ++i)
                if (ulp_distance(fr.n[i], exr.n[i]) > 1) {
                    BOOST_ERROR(what << ": generic input, error above 1 ulp");
                    return false;
                }
    }
    return true;
}

void print_tally(const char* name, Tally& t) {
    std::sort(t.ulps.begin(), t.ulps.end());
    auto at = [&](double q) { return t.ulps.empty() ? 0LL : t.ulps[static_cast<std::size_t>(q * static_cast<double>(t.ulps.size() - 1))]; };
    std::printf("  %-22s reflecting %5ld  ulp median %lld p99 %lld max %lld  (>1 ulp: %ld coords)\n", name,
                t.reflects, at(0.5), at(0.99), t.max_ulp, t.over1);
}

}  // namespace

BOOST_AUTO_TEST_CASE(fast_matches_exact_on_every_family) {
    const std::uint64_t seed = alhazen_test::test_seed("fast_matches_exact_on_every_family", 0xfa57);
    const long per_family = alhazen_test::iterations(250);
    long checked = 0;
    for (datasets::Family f : datasets::all_families()) {
        Tally t;
        for (long i = 0; i < per_family; ++i) {
            const DoubleQuery dq = datasets::make_case(f, seed, static_cast<std::uint64_t>(i));
            const std::string what = std::string(datasets::family_name(f)) + " #" + std::to_string(i);
            check_query(dq, what.c_str(), is_generic(f), t);
            ++checked;
        }
        print_tally(datasets::family_name(f), t);
    }
    BOOST_TEST(checked == per_family * static_cast<long>(datasets::family_count));
}

BOOST_AUTO_TEST_CASE(fast_matches_exact_on_random_inputs) {
    const std::uint64_t seed = alhazen_test::test_seed("fast_matches_exact_on_random_inputs", 0xfa58);
    alhazen_test::RandomCases g(seed);
    const long n = alhazen_test::iterations(400);
    for (int k = 0; k < static_cast<int>(alhazen_test::RandomKind::count); ++k) {
        const auto kind = static_cast<alhazen_test::RandomKind>(k);
        Tally t;
        for (long i = 0; i < n; ++i) {
            const alhazen_test::ExactCase e = g.next(kind);
            DoubleQuery dq;
            for (int j = 0; j < 3; ++j) {
                dq.s[j] = e.s[j].get_d();
                dq.l[j] = e.l[j].get_d();
                dq.center[j] = e.c[j].get_d();
            }
            dq.radius = e.r.get_d();
            const std::string what = std::string(alhazen_test::kind_name(kind)) + " #" + std::to_string(i);
            const bool generic = kind == alhazen_test::RandomKind::cube || kind == alhazen_test::RandomKind::shells ||
                                 kind == alhazen_test::RandomKind::offcenter;
            check_query(dq, what.c_str(), generic, t);
        }
        print_tally(alhazen_test::kind_name(kind), t);
    }
}

// Regression (fuzz_fast_certified_volume's findings): a tiny sphere (R/|S-C| ~ 1e-11..1e-13) with C
// nearly on the segment SL, so that S-C and L-C are nearly antiparallel and N - C is nearly
// perpendicular to both: the Jacobian of stage 2 in (x, y) is computed from N.s and N.l, which
// cancel, and changes by more than itself within one ulp of (x, y).  The old convergence test
// (quadratic model only) accepted Newton steps at the noise level: up to 3008 ulps in x.  The
// expected N were computed independently (mpmath, 600-bit bisection of the reflection condition
// on the circle of C, S, L) and agree with solve_exact; check_query compares the fast N with the
// exact path's 128-bit enclosure in rationals, for both instantiations.
BOOST_AUTO_TEST_CASE(fast_meets_the_bound_on_the_tiny_sphere_reproducers) {
    struct Repro {
        std::array<double, 3> s, l, c;
        double r;
        std::array<double, 3> n;  // correctly rounded N (mpmath, independent)
    };
    const Repro cases[] = {
        {{0.0, 0.0, 0.0},
         {0x1.890ffffffffffp-15, 0x1.3b3b3b3b3b30bp+15, 0.0},
         {0.0, 0x1.a96d1ffffffffp+9, -0x1.0000000ffffffp-22},
         0x1.2b43ac153a8ffp-25,
         {0x1.22ea3a092a4ecp-25, 0x1.a96d1ffffffffp+9, -0x1.ee7361e60e8bbp-23}},
        {{-0x1.c60bae7b8b97ap-16, -0x1.4ebc98b00b579p-16, 0x1.63f2933e8a4a2p+1},
         {-0x1.2ecff46464646p-17, 0x1.a0cfa7f5b0a3dp-17, 0x1.020b7b679b8fcp+23},
         {-0x1.a000060600000p-20, -0x1.700000001a6e9p-17, 0x1.1cb000c0617a8p+21},
         0x1.617bbcb0dbb98p-21,
         {-0x1.285edd03fae8dp-19, -0x1.700f4ab24a581p-17, 0x1.1cb000c0617a8p+21}},
        {{-0x1.0e99595959595p+18, -0x1.969e9e9e9e9e9p-17, -0x1.9e91616ff1ae9p-17},
         {0x1.9e9e9ece90000p+18, 0x1.d200400000000p-16, 0x1.002009f0000e9p-17},
         {0x1.e4c2000000000p+17, 0.0, 0x1.0000000000000p-15},
         0x1.ee00000000000p-16,
         {0x1.e4c2000000000p+17, 0x1.0915d8fd53b35p-16, 0x1.7c97576958702p-18}},
    };
    int k = 0;
    for (const Repro& c : cases) {
        DoubleQuery dq;
        dq.s = c.s;
        dq.l = c.l;
        dq.center = c.c;
        dq.radius = c.r;
        const std::string what = "tiny-sphere reproducer " + std::to_string(k++);
        BOOST_TEST_INFO(what);
        const Result ex = solve_exact(to_query(dq));
        BOOST_TEST_REQUIRE(static_cast<int>(ex.classification.status) == static_cast<int>(Status::reflects));
        for (int i = 0; i < 3; ++i) BOOST_TEST(ex.n[i] == c.n[i]);
        Tally t;
        BOOST_TEST(check_query(dq, what.c_str(), false, t));
        BOOST_TEST(t.reflects == 1);
    }
}

// Near-degenerate generator for the shape above: S and L with full mantissas over a wide range of
// magnitudes, C on the segment SL displaced perpendicularly by h = R (1 + 2^-k), k in [0, 30] (the
// segment passes just outside the sphere: reflects, or after rounding sometimes shadowed), R =
// 2^-(33..44) |S-C|; the bound is checked in exact arithmetic on every query (check_query).
BOOST_AUTO_TEST_CASE(fast_meets_the_bound_near_the_tiny_sphere_on_the_segment) {
    const std::uint64_t seed = alhazen_test::test_seed("fast_meets_the_bound_near_the_tiny_sphere_on_the_segment", 0x5e6);
    const long n = alhazen_test::iterations(1000);
    const std::vector<DoubleQuery> qs = alhazen_test::tiny_sphere_on_segment_queries(seed, n);
    Tally t;
    long failed = 0;
    for (std::size_t i = 0; i < qs.size(); ++i) {
        const std::string what = "tiny sphere near the segment #" + std::to_string(i);
        if (!check_query(qs[i], what.c_str(), false, t)) ++failed;
    }
    print_tally("tiny sphere on SL", t);
    BOOST_TEST(failed == 0);
    BOOST_TEST(t.reflects >= n / 4);  // the shape is exercised, not just generated
}

BOOST_AUTO_TEST_CASE(fast_batch_is_thread_independent) {
    const std::uint64_t seed = alhazen_test::test_seed("fast_batch_is_thread_independent", 0xba7c);
    std::vector<DoubleQuery> qs;
    for (datasets::Family f : datasets::all_families())
        for (int i = 0; i < 40; ++i) qs.push_back(datasets::make_case(f, seed, static_cast<std::uint64_t>(i)));
    const auto a = solve_fast_batch(qs, 1), b = solve_fast_batch(qs, 2);
    BOOST_TEST_REQUIRE(a.size() == qs.size());
    BOOST_TEST_REQUIRE(b.size() == qs.size());
    for (std::size_t i = 0; i < qs.size(); ++i) {
        BOOST_TEST(a[i].classification.flags.bits == b[i].classification.flags.bits);
        BOOST_TEST(std::memcmp(a[i].n.data(), b[i].n.data(), sizeof(double) * 3) == 0);
        const FastResult one = solve_fast(qs[i]);
        BOOST_TEST(std::memcmp(a[i].n.data(), one.n.data(), sizeof(double) * 3) == 0);
    }
}

// NaN and infinite inputs are treated the same on every path: the
// documented std::invalid_argument naming the field (require_finite),
// never a status.  Expected messages written by hand.
BOOST_AUTO_TEST_CASE(nonfinite_inputs_throw_the_same_named_error_on_every_path) {
    const char* names[10] = {"sx", "sy", "sz", "lx", "ly", "lz", "cx", "cy", "cz", "r"};
    const double bad[3] = {NAN, INFINITY, -INFINITY};
    const char* bad_text[3] = {"NaN", "+infinity", "-infinity"};
    for (int field = 0; field < 10; ++field) {
        for (int k = 0; k < 3; ++k) {
            DoubleQuery q;
            q.s = {2.0, 0.0, 0.0};
            q.l = {0.0, 3.0, 0.0};
            double* slot[10] = {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2],
                                &q.center[0], &q.center[1], &q.center[2], &q.radius};
            *slot[field] = bad[k];
            const std::string expected =
                std::string("input ") + names[field] + " is " + bad_text[k] + " (every input must be finite)";
            BOOST_TEST_INFO("field " << names[field] << " = " << bad_text[k]);
            const Query qq = to_query(q);
            BOOST_TEST(!qq.s[0].is_finite() + !qq.s[1].is_finite() + !qq.s[2].is_finite() + !qq.l[0].is_finite() +
                           !qq.l[1].is_finite() + !qq.l[2].is_finite() + !qq.center[0].is_finite() +
                           !qq.center[1].is_finite() + !qq.center[2].is_finite() + !qq.radius.is_finite() ==
                       1);
            auto message_of = [](auto&& call) -> std::string {
                try {
                    call();
                } catch (const std::invalid_argument& e) {
                    return e.what();
                } catch (...) {
                    return "another exception";
                }
                return "no exception";
            };
            BOOST_TEST(message_of([&] { (void)solve_fast(q); }) == expected);
            BOOST_TEST(message_of([&] { (void)solve_certified(qq); }) == expected);
            BOOST_TEST(message_of([&] { (void)solve(qq, Path::fast); }) == expected);
            BOOST_TEST(message_of([&] { (void)solve(qq, Path::certified); }) == expected);
            // The exact path and classify: require_finite is their first statement too.
            BOOST_TEST(message_of([&] { (void)solve_exact(qq); }) == expected);
            BOOST_TEST(message_of([&] { (void)classify(qq); }) == expected);
            BOOST_TEST(message_of([&] { require_finite(qq); }) == expected);
            BOOST_TEST(message_of([&] { require_finite(q); }) == expected);
        }
    }
}

#if __has_include("core/resources.hpp")
// Failures are values, never invented answers: with a per-record budget so
// small that every exact computation fails, solve_fast either returns the
// answer it gives without the limit (it needed no exact arithmetic) or
// throws the exact path's error; it never returns some other N (before, it
// returned N = C).  Inputs from the families that need the exact fallback.
BOOST_AUTO_TEST_CASE(fast_never_invents_an_answer_when_the_exact_fallback_fails) {
    const std::uint64_t seed = alhazen_test::test_seed("fast_never_invents_an_answer", 0xfa11);
    std::size_t threw = 0, answered = 0;
    for (datasets::Family f : datasets::all_families()) {
        for (int i = 0; i < 12; ++i) {
            const DoubleQuery dq = datasets::make_case(f, seed, static_cast<std::uint64_t>(i));
            const FastResult ref = solve_fast(dq);
            bool failed = false;
            FastResult got;
            {
                core::BudgetLimitsForTest tiny(1, 1);
                try {
                    got = solve_fast(dq);
                } catch (const std::exception&) {
                    failed = true;
                }
            }
            if (failed) {
                ++threw;
                continue;
            }
            ++answered;
            BOOST_TEST_INFO("family " << datasets::family_name(f) << " case " << i);
            BOOST_TEST(static_cast<int>(got.classification.status) == static_cast<int>(ref.classification.status));
            BOOST_TEST(got.classification.flags.bits == ref.classification.flags.bits);
            BOOST_TEST(std::memcmp(got.n.data(), ref.n.data(), sizeof ref.n) == 0);
        }
    }
    std::printf("fast under a 1-byte exact budget: %zu answered as without it, %zu threw\n", answered, threw);
    BOOST_TEST(threw > 0u);     // some inputs do need the exact fallback ...
    BOOST_TEST(answered > 0u);  // ... and most do not
}
#endif

// The fast path's N is finite for binary64 inputs (a visible N has N_x -
// C_x <= max(S_x - C_x, L_x - C_x), so |N_i| <= DBL_MAX), even at the top of
// the range: S and L at DBL_MAX.
BOOST_AUTO_TEST_CASE(fast_n_is_finite_at_the_top_of_the_range) {
    DoubleQuery q;
    q.s = {DBL_MAX, 0x1.fp+1023, 0.0};
    q.l = {DBL_MAX, 0.0, 0x1.fp+1023};
    q.center = {0x1p+1023, 0x1p+1022, 0x1p+1022};
    q.radius = 0x1p+1021;
    const Result e = solve_exact(to_query(q));
    BOOST_TEST_REQUIRE(static_cast<int>(e.classification.status) == static_cast<int>(Status::reflects));
    const FastResult f = solve_fast(q);
    for (int i = 0; i < 3; ++i) {
        BOOST_TEST(std::isfinite(f.n[i]));
        BOOST_TEST(std::isfinite(e.n[i]));
        BOOST_TEST(ulp_distance(f.n[i], e.n[i]) <= 1);
    }
}

BOOST_AUTO_TEST_CASE(seed_method_reproduces_its_documented_gaps) {
    // S = (2,0,0), L = (0,2,0): N = (sqrt2/2, sqrt2/2, 0); the seed finds it (Ferrari, no polish).
    DoubleQuery q;
    q.s = {2.0, 0.0, 0.0};
    q.l = {0.0, 2.0, 0.0};
    paths::SeedResult r = paths::solve_seed(q);
    BOOST_TEST(r.found);
    BOOST_TEST(std::fabs(r.n[0] - 0x1.6a09e667f3bcdp-1) < 1e-12);
    BOOST_TEST(std::fabs(r.n[1] - 0x1.6a09e667f3bcdp-1) < 1e-12);
    // Shadowed S = (3,0,0), L = (-2,1/2,0) (docs/derivation.md §3.2): the seed's rule accepts an invisible root.
    q.s = {3.0, 0.0, 0.0};
    q.l = {-2.0, 0.5, 0.0};
    BOOST_TEST(static_cast<int>(classify(to_query(q)).status) == static_cast<int>(Status::shadowed));
    r = paths::solve_seed(q);
    BOOST_TEST(r.found);
    // Ferrari's roots of a quartic with known roots 1, 2, 3, 4: (y-1)(y-2)(y-3)(y-4).
    const double coef[5] = {24, -50, 35, -10, 1};
    double roots[4];
    const int n = paths::seed_quartic_roots(coef, roots);
    BOOST_TEST_REQUIRE(n == 4);
    std::sort(roots, roots + 4);
    for (int i = 0; i < 4; ++i) BOOST_TEST(std::fabs(roots[i] - (i + 1)) < 1e-9);
}
