// alhazen paths — a cheap exact proof that the quartic r has no rational
// root (docs/paths.md, "Irrationality certificate").
//
// The exact path reports a reflection point exactly (lo == hi, n_exact) iff
// the solution root y* of r is rational (then N is rational).  The certified
// path may give an interval answer only after proving y* irrational.
// Argument: with binary64 inputs every coordinate is a dyadic rational, and
// reduction modulo an odd prime p is a ring homomorphism Z[1/2] -> F_p.
// R^6 r(y) = c4 y^4 + ... + c0 has coefficients in Z[1/2]; if y* = P/Q in
// lowest terms, Q divides the leading coefficient of the integer polynomial
// 2^m R^6 r, so for a prime p with c4 != 0 mod p, P/Q mod p is a root of r
// mod p.  Hence a prime p with c4 != 0 mod p and no root of r mod p proves
// that r has no rational root (core/modular.hpp, shared with the exact
// path's filter in src/core/refinement.cpp).
// Modulo p with R invertible, r depends only on a = A/R^2, b = B/R^2,
// c = K/R^2 (A = |S-C|^2, B = (S-C).(L-C), K = |L-C|^2), and is linear in a:
//   r = a alpha(c, y) + beta(b, c, y),
//   alpha = 4c^2 y^4 - 4c y^3 + (1 - 4c) y^2 + 2y + 1,
//   beta  = -4c b^2 y^4 + 4b^2 y^3 + (2b + c) y^2 - 2b y - 1,
// so for each p <= 47 a table of p^3 bits "c4 != 0 and no root" is built once
// (for each (b, c): mark the a with a root, a = -beta/alpha, or all a when
// alpha = beta = 0).  A query then costs one lookup per prime.  (p = 3 is not
// used: r always has a root modulo 3.)  Residues are computed modulo
// M1 = 5*7*...*23 and M2 = 29*...*47 (both < 2^32, so products fit in 64
// bits) with a table of 2^e mod M for every binary64 exponent e; primes 53 to
// 131 are tried by direct evaluation only when all of those fail (about 1%).
#include "paths/irrationality.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/modular.hpp"
#include "paths/degenerate_int.hpp"
#include "paths/exact_classify.hpp"

