// Test support: interval checks of an ellipsoid answer's enclosure box in this suite's own MPFR
// intervals (support/mpfr_interval.hpp; no code of src/): with N in the box, q(N) - 1 (N on the
// surface), the tangential part (u + v) x n of the reflection law and u.n - v.n contain 0, u.n > 0
// (the light sees N; skipped with lit = false, for grazing answers where u.n = 0), and every width
// is <= 2^-bits (docs/ellipsoid.md, "Tests").  These are necessary conditions checked rigorously
// (each interval contains the exact value), the consistency of the enclosure with §1.
// Used by tests/ellipsoid/test_ellipsoid_reference.cpp and tests/datasets/test_ellipsoid_families.cpp.
#pragma once

#include <boost/test/unit_test.hpp>
#include <gmpxx.h>
#include <mpfr.h>

#include <array>
#include <string>

#include "alhazen/ellipsoid.hpp"
#include "support/exact_input.hpp"
#include "support/mpfr_interval.hpp"

namespace alhazen_test {

inline alhazen::Number num(const std::string& t) {
    alhazen::NumberParse p = alhazen::parse_number(t);
    BOOST_REQUIRE_MESSAGE(p.ok, t);
    return p.value;
}
// Exact value of a number's text: hexadecimal floats through MPFR (exact at 4 bits per digit;
// enclosure endpoints at 10,000 bits exceed parse_number's input limit), others parse_number.
inline mpq_class qv(const std::string& t) {
    if (t.find("0x") == std::string::npos) return alhazen_test::to_q(num(t));
    mpfr_t x;
    mpfr_init2(x, static_cast<mpfr_prec_t>(4 * t.size() + 64));
    BOOST_REQUIRE(mpfr_set_str(x, t.c_str(), 0, MPFR_RNDN) == 0);
    mpq_class q;
    mpfr_get_q(q.get_mpq_t(), x);
    mpfr_clear(x);
    return q;
}

inline void check_enclosure(const alhazen::EllipsoidQuery& q, const alhazen::Result& r, int bits, bool lit = true) {
    const mpfr_prec_t p = static_cast<mpfr_prec_t>(bits + 200);
    std::array<Ival, 3> n, u, v, nn;
    Ival lsq(p), ssq(p), qn(p);
    for (int i = 0; i < 3; ++i) {
        const mpq_class lo = qv(r.enclosure[i].lo), hi = qv(r.enclosure[i].hi);
        BOOST_TEST(lo <= hi);
        mpq_class w = hi - lo, bound(1);
        mpz_mul_2exp(bound.get_den_mpz_t(), bound.get_den_mpz_t(), static_cast<mp_bitcnt_t>(bits));
        BOOST_TEST(w <= bound, "width of N_" << i << " > 2^-" << bits);
        const mpq_class c = alhazen_test::to_q(q.center[i]);
        n[i] = Ival::from_q(lo - c, p);
        Ival h = Ival::from_q(hi - c, p);
        n[i] = Ival::from_endpoints(n[i].lo(), h.hi(), p);
        const mpq_class a = alhazen_test::to_q(q.axes[i]);
        const Ival d = alhazen_test::iv(1 / (a * a), p);
        nn[i] = d * n[i];
        qn = qn + nn[i] * n[i];
        u[i] = alhazen_test::iv(alhazen_test::to_q(q.l[i]) - c, p) - n[i];
        v[i] = alhazen_test::iv(alhazen_test::to_q(q.s[i]) - c, p) - n[i];
        lsq = lsq + sqr(u[i]);
        ssq = ssq + sqr(v[i]);
    }
    const Ival one = alhazen_test::iv(mpq_class(1), p);
    BOOST_TEST((qn - one).contains_zero(), "N off the surface: q(N) - 1 = " << (qn - one).str());
    const Ival rl = sqrt_nonneg(lsq), rs = sqrt_nonneg(ssq);
    Ival un(p), vn(p);
    for (int i = 0; i < 3; ++i) {
        u[i] = u[i] / rl;
        v[i] = v[i] / rs;
        un = un + u[i] * nn[i];
        vn = vn + v[i] * nn[i];
    }
    if (lit) BOOST_TEST(un.certainly_positive(), "the light does not see N: u.n = " << un.str());
    BOOST_TEST((un - vn).contains_zero(), "angles differ: u.n - v.n = " << (un - vn).str());
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const Ival cr = (u[j] + v[j]) * nn[k] - (u[k] + v[k]) * nn[j];
        BOOST_TEST(cr.contains_zero(), "(u+v) x n component " << i << " = " << cr.str());
        BOOST_TEST(cr.log2_width() < -bits + 40.0);
    }
}


}  // namespace alhazen_test
