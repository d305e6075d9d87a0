// libFuzzer target: the fast path against the certified path on fuzzer-derived
// binary64 inputs (docs/hardening.md, "Fuzzing"): cheap enough for volume (no
// exact solve unless the certified path needs one).
//
// Input decoding (every byte string is a valid query): byte 0's bit 7 says a
// sphere is given; then the query S, L (C, R) in fuzz_query.hpp's coordinate scheme.
// Oracle (include/alhazen/paths.hpp and docs/paths.md, "Contracts"):
//   - fast's classification (status and every flag) equals certified's, and
//     classify()'s (GMP) whenever the double filter declined or a flag is set
//     (the two paths share those stages, so they are checked independently);
//   - with a closed form (on the sphere, parallel, grazing, pole): fast's and
//     certified's N are solve_exact's bit for bit, and n_exact is the same;
//   - when reflecting, every coordinate of fast's N is finite and within
//     ulp + 2^-89 (|C_i| + R + |S-C|_1 + |L-C|_1) of certified's correctly
//     rounded coordinate (the fast bound ulp(RN N) + 2^-90 (...), plus the
//     half ulp between N and RN(N)); on generic inputs that is 1 ulp;
//   - when fast's coordinate equals certified's (correctly rounded), the
//     certified enclosure meets the set of reals rounding to it, and the
//     enclosure has lo <= hi and width <= 2^-64 (both contain N).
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
#include "paths/filters.hpp"

namespace {

using namespace alhazen;
using alhazen_fuzz::endpoint;

#define CHECK(cond)                                                      \
    do {                                                                 \
        if (!(cond)) alhazen_fuzz::fail("fuzz_fast_certified", #cond); \
    } while (0)

mpq_class ulp_above(double x) {
    const double a = std::fabs(x);
    return a >= DBL_MAX ? mpq_class(DBL_MAX) - mpq_class(std::nextafter(DBL_MAX, 0.0))
                        : mpq_class(std::nextafter(a, HUGE_VAL)) - mpq_class(a);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    alhazen_fuzz::Bytes b{data, size};
    const std::uint8_t opt_byte = b.get();
    const DoubleQuery dq = alhazen_fuzz::query(b, (opt_byte & 0x80) != 0);
    const Query q = to_query(dq);
    const FastResult f = solve_fast(dq);
    const Result c = solve_certified(q);
    CHECK(f.classification.status == c.classification.status);
    CHECK(f.classification.flags == c.classification.flags);
    // Both paths share the classification stages and the closed forms: where those answer
    // (the double filter declined, or a flag is set), check them against GMP independently.
    if (!paths::filter_classify(dq).is_certain() || !c.classification.flags.empty()) {
        const Classification k = classify(q);
        CHECK(k.status == c.classification.status && k.flags == c.classification.flags);
    }
    if (c.classification.status != Status::reflects) return 0;
    const Flags fl = c.classification.flags;
    if (fl.has(Flag::parallel) || fl.has(Flag::grazing) || fl.has(Flag::pole) || fl.has(Flag::receiver_on_sphere)) {
        SolveOptions noenc;
        noenc.want_enclosure = false;
        const Result e = solve_exact(q, noenc);
        CHECK(std::memcmp(e.n.data(), f.n.data(), sizeof(double) * 3) == 0);  // closed forms: the exact bits
        CHECK(std::memcmp(e.n.data(), c.n.data(), sizeof(double) * 3) == 0);
        CHECK(e.n_exact == c.n_exact);
    }
    mpq_class scale = abs(mpq_class(dq.radius));
    for (int i = 0; i < 3; ++i)
        scale += abs(mpq_class(dq.s[i]) - mpq_class(dq.center[i])) + abs(mpq_class(dq.l[i]) - mpq_class(dq.center[i]));
    const mpq_class width = mpq_class(1) / (mpz_class(1) << 64);
    for (int i = 0; i < 3; ++i) {
        CHECK(std::isfinite(f.n[i]));
        const mpq_class fi(f.n[i]), ci(c.n[i]);
        const mpq_class ulp = std::fabs(f.n[i]) > std::fabs(c.n[i]) ? ulp_above(f.n[i]) : ulp_above(c.n[i]);
        const mpq_class bound = ulp + (abs(mpq_class(dq.center[i])) + scale) / (mpz_class(1) << 89);
        CHECK(abs(fi - ci) <= bound);
        if (f.n[i] != c.n[i]) continue;
        const mpq_class lo = endpoint(c.enclosure[i].lo, "fuzz_fast_certified"), hi = endpoint(c.enclosure[i].hi, "fuzz_fast_certified");
        CHECK(lo <= hi);
        CHECK(hi - lo <= width);
        const mpq_class below = mpq_class(std::nextafter(f.n[i], -HUGE_VAL)), above = mpq_class(std::nextafter(f.n[i], HUGE_VAL));
        CHECK(lo <= (fi + above) / 2 && (fi + below) / 2 <= hi);  // meets the rounding set of n_i
    }
    return 0;
}
