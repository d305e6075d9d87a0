// Tests of the one binary64 text and ordering module (src/core/number_text.hpp),
// against independent oracles:
//  - hex_double / write_hex_double: equal to glibc's snprintf("%a") and read
//    back bit for bit by strtod, on random bit patterns and on ±0, the
//    smallest and largest subnormals, DBL_MIN, DBL_MAX, ±1; non-finite texts;
//  - shortest_decimal: read back bit for bit by strtod, and never longer than
//    the 17 significant digits of "%.17g";
//  - hex_dyadic (MPFR's "%Ra" form, the certified path's endpoints): equal to
//    mpfr_asprintf("%Ra") and read back exactly by mpfr_strtofr (values of
//    up to 120 bits) and by strtod (values of up to 53 bits);
//  - binary64_ordinal / binary64_order / ulp_distance: against stepping with
//    std::nextafter.
#define BOOST_TEST_MODULE paths_number_text
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/number_text.hpp"
#include "support/random.hpp"

using namespace alhazen::core;

namespace {

__extension__ typedef unsigned __int128 u128;

std::uint64_t bits(double d) {
    std::uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    return b;
}

double from_bits(std::uint64_t b) {
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
}

std::vector<double> sample_doubles() {
    std::vector<double> v = {0.0,     -0.0,     0x1p-1074, -0x1p-1074, 0x0.fffffffffffffp-1022, DBL_MIN, -DBL_MIN,
                             DBL_MAX, -DBL_MAX, 1.0,       -1.0,       0.1,                     0x1.8p+1, 1e300};
    std::mt19937_64 g(alhazen_test::test_seed("number_text", 0x7e47));
    const long n = alhazen_test::iterations(20000);
    for (long i = 0; i < n; ++i) {
        std::uint64_t b = g();
        if (i % 4 == 1) b &= 0x800fffffffffffffull;          // subnormals
        if (i % 4 == 2) b &= 0xfff0000000000000ull | (b & 0xff);  // few fraction bits
        const double d = from_bits(b);
        if (std::isfinite(d)) v.push_back(d);
    }
    return v;
}

}  // namespace

BOOST_AUTO_TEST_CASE(hex_double_is_glibc_a_and_round_trips) {
    long checked = 0;
    for (double d : sample_doubles()) {
        char ref[64];
        std::snprintf(ref, sizeof ref, "%a", d);
        const std::string h = hex_double(d);
        char buf[max_double_text];
        const std::string w(buf, write_hex_double(buf, d));
        BOOST_TEST(h == std::string(ref));
        BOOST_TEST(w == h);
        BOOST_TEST(h.size() <= max_double_text);
        BOOST_TEST(bits(std::strtod(h.c_str(), nullptr)) == bits(d), h);
        ++checked;
    }
    BOOST_TEST(checked > 1000);
    BOOST_TEST(hex_double(-0.0) == "-0x0p+0");
    BOOST_TEST(hex_double(0x1p-1074) == "0x0.0000000000001p-1022");
    BOOST_TEST(hex_double(DBL_MAX) == "0x1.fffffffffffffp+1023");
    BOOST_TEST(hex_double(INFINITY) == "Infinity");
    BOOST_TEST(hex_double(-INFINITY) == "-Infinity");
    BOOST_TEST(hex_double(std::nan("")) == "NaN");
}

BOOST_AUTO_TEST_CASE(shortest_decimal_round_trips) {
    for (double d : sample_doubles()) {
        const std::string s = shortest_decimal(d);
        char buf[max_double_text];
        BOOST_TEST(std::string(buf, write_shortest_decimal(buf, d)) == s);
        BOOST_TEST(bits(std::strtod(s.c_str(), nullptr)) == bits(d), s);
        char ref[64];
        std::snprintf(ref, sizeof ref, "%.17g", d);
        BOOST_TEST(s.size() <= std::strlen(ref) + 1, s << " vs " << ref);  // + 1: "e+" vs "e"
    }
    BOOST_TEST(shortest_decimal(-0.0) == "-0");
    BOOST_TEST(shortest_decimal(-INFINITY) == "-Infinity");
}

