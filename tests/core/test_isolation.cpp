// Real-root isolation (src/core/isolation.* — CGAL — and the fast,
// CGAL-free isolation_fast.* with root_approx.*), checked directly on
// polynomials whose roots are known by construction:
//   f = (q1 y - p1)(q2 y - p2)(y^2 - m)(y^2 + k)   (four real roots, two
//   rational, +-sqrt m; m not a square),
// against the known roots (exact comparisons: a rational root r lies in
// [lo, hi] iff lo <= r <= hi; sqrt m iff lo^2 <= m <= hi^2 on positive
// endpoints), against each other (every fast certified bracket holds the
// same root as exactly one CGAL interval), and against a root found here
// by bisection on exact signs at dyadic points, compared with MPFR's sqrt.
#define BOOST_TEST_MODULE core_isolation
#include <boost/test/unit_test.hpp>

#include <mpfr.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/exact_test_util.hpp"
#include "core/isolation.hpp"
#include "core/isolation_fast.hpp"
#include "core/root_approx.hpp"
#include "support/random.hpp"

namespace core = alhazen::core;
using core::ZPoly;
using exact_test::pow2;

namespace {

ZPoly times(const ZPoly& p, const ZPoly& q) {
    ZPoly r(p.size() + q.size() - 1);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
    return r;
}

int sign_of(const ZPoly& f, const mpq_class& t) {
    mpq_class acc = 0;
    for (std::size_t i = f.size(); i-- > 0;) acc = acc * t + mpq_class(f[i]);
    return sgn(acc);
}

// A known real root: rational, or +-sqrt(m).
struct Known {
    mpq_class r;      // the rational root (when !is_sqrt)
    long m = 0;       // root = sign * sqrt(m) when is_sqrt
    int sign = 1;
    bool is_sqrt = false;
    bool in(const mpq_class& lo, const mpq_class& hi) const {
        if (!is_sqrt) return lo <= r && r <= hi;
        // sign sqrt m in [lo, hi]
        auto le = [&](const mpq_class& t) {  // t <= sign sqrt m
            if (sign > 0) return sgn(t) <= 0 || t * t <= m;
            return sgn(t) < 0 && t * t >= m;
        };
        auto ge = [&](const mpq_class& t) {  // t >= sign sqrt m
            if (sign > 0) return sgn(t) > 0 && t * t >= m;
            return sgn(t) >= 0 || t * t <= m;
        };
        return le(lo) && ge(hi);
    }
};

struct Case {
    ZPoly f;
    std::vector<Known> roots;  // increasing order
};

Case make_case(std::mt19937_64& rng) {
    for (;;) {
        const long p1 = static_cast<long>(rng() % 41) - 20, q1 = 1 + static_cast<long>(rng() % 7);
        const long p2 = static_cast<long>(rng() % 41) - 20, q2 = 1 + static_cast<long>(rng() % 7);
        const long m = 2 + static_cast<long>(rng() % 60), k = 1 + static_cast<long>(rng() % 9);
        if (mpz_perfect_square_p(mpz_class(m).get_mpz_t())) continue;
        mpq_class r1(p1, q1), r2(p2, q2);
        r1.canonicalize();
        r2.canonicalize();
        if (r1 == r2) continue;
        Case c;
        c.f = times(times(times(ZPoly{-p1, q1}, ZPoly{-p2, q2}), ZPoly{-m, 0, 1}), ZPoly{k, 0, 1});
        Known a, b, s1, s2;
        a.r = r1;
        b.r = r2;
        s1.is_sqrt = s2.is_sqrt = true;
        s1.m = s2.m = m;
        s1.sign = -1;
        c.roots = {a, b, s1, s2};
        // Increasing order, decided exactly (a rational vs +-sqrt m by squares).
        auto value_lt = [](const Known& x, const Known& y) {
            auto lt_sqrt = [](const mpq_class& t, const Known& s) {  // t < s.sign sqrt m
                if (s.sign > 0) return sgn(t) < 0 || t * t < s.m;
                return sgn(t) < 0 && t * t > s.m;
            };
            if (!x.is_sqrt && !y.is_sqrt) return x.r < y.r;
            if (!x.is_sqrt) return lt_sqrt(x.r, y);
            if (!y.is_sqrt) return !lt_sqrt(y.r, x);  // y.r != x (irrational)
            return x.sign < y.sign;
        };
        std::sort(c.roots.begin(), c.roots.end(), value_lt);
        return c;
    }
}

// The number of known roots in [lo, hi].
int known_in(const Case& c, const mpq_class& lo, const mpq_class& hi) {
    int n = 0;
    for (const Known& k : c.roots) n += k.in(lo, hi);
    return n;
}

}  // namespace

