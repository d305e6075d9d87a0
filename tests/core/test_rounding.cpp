// Correct rounding decided exactly (src/core/rounding.*): ties to even,
// signed zeros, subnormals, overflow, against independent references
// (MPFR's correctly rounded conversions and sqrt, and integer rounding).
#define BOOST_TEST_MODULE core_rounding
#include <boost/test/unit_test.hpp>

#include <cfloat>
#include <cmath>
#include <random>

#include "core/exact_number.hpp"
#include "core/exact_test_util.hpp"
#include "core/rounding.hpp"
#include "support/random.hpp"

using alhazen::core::round_rational;
using exact_test::pow2;
using exact_test::same_double;

BOOST_AUTO_TEST_CASE(hand_ties_and_specials) {
    BOOST_TEST(same_double(round_rational(1 + pow2(-53)), 1.0));
    BOOST_TEST(same_double(round_rational(1 + 3 * pow2(-53)), 1.0 + 0x1p-51));
    BOOST_TEST(same_double(round_rational(-(1 + pow2(-53))), -1.0));
    BOOST_TEST(same_double(round_rational(1 + pow2(-53) + pow2(-500)), 1.0 + 0x1p-52));
    BOOST_TEST(same_double(round_rational(mpq_class(0)), 0.0));
    BOOST_TEST(same_double(round_rational(pow2(-1075)), 0.0));
    BOOST_TEST(same_double(round_rational(-pow2(-1075)), -0.0));
    BOOST_TEST(same_double(round_rational(3 * pow2(-1075)), 0x1p-1073));
    BOOST_TEST(same_double(round_rational(pow2(-1074)), 0x1p-1074));
    BOOST_TEST(same_double(round_rational(pow2(-2000)), 0.0));
    BOOST_TEST(same_double(round_rational(-pow2(-2000)), -0.0));
    BOOST_TEST(std::isinf(round_rational(pow2(1024) - pow2(970))));
    BOOST_TEST(same_double(round_rational(pow2(1024) - pow2(970) - pow2(-30)), DBL_MAX));
    BOOST_TEST(same_double(round_rational(-(pow2(1024) - pow2(970))), -HUGE_VAL));
    BOOST_TEST(same_double(round_rational(pow2(5000)), HUGE_VAL));
    BOOST_TEST(same_double(round_rational(mpq_class(1, 3)), 1.0 / 3.0));
    BOOST_TEST(same_double(round_rational(mpq_class(1, 10)), 0.1));
}

BOOST_AUTO_TEST_CASE(random_rationals_normal_range) {
    std::mt19937_64 rng(alhazen_test::test_seed("random_rationals_normal_range", 7));
    const long n = alhazen_test::iterations(3000);
    std::uniform_int_distribution<long> e(-1000, 1000);
    gmp_randclass gr(gmp_randinit_default);
    gr.seed(static_cast<unsigned long>(rng()));
    mpfr_t ref;
    mpfr_init2(ref, 53);
    for (long i = 0; i < n; ++i) {
        mpz_class p = gr.get_z_bits(1 + rng() % 120), q = gr.get_z_bits(1 + rng() % 120) + 1;
        mpq_class v(p, q);
        v.canonicalize();
        if (sgn(v) == 0) continue;
        v *= pow2(e(rng));
        if (rng() & 1) v = -v;
        if (i % 5 == 0) {  // force exact midpoints: a 54-bit odd mantissa
            mpz_class m = gr.get_z_bits(53);
            mpz_setbit(m.get_mpz_t(), 53);
            mpz_setbit(m.get_mpz_t(), 0);
            v = mpq_class(m) * pow2(e(rng) - 53);
        }
        // Reference: MPFR's correctly rounded conversion at 53 bits (normal range).
        mpfr_set_q(ref, v.get_mpq_t(), MPFR_RNDN);
        double expect = mpfr_get_d(ref, MPFR_RNDN);
        BOOST_TEST(same_double(round_rational(v), expect), "v = " << v.get_str());
    }
    mpfr_clear(ref);
}