BOOST_AUTO_TEST_CASE(hex_dyadic_is_mpfr_ra_and_round_trips) {
    std::mt19937_64 g(alhazen_test::test_seed("hex_dyadic", 0xd1ad1c));
    const long n = alhazen_test::iterations(5000);
    mpfr_t x, y;
    mpfr_init2(x, 128);
    mpfr_init2(y, 128);
    for (long i = 0; i < n; ++i) {
        const int nbits = 1 + static_cast<int>(g() % 120);
        i128 k = static_cast<i128>(g() >> (nbits < 64 ? 64 - nbits : 0));
        if (nbits > 64) k = (k << (nbits - 64)) | static_cast<i128>(g() >> (128 - nbits));
        if (g() & 1) k = -k;
        const int e = static_cast<int>(g() % 2000) - 1000;
        // The exact value in MPFR (128 bits hold every k).
        const bool neg = k < 0;
        const u128 u = neg ? static_cast<u128>(-k) : static_cast<u128>(k);
        mpz_class m(static_cast<unsigned long>(static_cast<std::uint64_t>(u >> 64)));
        m = (m << 64) + mpz_class(static_cast<unsigned long>(static_cast<std::uint64_t>(u)));
        if (neg) m = -m;
        mpfr_set_z_2exp(x, m.get_mpz_t(), e, MPFR_RNDN);  // exact: |m| < 2^128
        char* ref = nullptr;
        mpfr_asprintf(&ref, "%Ra", x);
        const std::string h = hex_dyadic(k, e);
        BOOST_TEST(h == std::string(ref));
        mpfr_free_str(ref);
        char* end = nullptr;
        mpfr_strtofr(y, h.c_str(), &end, 0, MPFR_RNDN);
        BOOST_TEST(*end == '\0');
        BOOST_TEST(mpfr_equal_p(x, y) != 0, h);
        if (nbits <= 53 && e > -1000 && e < 900) {
            const double d = std::ldexp(static_cast<double>(static_cast<long long>(k)), e);
            BOOST_TEST(bits(std::strtod(h.c_str(), nullptr)) == bits(d), h);
        }
    }
    mpfr_clears(x, y, static_cast<mpfr_ptr>(nullptr));
    BOOST_TEST(hex_dyadic(0, 7) == "0x0p+0");
    BOOST_TEST(hex_dyadic(181, -8) == "0xb.5p-4");  // the non-normalised form: 181/256
    BOOST_TEST(hex_dyadic(-1, 0) == "-0x1p+0");
}

BOOST_AUTO_TEST_CASE(ordering_matches_nextafter) {
    // Walk up from -DBL_MAX's neighbourhood, through the subnormals and
    // zeros, to DBL_MAX's: each step of std::nextafter is one ordinal.
    const double starts[] = {-DBL_MAX, -1.0, -0x1p-1070, 0x1p-1074, 1.0, std::nextafter(DBL_MAX, 0.0)};
    for (double s : starts) {
        double x = s;
        for (int i = 0; i < 64 && !std::isinf(x); ++i) {  // +inf is the last value
            const double y = std::nextafter(x, INFINITY);
            if (x == 0.0 && y == 0.0) {  // -0 -> +0: the same value, order one apart
                BOOST_TEST(binary64_ordinal(x) == binary64_ordinal(y));
                BOOST_TEST(binary64_order(y) == binary64_order(x) + 1);
                BOOST_TEST(ulp_distance(x, y) == 0u);
            } else {
                BOOST_TEST(binary64_ordinal(y) == binary64_ordinal(x) + 1);
                BOOST_TEST(binary64_order(y) > binary64_order(x));
                if (std::isfinite(y)) BOOST_TEST(ulp_distance(x, y) == 1u);
            }
            x = y;
        }
    }
    BOOST_TEST(binary64_order(-0.0) == -1);
    BOOST_TEST(binary64_order(0.0) == 0);
    BOOST_TEST(binary64_order(-0x1p-1074) == -2);
    BOOST_TEST(binary64_ordinal(-0x1p-1074) == -1);
    BOOST_TEST(ulp_distance(-0x1p-1074, 0x1p-1074) == 2u);
    BOOST_TEST(ulp_distance(-DBL_MAX, DBL_MAX) == 2 * static_cast<std::uint64_t>(binary64_ordinal(DBL_MAX)));
    BOOST_TEST(ulp_distance(INFINITY, 1.0) == UINT64_MAX);
    BOOST_TEST(ulp_distance(1.0, std::nan("")) == UINT64_MAX);
}