namespace alhazen::paths {

namespace {

using u64 = std::uint64_t;

#if defined(__GNUC__) || defined(__clang__)
#define ALHAZEN_FORCE_INLINE inline __attribute__((always_inline))
#else
#define ALHAZEN_FORCE_INLINE inline
#endif

constexpr u64 M1 = 5ull * 7 * 11 * 13 * 17 * 19 * 23;  // 37182145
constexpr u64 M2 = 29ull * 31 * 37 * 41 * 43 * 47;     // 2756205443
constexpr unsigned P1[] = {5, 7, 11, 13, 17, 19, 23};
constexpr unsigned P2[] = {29, 31, 37, 41, 43, 47};
constexpr int emin = -1074, emax = 971;  // binary64 value = mant 2^e, e in [emin, emax]

using core::powmod;

struct Tables {
    std::vector<std::uint32_t> pow1, pow2;  // 2^e mod M1, M2 for e in [emin, emax]
    std::vector<std::vector<std::uint64_t>> bits;  // per prime of P1, P2: p^3 bits
    std::vector<std::vector<std::uint8_t>> inv;    // per prime: inverses mod p
    Tables() {
        pow1.resize(emax - emin + 1);
        pow2.resize(emax - emin + 1);
        for (int e = emin; e <= emax; ++e) {
            const u64 i1 = (M1 + 1) / 2, i2 = (M2 + 1) / 2;
            pow1[e - emin] = static_cast<std::uint32_t>(e >= 0 ? powmod(2, static_cast<u64>(e), M1) : powmod(i1, static_cast<u64>(-e), M1));
            pow2[e - emin] = static_cast<std::uint32_t>(e >= 0 ? powmod(2, static_cast<u64>(e), M2) : powmod(i2, static_cast<u64>(-e), M2));
        }
        for (unsigned p : P1) add_prime(p);
        for (unsigned p : P2) add_prime(p);
    }
    void add_prime(unsigned p) {
        std::vector<std::uint8_t> iv(p, 0);
        for (unsigned x = 1; x < p; ++x) iv[x] = static_cast<std::uint8_t>(powmod(x, p - 2, p));
        std::vector<std::uint64_t> tb((p * p * p + 63) / 64, 0);
        std::vector<char> has_root(p);
        for (unsigned b = 0; b < p; ++b)
            for (unsigned c = 0; c < p; ++c) {
                std::fill(has_root.begin(), has_root.end(), 0);
                bool all = false;
                for (unsigned y = 0; y < p && !all; ++y) {
                    const u64 y2 = y * y % p, y3 = y2 * y % p, y4 = y3 * y % p;
                    const u64 al = (4 * c * c % p * y4 + (p - 4 * c % p) * y3 + (1 + 4 * (p - c)) % p * y2 + 2 * y + 1) % p;
                    const u64 bb = b * b % p;
                    const u64 be = ((p - 4 * c * bb % p) * y4 + 4 * bb * y3 + (2 * b + c) % p * y2 + (p - 2 * b % p) * y + (p - 1)) % p;
                    if (al == 0) {
                        if (be == 0) all = true;
                    } else {
                        has_root[(p - be) % p * iv[al] % p] = 1;
                    }
                }
                for (unsigned a = 0; a < p; ++a) {
                    const u64 lc = 4 * c % p * ((a * c + p * p - b * b) % p) % p;
                    if (lc != 0 && !all && !has_root[a]) {
                        const unsigned idx = (a * p + b) * p + c;
                        tb[idx >> 6] |= 1ull << (idx & 63);
                    }
                }
            }
        bits.push_back(std::move(tb));
        inv.push_back(std::move(iv));
    }
};

const Tables& tables() {
    static const Tables t;  // thread-safe one-time construction
    return t;
}

// The binary64 v as mant * 2^e (mant < 2^53; mant = 0 for v = 0).
void decompose(double v, u64& mant, int& e, bool& neg) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    neg = (bits >> 63) != 0;
    const int be = static_cast<int>((bits >> 52) & 0x7ff);
    mant = bits & ((1ull << 52) - 1);
    if (be == 0) {
        e = emin;
    } else {
        mant |= 1ull << 52;
        e = be - 1075;
    }
}

template <u64 m>  // a compile-time modulus: % compiles to multiplications
u64 residue(double v, const std::vector<std::uint32_t>& pw) {
    u64 mant;
    int e;
    bool neg;
    decompose(v, mant, e, neg);
    if (mant == 0) return 0;
    const u64 r = ((mant % m) * pw[static_cast<std::size_t>(e - emin)]) % m;
    return (neg && r) ? m - r : r;
}

u64 residue_direct(double v, u64 p) {
    u64 mant;
    int e;
    bool neg;
    decompose(v, mant, e, neg);
    if (mant == 0) return 0;
    const u64 p2 = e >= 0 ? powmod(2, static_cast<u64>(e), p) : powmod((p + 1) / 2, static_cast<u64>(-e), p);
    const u64 r = ((mant % p) * p2) % p;
    return (neg && r) ? p - r : r;
}

// A, B, K, R^2 modulo m from the inputs' residues.
struct Inv4 {
    u64 A, B, K, R2;
};
template <class Res>
ALHAZEN_FORCE_INLINE Inv4 invariants(const DoubleQuery& q, u64 m, Res res) {
    u64 s[3], l[3];
    for (int i = 0; i < 3; ++i) {
        const u64 c = res(q.center[i]);
        s[i] = (res(q.s[i]) + m - c) % m;
        l[i] = (res(q.l[i]) + m - c) % m;
    }
    const u64 r = res(q.radius);
    Inv4 v;
    v.A = ((s[0] * s[0]) % m + (s[1] * s[1]) % m + (s[2] * s[2]) % m) % m;
    v.B = ((s[0] * l[0]) % m + (s[1] * l[1]) % m + (s[2] * l[2]) % m) % m;
    v.K = ((l[0] * l[0]) % m + (l[1] * l[1]) % m + (l[2] * l[2]) % m) % m;
    v.R2 = (r * r) % m;
    return v;
}

// Table lookup for prime number k of the tables (p = its value).
bool no_root_table(const Tables& t, std::size_t k, unsigned p, const Inv4& v) {
    const unsigned r2 = static_cast<unsigned>(v.R2 % p);
    if (r2 == 0) return false;
    const u64 iv = t.inv[k][r2];
    const u64 a = (v.A % p) * iv % p, b = (v.B % p) * iv % p, c = (v.K % p) * iv % p;
    const u64 idx = (a * p + b) * p + c;
    return (t.bits[k][idx >> 6] >> (idx & 63)) & 1u;
}

// The homogeneous coefficients c[0..4] of R^6 r modulo the prime p, and the invariants.
Inv4 quartic_mod(const DoubleQuery& q, u64 p, u64 c[5]) {
    const Inv4 v = invariants(q, p, [p](double x) { return residue_direct(x, p); });
    const u64 R4 = v.R2 * v.R2 % p, AK = v.A * v.K % p, D = (AK + p - v.B * v.B % p) % p;
    c[4] = 4 * (v.K * D % p) % p;
    c[3] = (p - 4 * (v.R2 * D % p) % p) % p;
    c[2] = (R4 * ((v.A + 2 * v.B + v.K) % p) % p + p - 4 * (v.R2 * AK % p) % p) % p;
    c[1] = 2 * (R4 * ((v.A + p - v.B) % p) % p) % p;
    c[0] = R4 * ((v.A + p - v.R2) % p) % p;
    return v;
}

// Direct test for a larger prime: homogeneous coefficients, root search.
bool no_root_direct(const DoubleQuery& q, u64 p) {
    u64 c[5];
    quartic_mod(q, p, c);
    return core::no_root_mod(c, 5, p);
}

}  // namespace