BOOST_AUTO_TEST_CASE(random_subnormals) {
    // Reference: RN(v) = 2^-1074 * (v 2^1074 rounded to the nearest integer, ties to even).
    std::mt19937_64 rng(alhazen_test::test_seed("random_subnormals", 11));
    const long n = alhazen_test::iterations(2000);
    gmp_randclass gr(gmp_randinit_default);
    gr.seed(static_cast<unsigned long>(rng()));
    for (long i = 0; i < n; ++i) {
        mpz_class p = gr.get_z_bits(52 + rng() % 10);
        mpz_class q = mpz_class(1) << static_cast<mp_bitcnt_t>(rng() % 4);  // 1, 2, 4, 8: many ties
        if (i % 3 == 0) q = gr.get_z_bits(30) + 1;
        mpq_class t(p, q);  // t = v 2^1074
        t.canonicalize();
        mpz_class fl;
        mpz_fdiv_q(fl.get_mpz_t(), t.get_num_mpz_t(), t.get_den_mpz_t());
        mpq_class frac = t - fl;
        mpz_class k = fl;
        if (frac > mpq_class(1, 2) || (frac == mpq_class(1, 2) && mpz_odd_p(fl.get_mpz_t()))) k += 1;
        double expect = std::ldexp(k.get_d(), -1074);  // exact: k < 2^53 or a power-of-two scale
        if (k >= (mpz_class(1) << 53)) continue;  // beyond the subnormal/low-normal range of this check
        bool neg = rng() & 1;
        mpq_class v = t * pow2(-1074);
        if (neg) v = -v, expect = -expect;
        BOOST_TEST(same_double(round_rational(v), expect), "t = " << t.get_str());
    }
}

namespace {

// sqrt(k) 2^e, k a non-square integer: enclosed by MPFR, compared exactly.
class SqrtOracle final : public alhazen::core::CoordinateOracle {
public:
    SqrtOracle(unsigned long k, long e) : k_(k), e_(e) {}
    bool exact_value(mpq_class&) override { return false; }
    void enclose(long prec, mpfr_t lo, mpfr_t hi) override {
        mpfr_set_prec(lo, static_cast<mpfr_prec_t>(prec));
        mpfr_set_prec(hi, static_cast<mpfr_prec_t>(prec));
        mpfr_sqrt_ui(lo, k_, MPFR_RNDD);
        mpfr_sqrt_ui(hi, k_, MPFR_RNDU);
        mpfr_mul_2si(lo, lo, e_, MPFR_RNDD);
        mpfr_mul_2si(hi, hi, e_, MPFR_RNDU);
    }
    int sign_minus(const mpq_class& t) override {
        // sign(sqrt(k) 2^e - t) = sign(k 4^e - t^2) when t >= 0.
        if (sgn(t) < 0) return 1;
        mpq_class v = mpq_class(k_) * pow2(2 * e_);
        return cmp(v, t * t) > 0 ? 1 : (v == t * t ? 0 : -1);
    }

private:
    unsigned long k_;
    long e_;
};

}  // namespace

BOOST_AUTO_TEST_CASE(irrational_coordinates_against_mpfr_sqrt) {
    std::mt19937_64 rng(alhazen_test::test_seed("irrational_coordinates_against_mpfr_sqrt", 3));
    const long n = alhazen_test::iterations(1000);
    mpfr_t ref;
    mpfr_init2(ref, 53);
    for (long i = 0; i < n; ++i) {
        unsigned long k = 2 + rng() % 1000000;
        unsigned long r = static_cast<unsigned long>(std::sqrt(static_cast<double>(k)));
        if (r * r == k || (r + 1) * (r + 1) == k) continue;
        long e = static_cast<long>(rng() % 400) - 200;
        int bits = 1 + static_cast<int>(rng() % 300);
        SqrtOracle o(k, e);
        auto rc = alhazen::core::round_coordinate(o, bits);
        mpfr_sqrt_ui(ref, k, MPFR_RNDN);  // correctly rounded sqrt; scaling by 2^e is exact
        mpfr_mul_2si(ref, ref, e, MPFR_RNDN);
        BOOST_TEST(same_double(rc.n, mpfr_get_d(ref, MPFR_RNDN)));
        mpq_class lo = exact_test::endpoint(rc.enclosure.lo), hi = exact_test::endpoint(rc.enclosure.hi);
        mpq_class v2 = mpq_class(k) * pow2(2 * e);
        BOOST_TEST((lo * lo <= v2 && v2 <= hi * hi && sgn(lo) > 0));
        BOOST_TEST(hi - lo <= pow2(-bits));
        BOOST_TEST(!rc.exact);
    }
    mpfr_clear(ref);
}