BOOST_AUTO_TEST_CASE(cgal_isolation_against_known_roots) {
    std::mt19937_64 rng(alhazen_test::test_seed("isolation_cgal_known", 3));
    const long n = alhazen_test::iterations(80);
    for (long i = 0; i < n; ++i) {
        const Case c = make_case(rng);
        const std::vector<core::IsolatedRoot> iso = core::isolate_real_roots(c.f);
        BOOST_TEST_REQUIRE(iso.size() == 4u);
        for (std::size_t j = 0; j < iso.size(); ++j) {
            BOOST_TEST(c.roots[j].in(iso[j].lo, iso[j].hi));  // j-th root in the j-th interval
            BOOST_TEST(known_in(c, iso[j].lo, iso[j].hi) == 1);
            if (iso[j].exact) {
                BOOST_TEST(!c.roots[j].is_sqrt);
                BOOST_TEST(iso[j].lo == iso[j].hi);
            } else {
                BOOST_TEST(sign_of(c.f, iso[j].lo) * sign_of(c.f, iso[j].hi) < 0);
            }
        }
    }
}

// Every certified fast bracket holds exactly one known root, the same one
// as exactly one CGAL interval; sqrt m from a bracket by exact bisection
// agrees with MPFR's correctly rounded sqrt.
BOOST_AUTO_TEST_CASE(fast_brackets_against_cgal_and_bisection) {
    std::mt19937_64 rng(alhazen_test::test_seed("isolation_fast_vs_cgal", 13));
    const long n = alhazen_test::iterations(80);
    long certified = 0;
    for (long i = 0; i < n; ++i) {
        const Case c = make_case(rng);
        const std::vector<core::IsolatedRoot> iso = core::isolate_real_roots(c.f);
        std::vector<long> scales = core::root_scales(c.f);
        if (scales.empty()) scales.push_back(core::balancing_exponent(c.f));
        for (long sigma : scales) {
            for (double z : core::approximate_real_roots(c.f, sigma)) {
                core::RootBracket b;
                if (!core::certify_bracket(c.f, z, sigma, b)) continue;
                ++certified;
                BOOST_TEST(sign_of(c.f, b.lo) * sign_of(c.f, b.hi) < 0);
                BOOST_TEST(known_in(c, b.lo, b.hi) == 1);
                BOOST_TEST(core::one_root_in(c.f, b.lo, b.hi));
                int same = 0;
                for (std::size_t j = 0; j < iso.size(); ++j)
                    if (c.roots[j].in(b.lo, b.hi)) same += c.roots[j].in(iso[j].lo, iso[j].hi);
                BOOST_TEST(same == 1);
                // Bisection on exact signs to 200 bits, then MPFR's sqrt.
                mpq_class lo = b.lo, hi = b.hi;
                const int slo = sign_of(c.f, lo);
                while (hi - lo > pow2(-200)) {
                    const mpq_class mid = (lo + hi) / 2;
                    const int s = sign_of(c.f, mid);
                    if (s == 0) {
                        lo = hi = mid;
                        break;
                    }
                    (s == slo ? lo : hi) = mid;
                }
                for (const Known& k : c.roots) {
                    if (!k.is_sqrt || !k.in(b.lo, b.hi)) continue;
                    mpfr_t r;
                    mpfr_init2(r, 260);
                    mpfr_sqrt_ui(r, static_cast<unsigned long>(k.m), MPFR_RNDN);
                    if (k.sign < 0) mpfr_neg(r, r, MPFR_RNDN);
                    mpq_class rq;
                    mpfr_get_q(rq.get_mpq_t(), r);
                    mpfr_clear(r);
                    BOOST_TEST(abs(rq - (lo + hi) / 2) <= pow2(-199));
                }
            }
        }
    }
    BOOST_TEST(certified > n);  // most roots certified on the fast path
}

// Two roots 2^-120 apart look identical in double: cluster_brackets
// separates them (each bracket holds exactly one known root), and one_root_in
// refuses an interval holding both.  The centre (1/3 rounded to double) is
// not itself a root (a centre at a root is reported as that exact root alone).
BOOST_AUTO_TEST_CASE(clusters_separated_by_exact_shifts) {
    const mpz_class q = mpz_class(1) << 120;
    // (3y - 1)(3q y - (q + 3))(y^2 - 3): roots 1/3, 1/3 + 2^-120, +-sqrt 3.
    const ZPoly f = times(times(ZPoly{-1, 3}, ZPoly{-(q + 3), 3 * q}), ZPoly{-3, 0, 1});
    const mpq_class r1(1, 3), r2 = r1 + pow2(-120);
    BOOST_TEST(!core::one_root_in(f, mpq_class(1, 4), mpq_class(1, 2)));
    BOOST_TEST(core::one_root_in(f, mpq_class(3, 2), mpq_class(2)));
    int got1 = 0, got2 = 0;
    for (const core::RootBracket& b : core::cluster_brackets(f, 1.0 / 3.0, 0)) {
        const bool h1 = b.lo <= r1 && r1 <= b.hi, h2 = b.lo <= r2 && r2 <= b.hi;
        BOOST_TEST(h1 != h2);  // exactly one of the cluster's roots
        if (!b.exact) BOOST_TEST(sign_of(f, b.lo) * sign_of(f, b.hi) < 0);
        got1 += h1;
        got2 += h2;
    }
    BOOST_TEST(got1 == 1);
    BOOST_TEST(got2 == 1);
}