bool quartic_has_no_rational_root(const DoubleQuery& q) noexcept {
    const Tables& t = tables();
    const Inv4 v1 = invariants(q, M1, [&t](double x) { return residue<M1>(x, t.pow1); });
    std::size_t k = 0;
    for (unsigned p : P1)
        if (no_root_table(t, k++, p, v1)) return true;
    const Inv4 v2 = invariants(q, M2, [&t](double x) { return residue<M2>(x, t.pow2); });
    for (unsigned p : P2)
        if (no_root_table(t, k++, p, v2)) return true;
    for (unsigned p : core::small_primes)  // the primes above 47 (P1, P2 hold the rest)
        if (p > P2[sizeof P2 / sizeof P2[0] - 1] && no_root_direct(q, p)) return true;
    return false;
}

}  // namespace alhazen::paths

namespace alhazen::paths {

namespace {

// The homogeneous coefficients c[0..4] of R^6 r modulo the prime p from the
// integers V of q = V 2^e (degenerate_int.hpp): every coefficient is
// homogeneous of degree 6 in the inputs, so r's roots modulo p are those of
// the same polynomial in the V (2^-6e is a unit modulo the odd prime p).
Inv4 quartic_mod_int(const IntQuery& q, u64 p, u64 c[5]) {
    auto res = [p](std::int64_t x) {
        const std::int64_t m = x % static_cast<std::int64_t>(p);
        return static_cast<u64>(m < 0 ? m + static_cast<std::int64_t>(p) : m);
    };
    u64 s[3], l[3];
    for (int i = 0; i < 3; ++i) {
        s[i] = res(q.s[i] - q.c[i]);
        l[i] = res(q.l[i] - q.c[i]);
    }
    const u64 r = res(q.r);
    Inv4 v;
    v.A = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) % p;  // p < 2^8: no overflow
    v.B = (s[0] * l[0] + s[1] * l[1] + s[2] * l[2]) % p;
    v.K = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) % p;
    v.R2 = r * r % p;
    const u64 R4 = v.R2 * v.R2 % p, AK = v.A * v.K % p, D = (AK + p - v.B * v.B % p) % p;
    c[4] = 4 * (v.K * D % p) % p;
    c[3] = (p - 4 * (v.R2 * D % p) % p) % p;
    c[2] = (R4 * ((v.A + 2 * v.B + v.K) % p) % p + p - 4 * (v.R2 * AK % p) % p) % p;
    c[1] = 2 * (R4 * ((v.A + p - v.B) % p) % p) % p;
    c[0] = R4 * ((v.A + p - v.R2) % p) % p;
    return v;
}

}  // namespace

bool tangent_line_root_irrational(const DoubleQuery& q, bool use_integers) noexcept {
    IntQuery iq;
    const bool small = use_integers && int_query(q, iq);
    // G = 0 (classify_expansions: in integers for small inputs, a few hundred instructions).
    const Uncertain<FpClassification> cls = classify_expansions(q, use_integers);
    if (!cls.is_certain() || !cls.get_certain().tangent_line) return false;
    for (unsigned p : core::small_primes) {
        u64 c[5];
        const Inv4 v = small ? quartic_mod_int(iq, p, c) : quartic_mod(q, p, c);
        const u64 dd = (v.A + v.K + 2 * (p - v.B)) % p;  // |S - L|^2 = A - 2B + K
        if (dd == 0) continue;
        const u64 yt = (v.A + p - v.B) % p * powmod(dd, p - 2, p) % p;  // y_T = (A - B)/(A - 2B + K)
        u64 g[4];  // r = (y - y_T) g: synthetic division modulo p
        g[3] = c[4];
        g[2] = (c[3] + yt * g[3]) % p;
        g[1] = (c[2] + yt * g[2]) % p;
        g[0] = (c[1] + yt * g[1]) % p;
        if ((c[0] + yt * g[0]) % p != 0) return false;  // y_T is not a root: G != 0, nothing proved
        if (core::no_root_mod(g, 4, p)) return true;
    }
    return false;
}

}  // namespace alhazen::paths