BOOST_AUTO_TEST_CASE(hex_text_round_trip) {
    std::mt19937_64 rng(alhazen_test::test_seed("hex_text_round_trip", 5));
    gmp_randclass gr(gmp_randinit_default);
    gr.seed(static_cast<unsigned long>(rng()));
    mpfr_t x;
    mpfr_init2(x, 300);
    for (long i = 0; i < alhazen_test::iterations(2000); ++i) {
        mpz_class m = gr.get_z_bits(1 + rng() % 290);
        if (rng() & 1) m = -m;
        long e = static_cast<long>(rng() % 4000) - 2000;
        mpfr_set_z_2exp(x, m.get_mpz_t(), e, MPFR_RNDN);  // exact: |m| < 2^300
        std::string t = alhazen::core::hex_text(x);
        mpq_class back = exact_test::endpoint(t), want = mpq_class(m) * pow2(e);
        BOOST_TEST(back == want, t);
        if (sgn(m) != 0) BOOST_TEST(t.find("0x1") != std::string::npos, t);
        // The normalised form built here with GMP's own conversion: "0x1", the bits after the
        // leading 1 in hex digits (the last zero-padded), "p" and the binary exponent.
        if (sgn(m) != 0) {
            mpz_class a = abs(m);
            long ea = e;
            const mp_bitcnt_t tz = mpz_scan1(a.get_mpz_t(), 0);
            a >>= tz;
            ea += static_cast<long>(tz);
            const long nb = static_cast<long>(mpz_sizeinbase(a.get_mpz_t(), 2));
            std::string ref = std::string(sgn(m) < 0 ? "-" : "") + "0x1";
            if (nb > 1) {
                mpz_class f = a - (mpz_class(1) << static_cast<mp_bitcnt_t>(nb - 1));
                const long digits = (nb - 1 + 3) / 4;
                f <<= static_cast<mp_bitcnt_t>(4 * digits - (nb - 1));
                const std::string h = f.get_str(16);
                ref += "." + std::string(static_cast<std::size_t>(digits) - h.size(), '0') + h;
            }
            const long ex = ea + nb - 1;
            ref += "p" + std::string(ex >= 0 ? "+" : "") + std::to_string(ex);
            BOOST_TEST(t == ref);
        }
    }
    mpfr_set_zero(x, 1);
    BOOST_TEST(alhazen::core::hex_text(x) == "0x0p+0");
    mpfr_set_d(x, 0.75, MPFR_RNDN);
    BOOST_TEST(alhazen::core::hex_text(x) == "0x1.8p-1");
    mpfr_set_d(x, -3.0, MPFR_RNDN);
    BOOST_TEST(alhazen::core::hex_text(x) == "-0x1.8p+1");
    mpfr_clear(x);
}

