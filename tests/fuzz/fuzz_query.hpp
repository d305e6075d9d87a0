// The query decoding shared by the solver fuzz targets (fuzz_solve, fuzz_fast_certified;
// docs/hardening.md, "Fuzzing"): every byte string is a valid binary64 query, so no input is
// wasted.  Each coordinate reads a tag byte and a payload; tag % 4 selects
//   0: a small integer in [-8, 8]                       (1 byte)
//   1: a small dyadic m 2^e, |m| < 128, e in [-8, 7]    (2 bytes)
//   2: a raw binary64 (8 bytes; NaN and infinities become 0)
//   3: a 16-bit mantissa times 2^e, e anywhere in the binary64 range, so products of
//      coordinates overflow and underflow in double    (3 bytes)
// Missing bytes read as 0.  Small integers and dyadics hit the degenerate cases (parallel, on
// the sphere, grazing, pole) often; raw doubles hit the extremes.  Also: an enclosure endpoint's
// text read back exactly, for the oracles.
#pragma once

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "alhazen/alhazen.hpp"
#include "fuzz/fuzz_common.hpp"

namespace alhazen_fuzz {

/// The fuzzer's bytes, read in order; past the end every byte reads as 0.
struct Bytes {
    const std::uint8_t* p;
    std::size_t n;
    std::size_t i = 0;
    std::uint8_t get() { return i < n ? p[i++] : 0; }
};

/// Returns the next coordinate (the tag scheme above); always finite.
inline double coordinate(Bytes& b) {
    const std::uint8_t tag = b.get();
    switch (tag % 4) {
        case 0: return static_cast<double>(static_cast<int>(b.get() % 17) - 8);
        case 1: {
            const int m = static_cast<int>(static_cast<std::int8_t>(b.get()));
            const int e = static_cast<int>(b.get() % 16) - 8;
            return std::ldexp(static_cast<double>(m), e);
        }
        case 2: {
            std::uint64_t u = 0;
            for (int k = 0; k < 8; ++k) u |= static_cast<std::uint64_t>(b.get()) << (8 * k);
            double d;
            std::memcpy(&d, &u, sizeof d);
            return std::isfinite(d) ? d : 0.0;
        }
        default: {
            const int m = static_cast<int>(static_cast<std::int16_t>(b.get() | (b.get() << 8)));
            const int e = static_cast<int>(b.get() % 255) * 8 - 1090;  // [-1090, 942]; |m| < 2^15
            return std::ldexp(static_cast<double>(m), e);
        }
    }
}

/// Returns the query S, L (and C, R when `with_sphere`; else the unit sphere) read from `b`.
inline alhazen::DoubleQuery query(Bytes& b, bool with_sphere) {
    alhazen::DoubleQuery dq;
    for (double& v : dq.s) v = coordinate(b);
    for (double& v : dq.l) v = coordinate(b);
    if (with_sphere) {
        for (double& v : dq.center) v = coordinate(b);
        dq.radius = coordinate(b);
    }
    return dq;
}

/// Returns the exact value of an enclosure endpoint's text: a hex float (read by MPFR at 4 bits
/// per digit, exactly: parse_number's input limit max_number_bits is meant for input fields, not
/// for output endpoints) or a rational/integer.  An unreadable text is an oracle failure.
inline mpq_class endpoint(const std::string& t, const char* target) {
    if (t.find('x') != std::string::npos || t.find('X') != std::string::npos) {
        mpfr_t f;
        mpfr_init2(f, static_cast<mpfr_prec_t>(4 * t.size() + 16));
        if (mpfr_set_str(f, t.c_str(), 0, MPFR_RNDN) != 0) fail(target, "endpoint is a hex float", t);
        mpq_class q;
        mpfr_get_q(q.get_mpq_t(), f);
        mpfr_clear(f);
        return q;
    }
    mpq_class q(t, 10);
    q.canonicalize();
    return q;
}

}  // namespace alhazen_fuzz
