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
//
// How the oracle is computed (an execution must cost microseconds, not the milliseconds that
// GMP rationals and MPFR text parsing with ASan's allocator cost; the verdicts are the same):
//   - Enclosures in binary form (Endpoint::Form::hex_dyadic / dyadic_rational, the certified
//     path's common answer: the value (-1)^neg (hi 2^64 + lo) 2^e) are checked in exact integer
//     arithmetic on dyadics D = (-1)^s m 2^e, m < 2^128 (exact_dyadic.hpp):
//       * comparison (cmp): the signs first; then, for m, m' > 0, the top bit positions
//         t = bitlen(m) + e decide (m 2^e lies in [2^(t-1), 2^t)); when t = t', the exponents
//         differ by d = bitlen(m') - bitlen(m) <= 127 and m << d fits in 128 bits, so the
//         comparison of m << d with m' is exact;
//       * sum (add): aligned to the smaller exponent when both shifted magnitudes stay below
//         2^127 (then their sum is below 2^128: exact); otherwise `add` reports that it cannot,
//         and the coordinate is checked by the MPFR oracle below instead;
//       * the width test hi - lo <= 2^-64 is the exact sum hi + (-lo) compared with 1 2^-64;
//       * the rounding set of a finite double n is [(n- + n)/2, (n + n+)/2] (n-, n+ its
//         neighbours; +-infinity when n+ or n- is infinite, the half-way points then being
//         unbounded, as MPFR's sum was): n and n+ are dyadics of magnitude < 2^53 whose
//         exponents differ by at most one, so their sum is always exact here, and halving is
//         e - 1.
//     These are the same four comparisons as MPFR's (lo <= hi, width, both half-way points),
//     on the same exact values, so the verdict is the same.
//   - Endpoints in text form (closed forms "p/q", the exact path's MPFR text) and the rare sums
//     that do not align are checked exactly as before: MPFR at the text's own precision
//     (check_enclosure_mpfr).
//   - The text of binary endpoints is not parsed on every input: on the inputs chosen for
//     classify() (1 in 32) each endpoint's text() must denote exactly its binary value (read
//     back through alhazen_fuzz::endpoint: MPFR for hex, GMP for "p/q"), and a hex_dyadic text
//     must equal MPFR's "%Ra" of that value byte for byte.  (tests/paths/test_certified.cpp
//     checks hex_dyadic against MPFR on its own cases.)
//   - The bound check where fast's coordinate differs from certified's (about 1 coordinate in
//     1000) stays in GMP rationals: it is rare, so it costs nothing.
// Corpus: an execution in which either solve allocated GMP/MPFR memory (the library's own count,
// core::RecordBudget / last_record_usage: the exact classification, a closed form's exact
// rounding, the MPFR continuation or the exact path) is checked in full, but it is not kept in
// the corpus: its coverage counters are cleared (reject_input.cpp) and it returns -1 (what
// libFuzzer >= 15 does for -1; clang 14's libFuzzer ignores the value).  Such inputs are the
// domain of fuzz_fast_certified and fuzz_solve; kept, their mutants take the exact path too,
// and the corpus drifted to them (about 126 exec/s instead of thousands).  They still occur at
// their natural rate among the mutants of kept inputs, and are checked whenever they do; the
// target prints how many at exit.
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
#include "core/resources.hpp"
#include "fuzz/exact_dyadic.hpp"
#include "fuzz/fuzz_common.hpp"
#include "fuzz/fuzz_query.hpp"
#include "fuzz/reject_input.hpp"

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

using alhazen_fuzz::add;
using alhazen_fuzz::cmp;
using alhazen_fuzz::Dyadic;
using alhazen_fuzz::of_double;
using alhazen_fuzz::of_endpoint;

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

// The enclosure [lo, hi] of a coordinate whose correctly rounded value is n: ordered, at most
// 2^-64 wide, and meeting the set of reals that round to n; from the endpoints' text, in MPFR.
void check_enclosure_mpfr(const Enclosure& enc, double n) {
    mpfr_t lo, hi, mid, w;
    endpoint(lo, enc.lo.text(), MPFR_RNDD);
    endpoint(hi, enc.hi.text(), MPFR_RNDU);
    CHECK(mpfr_lessequal_p(lo, hi));
    mpfr_init2(w, mpfr_get_prec(lo) > mpfr_get_prec(hi) ? mpfr_get_prec(lo) : mpfr_get_prec(hi));
    mpfr_sub(w, hi, lo, MPFR_RNDU);  // >= the width; <= 2^-64 iff the width is (2^-64 is representable)
    CHECK(mpfr_cmp_ui_2exp(w, 1, -64) <= 0);
    // Meets the rounding set of n: lo <= (n + next above)/2 and (n + next below)/2 <= hi.
    mpfr_init2(mid, 64);  // the midpoint of two adjacent doubles has <= 54 bits: exact
    mpfr_set_d(mid, n, MPFR_RNDN);
    mpfr_add_d(mid, mid, std::nextafter(n, HUGE_VAL), MPFR_RNDN);
    mpfr_div_2ui(mid, mid, 1, MPFR_RNDN);
    CHECK(mpfr_lessequal_p(lo, mid));
    mpfr_set_d(mid, n, MPFR_RNDN);
    mpfr_add_d(mid, mid, std::nextafter(n, -HUGE_VAL), MPFR_RNDN);
    mpfr_div_2ui(mid, mid, 1, MPFR_RNDN);
    CHECK(mpfr_lessequal_p(mid, hi));
    mpfr_clears(lo, hi, mid, w, static_cast<mpfr_ptr>(nullptr));
}

