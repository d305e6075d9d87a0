// libFuzzer target: the fast path against the certified path at volume (docs/hardening.md,
// "Fuzzing"), on generic binary64 geometry: full 53-bit mantissas with exponents in
// [-24, 24], so that nearly every input stays in the floating-point filters and an execution
// costs microseconds.  fuzz_fast_certified covers the whole input space (small integers and
// dyadics that hit the degenerate cases, exponents over the whole binary64 range) with the
// heavier independent checks; this target runs the same comparison thousands of times more.
//
// Input decoding (every byte string is a valid query): byte 0's bit 7 says a sphere is given;
// then S, L (C, R), each coordinate 8 bytes read as a binary64 bit pattern (missing bytes are 0)
// whose exponent is replaced by one in [-24, 24] (e mod 49 - 24; zero stays zero, NaN and
// infinities become 0; the radius is |value|, 0 becomes 1).
// Oracle (include/alhazen/paths.hpp and docs/paths.md, "Contracts"):
//   - fast's classification (status and every flag) equals certified's; on one input in 32
//     (chosen by a hash of its bytes, so a reproducer replays it) also classify()'s (GMP);
//   - when reflecting, every coordinate of fast's N is finite; where it equals certified's
//     correctly rounded coordinate, certified's enclosure is ordered, at most 2^-64 wide and
//     meets the set of reals rounding to it (compared exactly in MPFR); where it differs, it is
//     within ulp + 2^-89 (|C_i| + R + |S-C|_1 + |L-C|_1) of it (fast's documented bound plus
//     the half ulp between N and RN(N); compared in GMP rationals).
// Any exception is a failure: the inputs satisfy every precondition.
#include <gmpxx.h>
#include <mpfr.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "alhazen/alhazen.hpp"
#include "fuzz/fuzz_common.hpp"
#include "fuzz/fuzz_query.hpp"

namespace {

using namespace alhazen;

#define CHECK(cond)                                                             \
    do {                                                                        \
        if (!(cond)) alhazen_fuzz::fail("fuzz_fast_certified_volume", #cond); \
    } while (0)

// The next coordinate: 8 bytes as a binary64 pattern, exponent moved into [-24, 24].
double generic_coordinate(alhazen_fuzz::Bytes& b) {
    std::uint64_t u = 0;
    for (int k = 0; k < 8; ++k) u |= static_cast<std::uint64_t>(b.get()) << (8 * k);
    double d;
    std::memcpy(&d, &u, sizeof d);
    if (!std::isfinite(d) || d == 0) return 0.0;
    int e = 0;
    const double m = std::frexp(d, &e);  // |m| in [0.5, 1), exact
    return std::ldexp(m, static_cast<int>(static_cast<unsigned>(e + 1100) % 49u) - 24);
}

mpq_class ulp_above(double x) {
    const double a = std::fabs(x);
    return mpq_class(std::nextafter(a, HUGE_VAL)) - mpq_class(a);
}

// An enclosure endpoint's text in `out`: hex floats and integers exactly (MPFR at 4 bits per
// digit); a rational p/q (the closed forms) rounded in direction `rnd` at 4096 bits, so that lo is
// rounded down and hi up and the comparisons below stay conservative in the right direction.
void endpoint(mpfr_t out, const std::string& t, mpfr_rnd_t rnd) {
    mpfr_init2(out, static_cast<mpfr_prec_t>(4 * t.size() + 16));
    if (t.find('/') == std::string::npos) {
        if (mpfr_set_str(out, t.c_str(), 0, MPFR_RNDN) != 0) alhazen_fuzz::fail("fuzz_fast_certified_volume", "endpoint", t);
        return;
    }
    mpq_class q(t, 10);
    q.canonicalize();
    mpfr_set_prec(out, 4096);
    mpfr_set_q(out, q.get_mpq_t(), rnd);
}

std::uint32_t hash(const std::uint8_t* p, std::size_t n) {
    std::uint32_t h = 2166136261u;
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 16777619u;
    return h;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    alhazen_fuzz::Bytes b{data, size};
    const bool with_sphere = (b.get() & 0x80) != 0;
    DoubleQuery dq;
    for (double& v : dq.s) v = generic_coordinate(b);
    for (double& v : dq.l) v = generic_coordinate(b);
    if (with_sphere) {
        for (double& v : dq.center) v = generic_coordinate(b);
        dq.radius = std::fabs(generic_coordinate(b));
        if (dq.radius == 0) dq.radius = 1;
    }
    const Query q = to_query(dq);
    const FastResult f = solve_fast(dq);
    const Result c = solve_certified(q);
    CHECK(f.classification.status == c.classification.status);
    CHECK(f.classification.flags == c.classification.flags);
    if (hash(data, size) % 32 == 0) {
        const Classification k = classify(q);
        CHECK(k.status == c.classification.status && k.flags == c.classification.flags);
    }
    if (c.classification.status != Status::reflects) return 0;
    mpfr_t lo, hi, mid, w;
    mpfr_init2(mid, 64);  // the midpoint of two adjacent doubles has <= 54 bits: exact
    for (int i = 0; i < 3; ++i) {
        CHECK(std::isfinite(f.n[i]));
        if (f.n[i] != c.n[i]) {
            mpq_class scale = abs(mpq_class(dq.radius));
            for (int j = 0; j < 3; ++j)
                scale += abs(mpq_class(dq.s[j]) - mpq_class(dq.center[j])) + abs(mpq_class(dq.l[j]) - mpq_class(dq.center[j]));
            const mpq_class fi(f.n[i]), ci(c.n[i]);
            const mpq_class ulp = std::fabs(f.n[i]) > std::fabs(c.n[i]) ? ulp_above(f.n[i]) : ulp_above(c.n[i]);
            const mpq_class bound = ulp + (abs(mpq_class(dq.center[i])) + scale) / (mpz_class(1) << 89);
            CHECK(abs(fi - ci) <= bound);
            continue;
        }
        endpoint(lo, c.enclosure[i].lo, MPFR_RNDD);
        endpoint(hi, c.enclosure[i].hi, MPFR_RNDU);
        CHECK(mpfr_lessequal_p(lo, hi));
        mpfr_init2(w, mpfr_get_prec(lo) > mpfr_get_prec(hi) ? mpfr_get_prec(lo) : mpfr_get_prec(hi));
        mpfr_sub(w, hi, lo, MPFR_RNDU);  // >= the width; <= 2^-64 iff the width is (2^-64 is representable)
        CHECK(mpfr_cmp_ui_2exp(w, 1, -64) <= 0);
        // Meets the rounding set of n_i: lo <= (n_i + next above)/2 and (n_i + next below)/2 <= hi.
        mpfr_set_d(mid, f.n[i], MPFR_RNDN);
        mpfr_add_d(mid, mid, std::nextafter(f.n[i], HUGE_VAL), MPFR_RNDN);
        mpfr_div_2ui(mid, mid, 1, MPFR_RNDN);
        CHECK(mpfr_lessequal_p(lo, mid));
        mpfr_set_d(mid, f.n[i], MPFR_RNDN);
        mpfr_add_d(mid, mid, std::nextafter(f.n[i], -HUGE_VAL), MPFR_RNDN);
        mpfr_div_2ui(mid, mid, 1, MPFR_RNDN);
        CHECK(mpfr_lessequal_p(mid, hi));
        mpfr_clears(lo, hi, w, static_cast<mpfr_ptr>(nullptr));
    }
    mpfr_clear(mid);
    return 0;
}
