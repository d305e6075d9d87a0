// The quartic r(y) and exact polynomial arithmetic (src/core/quartic.*,
// quartic_rz in predicates.*), checked two ways:
//   * r against the composition written here from the two conditions it
//     eliminates x from — |N|^2 = 1 with N = x s' + y l', and x = xnum/den —
//     i.e. den^2 r = a xnum^2 + 2b y xnum den + (c y^2 - 1) den^2 evaluated at
//     rational points with exact mpq (so a wrong coefficient shows), and the
//     D-scaled integer form quartic_rz a positive multiple of it;
//   * r vanishing at a reflection point built by construction: N on the unit
//     sphere, S = N + t1 d1, L = N + t2 d2 with d2 the mirror image of d1
//     about the normal N (the law of reflection by construction), so the
//     exact y* of N = x s + y l is a root of r and xnum/den gives x*.
// Polynomial arithmetic against products of factors written by hand.
#define BOOST_TEST_MODULE core_quartic
#include <boost/test/unit_test.hpp>

#include <array>
#include <random>

#include "core/exact_test_util.hpp"
#include "core/predicates.hpp"
#include "core/quartic.hpp"
#include "support/random.hpp"

namespace core = alhazen::core;
using core::QPoly;
using core::ZPoly;

namespace {

using V3 = std::array<mpq_class, 3>;

mpq_class dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

mpq_class value(const QPoly& p, const mpq_class& t) {
    mpq_class acc = 0;
    for (std::size_t i = p.size(); i-- > 0;) acc = acc * t + p[i];
    return acc;
}

mpq_class value(const ZPoly& p, const mpq_class& t) {
    mpq_class acc = 0;
    for (std::size_t i = p.size(); i-- > 0;) acc = acc * t + mpq_class(p[i]);
    return acc;
}

mpq_class small_rational(std::mt19937_64& rng, long range) {
    mpq_class v(static_cast<long>(rng() % static_cast<unsigned long>(2 * range + 1)) - range,
                1 + static_cast<long>(rng() % 9));
    v.canonicalize();
    return v;
}

// den^2 r(y) from the eliminated system (written here, not from src/core).
mpq_class composed(const mpq_class& a, const mpq_class& b, const mpq_class& c, const mpq_class& y) {
    const mpq_class xnum = 1 + y - 2 * c * y * y, den = 1 + 2 * b * y;
    return a * xnum * xnum + 2 * b * y * xnum * den + (c * y * y - 1) * den * den;
}

alhazen::Query query_of(const V3& s, const V3& l, const V3& ctr, const mpq_class& r) {
    alhazen::Query q;
    for (int i = 0; i < 3; ++i) {
        q.s[i] = exact_test::num(s[i]);
        q.l[i] = exact_test::num(l[i]);
        q.center[i] = exact_test::num(ctr[i]);
    }
    q.radius = exact_test::num(r);
    return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(r_is_the_eliminant_at_rational_points) {
    std::mt19937_64 rng(alhazen_test::test_seed("quartic_eliminant", 5));
    const long n = alhazen_test::iterations(200);
    for (long i = 0; i < n; ++i) {
        const mpq_class a = small_rational(rng, 20), b = small_rational(rng, 20), c = small_rational(rng, 20);
        const QPoly r = core::quartic_r(a, b, c);
        BOOST_TEST(r.size() <= 5u);
        for (int k = 0; k < 6; ++k) {
            const mpq_class y = small_rational(rng, 50);
            BOOST_TEST(value(r, y) == composed(a, b, c, y), "a=" << a << " b=" << b << " c=" << c << " y=" << y);
        }
        // The selection polynomials at a point, written from their definitions.
        const mpq_class y = small_rational(rng, 50);
        BOOST_TEST(value(core::poly_xnum(c), y) == 1 + y - 2 * c * y * y);
        BOOST_TEST(value(core::poly_den(b), y) == 2 * b * y + 1);
        BOOST_TEST(value(core::poly_u(b, c), y) == (b - 1) + (c - b) * y);
        BOOST_TEST(value(core::poly_w(a, b, c), y) == (a - 1) + (a - b) * y - 2 * (a * c - b * b) * y * y);
    }
}

// quartic_rz from random queries (any centre and radius): a positive
// multiple of the eliminant at the unit-sphere invariants computed here.
BOOST_AUTO_TEST_CASE(integer_quartic_is_a_positive_multiple) {
    std::mt19937_64 rng(alhazen_test::test_seed("quartic_integer_form", 9));
    const long n = alhazen_test::iterations(150);
    long checked = 0;
    for (long i = 0; i < n; ++i) {
        V3 s, l, ctr;
        for (int k = 0; k < 3; ++k) {
            ctr[k] = small_rational(rng, 3);
            s[k] = small_rational(rng, 9);
            l[k] = small_rational(rng, 9);
        }
        mpq_class R = small_rational(rng, 4);
        if (sgn(R) <= 0) R = 1 - R;
        const V3 sp = {s[0] - ctr[0], s[1] - ctr[1], s[2] - ctr[2]}, lp = {l[0] - ctr[0], l[1] - ctr[1], l[2] - ctr[2]};
        const mpq_class R2 = R * R, a = dot(sp, sp) / R2, b = dot(sp, lp) / R2, c = dot(lp, lp) / R2;
        if (a * c - b * b == 0) continue;  // parallel input: r has lower degree (never sent to r)
        const core::Invariants v = core::make_invariants(query_of(s, l, ctr, R));
        const ZPoly rz = core::quartic_rz(v);
        BOOST_TEST(rz.size() == 5u);
        BOOST_TEST(sgn(rz.back()) > 0);
        mpq_class ratio = 0;
        for (int k = 0; k < 7; ++k) {
            const mpq_class y = small_rational(rng, 30);
            const mpq_class e = composed(a, b, c, y), z = value(rz, y);
            if (sgn(e) == 0) {
                BOOST_TEST(sgn(z) == 0);
                continue;
            }
            const mpq_class t = z / e;
            BOOST_TEST(sgn(t) > 0);
            if (sgn(ratio) == 0) ratio = t;
            BOOST_TEST(t == ratio);
        }
        ++checked;
    }
    BOOST_TEST(checked > n / 2);
}

// A reflection point by construction is a root of r, and x = xnum/den there.
BOOST_AUTO_TEST_CASE(reflection_points_by_construction_are_roots) {
    std::mt19937_64 rng(alhazen_test::test_seed("quartic_reflection_construction", 17));
    const long n = alhazen_test::iterations(150);
    long checked = 0;
    for (long i = 0; i < n; ++i) {
        // N on the unit sphere: inverse stereographic projection of (u, v).
        const mpq_class u = small_rational(rng, 6), w = small_rational(rng, 6), den = u * u + w * w + 1;
        const V3 N = {2 * u / den, 2 * w / den, (u * u + w * w - 1) / den};
        BOOST_TEST(dot(N, N) == 1);
        V3 d1 = {small_rational(rng, 5), small_rational(rng, 5), small_rational(rng, 5)};
        const mpq_class dn = dot(d1, N);
        if (sgn(dn) <= 0) continue;  // outgoing direction
        const V3 d2 = {2 * dn * N[0] - d1[0], 2 * dn * N[1] - d1[1], 2 * dn * N[2] - d1[2]};
        const mpq_class t1 = 1 + small_rational(rng, 4) * small_rational(rng, 4), t2 = 1 + small_rational(rng, 3) * small_rational(rng, 3);
        if (sgn(t1) <= 0 || sgn(t2) <= 0) continue;
        const V3 S = {N[0] + t1 * d1[0], N[1] + t1 * d1[1], N[2] + t1 * d1[2]};
        const V3 L = {N[0] + t2 * d2[0], N[1] + t2 * d2[1], N[2] + t2 * d2[2]};
        // N = x S + y L: the Gram system (S, L independent).
        const mpq_class A = dot(S, S), B = dot(S, L), K = dot(L, L), g = A * K - B * B;
        if (sgn(g) == 0) continue;
        const mpq_class ns = dot(N, S), nl = dot(N, L);
        const mpq_class x = (K * ns - B * nl) / g, y = (A * nl - B * ns) / g;
        // Coplanar by construction: the solution reproduces N exactly.
        BOOST_TEST((x * S[0] + y * L[0] == N[0] && x * S[1] + y * L[1] == N[1] && x * S[2] + y * L[2] == N[2]));
        BOOST_TEST(sgn(value(core::quartic_r(A, B, K), y)) == 0, "y* = " << y);
        const mpq_class dv = value(core::poly_den(B), y);
        if (sgn(dv) != 0) {
            BOOST_TEST(value(core::poly_xnum(K), y) / dv == x);
        }
        const V3 zero = {mpq_class(0), mpq_class(0), mpq_class(0)};
        const ZPoly rz = core::quartic_rz(core::make_invariants(query_of(S, L, zero, mpq_class(1))));
        BOOST_TEST(sgn(value(rz, y)) == 0);
        ++checked;
    }
    BOOST_TEST(checked > n / 4);
}

BOOST_AUTO_TEST_CASE(polynomial_arithmetic_against_hand_factors) {
    const QPoly y_minus_2 = {mpq_class(-2), mpq_class(1)}, y_minus_1 = {mpq_class(-1), mpq_class(1)},
                y_plus_3 = {mpq_class(3), mpq_class(1)};
    const QPoly p = core::mul(core::mul(y_minus_1, y_minus_2), y_minus_2);  // (y-1)(y-2)^2
    const QPoly q = core::mul(y_minus_2, y_plus_3);
    BOOST_TEST((core::gcd(p, q) == y_minus_2));
    BOOST_TEST((core::squarefree_part(p) == core::mul(y_minus_1, y_minus_2)));
    QPoly rem;
    BOOST_TEST((core::divide(p, y_minus_1, &rem) == core::mul(y_minus_2, y_minus_2)));
    BOOST_TEST(rem.empty());
    BOOST_TEST((core::derivative(QPoly{mpq_class(5), mpq_class(3), mpq_class(0), mpq_class(2)}) ==
                QPoly{mpq_class(3), mpq_class(0), mpq_class(6)}));
    // primitive: (1/2 - y/3) -> positive leading coefficient, content 1: 2y - 3.
    BOOST_TEST((core::primitive(QPoly{mpq_class(1, 2), mpq_class(-1, 3)}) == ZPoly{-3, 2}));
    // Exact signs: y^2 - 2 at 7/5 (49/25 < 2), at 3/2, and at the dyadics 182 2^-7
    // (33124 / 16384 > 2) and 181 2^-7 (32761 / 16384 < 2).
    const ZPoly f = {-2, 0, 1};
    BOOST_TEST(core::sign_at(f, mpq_class(7, 5)) == -1);
    BOOST_TEST(core::sign_at(f, mpq_class(3, 2)) == 1);
    BOOST_TEST(core::sign_at_dyadic(f, mpz_class(182), -7) == 1);
    BOOST_TEST(core::sign_at_dyadic(f, mpz_class(181), -7) == -1);
    BOOST_TEST(core::sign_at_dyadic(f, mpz_class(45), -5) == -1);  // 2025/1024 < 2
    BOOST_TEST(core::sign_at_dyadic(ZPoly{-4, 0, 1}, mpz_class(1), 1) == 0);
    // Square-free modulo a prime: y^2 - 2 yes; (y - 1)^2 never.
    BOOST_TEST(core::squarefree_mod(f, 101));
    BOOST_TEST(!core::squarefree_mod(ZPoly{1, -2, 1}, 101));
}