// Enclosure endpoints are printed with about bits + 64 bits (plus the
// coordinate's exponent), not with the precision the rounding decision
// needed: every endpoint reads back as an input number (<= max_number_bits),
// the enclosure stays ordered and at most 2^-bits wide.  The first query
// needed ~4,100-bit endpoints before (found by fuzz_solve).
BOOST_AUTO_TEST_CASE(enclosure_endpoints_are_short_and_read_back) {
    const char* records[][10] = {
        {"0x1.ab36d48e1acf0p+1023", "0x1.c7b1f3cac7433p+1019", "0", "-0x1.1ccf385ebc8a0p+1023",
         "0x1.55c576d815726p+1023", "0x1.1eb2d66005835p+998", "0", "0", "0", "0x0.27b1f3cac7433p-1022"},
        {"3e300", "0", "0", "0", "3e300", "0", "0", "0", "0", "1e300"},
        {"2", "0", "0", "0", "2", "0", "0", "0", "0", "1"},
    };
    for (int bits : {1, 43, 64, 200}) {
        for (const auto& rec : records) {
            alhazen::Query q;
            alhazen::Number v[10];
            for (int k = 0; k < 10; ++k) {
                alhazen::NumberParse p = alhazen::parse_number(rec[k]);
                BOOST_REQUIRE(p.ok);
                v[k] = p.value;
            }
            q.s = {v[0], v[1], v[2]};
            q.l = {v[3], v[4], v[5]};
            q.center = {v[6], v[7], v[8]};
            q.radius = v[9];
            alhazen::SolveOptions opt;
            opt.bits = bits;
            const alhazen::Result r = alhazen::solve_exact(q, opt);
            BOOST_REQUIRE(r.classification.status == alhazen::Status::reflects);
            for (const auto& e : r.enclosure) {
                alhazen::NumberParse lo = alhazen::parse_number(e.lo.text()), hi = alhazen::parse_number(e.hi.text());
                BOOST_TEST_REQUIRE(lo.ok, e.lo.text().substr(0, 60) << ": " << lo.error);
                BOOST_TEST_REQUIRE(hi.ok, e.hi.text().substr(0, 60) << ": " << hi.error);
                mpq_class w = alhazen::core::to_mpq(hi.value) - alhazen::core::to_mpq(lo.value);
                BOOST_TEST(sgn(w) >= 0);
                BOOST_TEST(w <= pow2(-bits));
                // bits + 64 significant bits plus the exponent: a generous textual bound.
                BOOST_TEST(e.lo.text().size() < static_cast<std::size_t>((bits + 64 + 1030) / 4 + 16));
            }
        }
    }
}

namespace {

// A rational v the oracle does not reveal (exact_value false): enclosed by
// MPFR's directed conversions widened by an ulp, signs exact.  round_coordinate must find
// the rounding boundaries (and 0) exactly and then report v exactly.
class HiddenRational final : public alhazen::core::CoordinateOracle {
public:
    explicit HiddenRational(mpq_class v) : v_(std::move(v)) {}
    bool exact_value(mpq_class&) override { return false; }
    void enclose(long, mpfr_t lo, mpfr_t hi) override {
        // Never a point (one ulp outward), so only the exact tests can decide.
        mpfr_set_q(lo, v_.get_mpq_t(), MPFR_RNDD);
        mpfr_set_q(hi, v_.get_mpq_t(), MPFR_RNDU);
        mpfr_nextbelow(lo);
        mpfr_nextabove(hi);
    }
    int sign_minus(const mpq_class& t) override { return v_ > t ? 1 : (v_ == t ? 0 : -1); }

private:
    mpq_class v_;
};

}  // namespace

// Expected roundings by hand (ties to even; the boundary between -0 and
// -2^-1074 is -2^-1075, a tie that goes to -0).
BOOST_AUTO_TEST_CASE(hidden_boundaries_are_reported_exactly) {
    struct Case {
        mpq_class v;
        double n;
    };
    const Case cases[] = {{1 + pow2(-53), 1.0},
                          {1 + 3 * pow2(-53), 1.0 + 0x1p-51},
                          {mpq_class(0), 0.0},
                          {-pow2(-1075), -0.0},
                          {3 * pow2(-1075), 0x1p-1073},
                          {pow2(1024) - pow2(970), HUGE_VAL}};
    for (const Case& c : cases) {
        for (int bits : {1, 60, 500}) {
            HiddenRational o(c.v);
            const auto rc = alhazen::core::round_coordinate(o, bits);
            BOOST_TEST_INFO("v = " << c.v.get_str() << ", bits = " << bits);
            BOOST_TEST(same_double(rc.n, c.n));
            BOOST_TEST(rc.exact);
            BOOST_TEST(rc.enclosure.lo == rc.enclosure.hi);
            BOOST_TEST(exact_test::endpoint(rc.enclosure.lo) == c.v);
        }
    }
    // Not a boundary: rounded, not exact, enclosure of width <= 2^-bits around v.
    for (int bits : {1, 60, 500}) {
        const mpq_class v(1, 3);
        HiddenRational o(v);
        const auto rc = alhazen::core::round_coordinate(o, bits);
        BOOST_TEST(same_double(rc.n, 1.0 / 3.0));
        BOOST_TEST(!rc.exact);
        const mpq_class lo = exact_test::endpoint(rc.enclosure.lo), hi = exact_test::endpoint(rc.enclosure.hi);
        BOOST_TEST((lo <= v && v <= hi));
        BOOST_TEST(hi - lo <= pow2(-bits));
    }
}
