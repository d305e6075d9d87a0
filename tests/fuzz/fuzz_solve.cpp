// libFuzzer target: solve_certified against solve_exact on fuzzer-derived
// binary64 inputs (docs/hardening.md, "Fuzzing").
//
// Input decoding (every byte string is a valid query, so no input is
// wasted): byte 0 selects the options (bits = 1 + b0 % 48, so enclosures
// stay cheap; bit 6: want the algebraic description; bit 7: a sphere is
// given), then the query S, L (C, R) in fuzz_query.hpp's coordinate scheme.
//
// Oracle (the contract of solve_certified in include/alhazen/paths.hpp):
//   - same status and flags as solve_exact, and as classify();
//   - solve_fast's classification is the exact one (paths.hpp);
//   - when reflects: the same correctly rounded n (bitwise), the same
//     n_exact, and for each coordinate both enclosures have lo <= hi, width
//     <= 2^-bits, intersect each other (both contain N), and intersect the
//     rounding interval of n_i (N rounds to n_i); both boxes meet the
//     sphere: the exact interval range of |box - C|^2 contains R^2.
// Any exception is a failure: the inputs satisfy every precondition.
#include <gmpxx.h>
#include <mpfr.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "alhazen/alhazen.hpp"
#include "fuzz/fuzz_query.hpp"

namespace {

using namespace alhazen;
using alhazen_fuzz::endpoint;

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "fuzz_solve oracle failed: %s\n", what);
    std::abort();
}

#define CHECK(cond)               \
    do {                          \
        if (!(cond)) fail(#cond); \
    } while (0)

struct Iv {
    mpq_class lo, hi;
};

bool meets(const Iv& a, const Iv& b) { return a.lo <= b.hi && b.lo <= a.hi; }

// The set of reals that round to n (to nearest, ties to even; closed, so it
// over-approximates by the two tie points, which only weakens the check).
Iv rounding_interval(double n) {
    CHECK(std::isfinite(n));
    mpq_class v(n);
    mpq_class below = n == -DBL_MAX ? v - (mpq_class(DBL_MAX) - mpq_class(std::nextafter(DBL_MAX, 0.0)))
                                    : mpq_class(std::nextafter(n, -HUGE_VAL));
    mpq_class above = n == DBL_MAX ? v + (mpq_class(DBL_MAX) - mpq_class(std::nextafter(DBL_MAX, 0.0)))
                                   : mpq_class(std::nextafter(n, HUGE_VAL));
    return {(v + below) / 2, (v + above) / 2};
}

Iv square(const Iv& a) {
    mpq_class l2 = a.lo * a.lo, h2 = a.hi * a.hi;
    if (a.lo <= 0 && a.hi >= 0) return {mpq_class(0), l2 > h2 ? l2 : h2};
    return l2 < h2 ? Iv{l2, h2} : Iv{h2, l2};
}

void check_enclosures(const Result& r, const DoubleQuery& dq, int bits, Iv box[3]) {
    const mpq_class width = mpq_class(1) / (mpz_class(1) << static_cast<mp_bitcnt_t>(bits));
    Iv dist2{mpq_class(0), mpq_class(0)};
    for (int i = 0; i < 3; ++i) {
        Iv e{endpoint(r.enclosure[i].lo, "fuzz_solve"), endpoint(r.enclosure[i].hi, "fuzz_solve")};
        CHECK(e.lo <= e.hi);
        CHECK(e.hi - e.lo <= width);
        if (r.n_exact) CHECK(e.lo == e.hi);
        CHECK(meets(e, rounding_interval(r.n[i])));
        Iv d{e.lo - mpq_class(dq.center[i]), e.hi - mpq_class(dq.center[i])};
        Iv sq = square(d);
        dist2.lo += sq.lo;
        dist2.hi += sq.hi;
        box[i] = e;
    }
    const mpq_class r2 = mpq_class(dq.radius) * mpq_class(dq.radius);
    CHECK(dist2.lo <= r2 && r2 <= dist2.hi);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    alhazen_fuzz::Bytes b{data, size};
    const std::uint8_t opt_byte = b.get();
    SolveOptions opt;
    opt.bits = 1 + opt_byte % 48;
    opt.want_algebraic = (opt_byte & 0x40) != 0;
    const DoubleQuery dq = alhazen_fuzz::query(b, (opt_byte & 0x80) != 0);
    const Query q = to_query(dq);

    const Result e = solve_exact(q, opt);
    CertifiedStats stats;
    const Result c = solve_certified(q, opt, &stats);
    const Classification k = classify(q);
    const FastResult f = solve_fast(dq);

    CHECK(e.classification.status == c.classification.status);
    CHECK(e.classification.flags == c.classification.flags);
    CHECK(k.status == e.classification.status && k.flags == e.classification.flags);
    CHECK(f.classification.status == e.classification.status && f.classification.flags == e.classification.flags);
    CHECK(stats.queries == 1);
    if (e.classification.status != Status::reflects) return 0;

    CHECK(std::memcmp(e.n.data(), c.n.data(), sizeof(double) * 3) == 0);
    CHECK(e.n_exact == c.n_exact);
    CHECK(e.has_algebraic == c.has_algebraic);
    CHECK(e.has_algebraic == opt.want_algebraic);
    for (double v : f.n) CHECK(std::isfinite(v));
    Iv be[3], bc[3];
    check_enclosures(e, dq, opt.bits, be);
    check_enclosures(c, dq, opt.bits, bc);
    for (int i = 0; i < 3; ++i) CHECK(meets(be[i], bc[i]));
    return 0;
}