// The same checks on binary endpoints, in exact integer arithmetic (header); falls back to
// check_enclosure_mpfr when the width's sum does not align.
void check_enclosure(const Enclosure& enc, double n) {
    if (enc.lo.form() == Endpoint::Form::text || enc.hi.form() == Endpoint::Form::text) {
        check_enclosure_mpfr(enc, n);
        return;
    }
    const Dyadic lo = of_endpoint(enc.lo), hi = of_endpoint(enc.hi);
    CHECK(cmp(lo, hi) <= 0);
    Dyadic minus_lo = lo, width;
    minus_lo.neg = !lo.neg;
    if (!add(hi, minus_lo, width)) {
        check_enclosure_mpfr(enc, n);
        return;
    }
    CHECK(cmp(width, Dyadic{false, 1, -64}) <= 0);
    const double up = std::nextafter(n, HUGE_VAL), down = std::nextafter(n, -HUGE_VAL);
    Dyadic mid;
    if (std::isfinite(up)) {  // else the half-way point is unbounded
        CHECK(add(of_double(n), of_double(up), mid));
        mid.e -= 1;
        CHECK(cmp(lo, mid) <= 0);
    }
    if (std::isfinite(down)) {
        CHECK(add(of_double(n), of_double(down), mid));
        mid.e -= 1;
        CHECK(cmp(mid, hi) <= 0);
    }
}

// A binary endpoint's text denotes its value exactly, and a hex_dyadic text is MPFR's "%Ra".
void check_endpoint_text(const Endpoint& p) {
    if (p.form() == Endpoint::Form::text) return;  // no binary value to compare with
    const std::string t = p.text();
    const Dyadic x = of_endpoint(p);
    mpz_class m(static_cast<unsigned long>(static_cast<std::uint64_t>(x.m >> 64)));
    m = (m << 64) + mpz_class(static_cast<unsigned long>(static_cast<std::uint64_t>(x.m)));
    if (x.neg) m = -m;
    mpq_class v(m);
    if (x.e >= 0)
        mpq_mul_2exp(v.get_mpq_t(), v.get_mpq_t(), static_cast<mp_bitcnt_t>(x.e));
    else
        mpq_div_2exp(v.get_mpq_t(), v.get_mpq_t(), static_cast<mp_bitcnt_t>(-x.e));
    CHECK(alhazen_fuzz::endpoint(t, "fuzz_fast_certified_volume") == v);
    if (p.form() != Endpoint::Form::hex_dyadic) return;
    mpfr_t f;
    mpfr_init2(f, 130);
    mpfr_set_z_2exp(f, m.get_mpz_t(), static_cast<mpfr_exp_t>(x.e), MPFR_RNDN);  // exact: |m| < 2^128
    char* ra = nullptr;
    CHECK(mpfr_asprintf(&ra, "%Ra", f) >= 0);
    const bool same = t == ra;
    mpfr_free_str(ra);
    mpfr_clear(f);
    CHECK(same);
}

std::uint32_t hash(const std::uint8_t* p, std::size_t n) {
    std::uint32_t h = 2166136261u;
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 16777619u;
    return h;
}

// Runs solve() as one record (an outermost core::RecordBudget) and adds the GMP/MPFR bytes it
// allocated (the library's work measure, core/resources.hpp) to `bytes`.
template <class Solve>
void run_record(Solve&& solve, std::uint64_t& bytes) {
    const core::RecordBudget scope;
    solve();
    bytes += core::last_record_usage().total_bytes;
}

// Executions, and those that allocated GMP/MPFR memory (not kept in the corpus), printed at exit.
std::uint64_t executions = 0, reached_gmp = 0;

void print_counts() {
    std::fprintf(stderr,
                 "fuzz_fast_certified_volume: %llu executions, %llu allocated GMP/MPFR memory (not kept in the corpus)\n",
                 static_cast<unsigned long long>(executions), static_cast<unsigned long long>(reached_gmp));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::atexit(print_counts);
    return 0;
}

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
    ++executions;
    const Query q = to_query(dq);
    // Each solve as its own record: its GMP/MPFR bytes tell whether it left floating point.
    std::uint64_t gmp_bytes = 0;
    FastResult f;
    Result c;
    run_record([&] { f = solve_fast(dq); }, gmp_bytes);
    run_record([&] { c = solve_certified(q); }, gmp_bytes);
    CHECK(f.classification.status == c.classification.status);
    CHECK(f.classification.flags == c.classification.flags);
    const bool sampled = hash(data, size) % 32 == 0;
    if (sampled) {
        const Classification k = classify(q);
        CHECK(k.status == c.classification.status && k.flags == c.classification.flags);
    }
    if (c.classification.status == Status::reflects) {
        for (int i = 0; i < 3; ++i) {
            CHECK(std::isfinite(f.n[i]));
            if (sampled) {
                check_endpoint_text(c.enclosure[i].lo);
                check_endpoint_text(c.enclosure[i].hi);
            }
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
            check_enclosure(c.enclosure[i], f.n[i]);
        }
    }
    if (gmp_bytes == 0) return 0;
    ++reached_gmp;
    alhazen_fuzz::reject_input();
    return -1;
}
