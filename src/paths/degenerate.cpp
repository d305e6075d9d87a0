// alhazen paths — the certified path's facts about closed-form solutions:
// which coordinates are rational (their exact text, with GMP) and the
// modular proof that the others are irrational (see degenerate.hpp for the
// argument, docs/paths.md "Degenerate inputs in floating point").
#include "paths/degenerate.hpp"

#include <gmpxx.h>

#include <cstdint>
#include <cstring>

#include "core/exact_number.hpp"
#include "core/modular.hpp"
#include "core/number_text.hpp"
#include "paths/degenerate_int.hpp"
#include "paths/expansion.hpp"

namespace alhazen::paths {

namespace {

using u64 = std::uint64_t;

constexpr u64 big_primes[] = {2147483647u, 2147483629u, 2147483587u, 2147483579u, 2147483563u, 2147483549u,
                              2147483543u, 2147483497u, 2147483489u, 2147483477u, 2147483423u, 2147483399u,
                              2147483353u, 2147483323u, 2147483269u, 2147483249u};

// The residue of the dyadic value of v modulo the odd prime p.
u64 mod_of(double v, u64 p) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const int be = static_cast<int>((bits >> 52) & 0x7ff);
    u64 mant = bits & ((1ull << 52) - 1);
    int e = -1074;
    if (be != 0) {
        mant |= 1ull << 52;
        e = be - 1075;
    }
    const u64 m = mant % p;
    const u64 pw = e >= 0 ? core::powmod(2, static_cast<u64>(e), p) : core::powmod((p + 1) / 2, static_cast<u64>(-e), p);
    const u64 r = m * pw % p;
    return (bits >> 63) && r != 0 ? p - r : r;
}

// The pole's x = R^2 (1 + sqrt D)/(2A) from A, B < 0, R^2 in units of 2^2e:
// D = w / (B R^2), w = R^2 (A + B) + 2AB (degree 4: exact in 128 bits);
// rational iff the reduced |w| / |B R^2| is a quotient of perfect squares
// sn^2 / sd^2, then x = R^2 (sd + sn) / (2 A sd).  Returns false when not
// decided (w >= 0, i.e. D <= 0, or x beyond Q128's range).
bool pole_x(std::int64_t a, std::int64_t b, std::int64_t r2, bool& rational, Q128& x) noexcept {
    const i128 w = static_cast<i128>(r2) * (a + b) + 2 * static_cast<i128>(a) * b;
    const i128 br2 = static_cast<i128>(b) * r2;  // < 0
    if (!(w < 0) || a <= 0) return false;         // D > 0 needs w < 0
    const Q128 dq = q_make(w, br2);               // D in lowest terms, > 0
    const u128 sn = isqrt128(static_cast<u128>(dq.n)), sd = isqrt128(static_cast<u128>(dq.d));
    rational = sn * sn == static_cast<u128>(dq.n) && sd * sd == static_cast<u128>(dq.d);
    if (!rational) return true;
    x = q_mul(q_make(r2, 2 * static_cast<i128>(a)), q_make(static_cast<i128>(sd + sn), static_cast<i128>(sd)));
    return x.ok;
}

// closed_facts for small dyadic inputs (degenerate_int.hpp), in exact integer
// arithmetic; false when not decided here (not small, or an intermediate
// beyond Q128's range): the caller then runs the modular proof and GMP.
// In units of 2^e (IntQuery), with s = S-C, l = L-C, d = S-L:
//   parallel: N = C + R l / sqrt K, K = l.l: rational iff K is a perfect
//     square k^2 (K 2^2e is a rational square iff K is), then
//     N_i = (C_i k + R l_i) / k;
//   grazing: T_i = (L_i |d|^2 - (l.d) d_i) / |d|^2 (always rational);
//   pole: y0 = -R^2/(2B); D = 1 + 2A/R^2 + A/B = w / (B R^2),
//     w = R^2 (A + B) + 2AB; coordinates with s_i = 0 are C_i + y0 l_i
//     (rational); the others are irrational iff D is not a rational square
//     (x = R^2 (1 + sqrt D)/(2A) and s_i != 0), i.e. iff the reduced |w| / |B R^2|
//     is not a quotient of perfect squares; else N_i = C_i + x s_i + y0 l_i.
// Coordinates equal to an input (ClosedN::exact) are that input's endpoint.
bool closed_facts_int(const DoubleQuery& q, ClosedKind kind, const ClosedN& c, bool want_text, ClosedFacts& out) {
    IntQuery v;
    if (!int_query(q, v)) return false;
    std::int64_t s[3], l[3], d[3];
    for (int i = 0; i < 3; ++i) {
        s[i] = v.s[i] - v.c[i];
        l[i] = v.l[i] - v.c[i];
        d[i] = v.s[i] - v.l[i];
    }
    auto dot = [](const std::int64_t* a, const std::int64_t* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    std::array<Q128, 3> val;  // the rational coordinates (in units of 2^e), set where rational and not exact
    std::array<bool, 3> rational{};
    const double* input = kind == ClosedKind::grazing ? q.l.data() : q.center.data();
    switch (kind) {
        case ClosedKind::parallel: {
            const std::int64_t k2 = dot(l, l);
            const std::int64_t k = static_cast<std::int64_t>(isqrt128(static_cast<u128>(k2)));
            if (k == 0) return false;
            const bool square = k * k == k2;
            for (int i = 0; i < 3; ++i) {
                if (c.exact[i] || !square) continue;
                rational[i] = true;
                val[i] = q_make(static_cast<i128>(v.c[i]) * k + static_cast<i128>(v.r) * l[i], k);
            }
            break;
        }
        case ClosedKind::grazing: {
            const std::int64_t dd = dot(d, d), ld = dot(l, d);
            if (dd == 0) return false;
            for (int i = 0; i < 3; ++i) {
                if (c.exact[i]) continue;
                rational[i] = true;
                val[i] = q_make(static_cast<i128>(v.l[i]) * dd - static_cast<i128>(ld) * d[i], dd);
            }
            break;
        }
        case ClosedKind::pole: {
            const std::int64_t a = dot(s, s), b = dot(s, l), r2 = v.r * v.r;
            if (b >= 0 || a == 0) return false;
            const Q128 y0 = q_make(-static_cast<i128>(r2), 2 * static_cast<i128>(b));
            bool need_x = false;
            for (int i = 0; i < 3; ++i) need_x = need_x || (!c.exact[i] && s[i] != 0);
            Q128 x;
            bool x_rational = false;
            if (need_x && !pole_x(a, b, r2, x_rational, x)) return false;
            for (int i = 0; i < 3; ++i) {
                if (c.exact[i] || (s[i] != 0 && !x_rational)) continue;
                rational[i] = true;
                Q128 n = q_add(q_make(v.c[i], 1), q_mul(y0, q_make(l[i], 1)));
                if (s[i] != 0) n = q_add(n, q_mul(x, q_make(s[i], 1)));
                val[i] = n;
            }
            break;
        }
    }
    for (int i = 0; i < 3; ++i)
        if (rational[i] && !val[i].ok) return false;
    for (int i = 0; i < 3; ++i) {
        out.rational[i] = c.exact[i] || rational[i];
        if (!want_text) continue;
        if (c.exact[i]) {
            out.text[i] = core::double_endpoint(input[i]);
        } else if (rational[i]) {
            std::string t;
            if (!q_text(val[i], v.e, t)) return false;
            out.text[i] = Endpoint(std::move(t));
        }
    }
    return true;
}

}  // namespace

bool grazing_coordinate_is_zero(const DoubleQuery& q, int i) noexcept {
    if (IntQuery v; int_query(q, v)) {
        // In integers (degenerate_int.hpp): T_i |d|^2 = L_i |d|^2 - (l.d) d_i, degree 3, < 2^88.
        std::int64_t l[3], d[3];
        for (int k = 0; k < 3; ++k) {
            l[k] = v.l[k] - v.c[k];
            d[k] = v.s[k] - v.l[k];
        }
        const std::int64_t dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], ld = l[0] * d[0] + l[1] * d[1] + l[2] * d[2];
        return static_cast<i128>(v.l[i]) * dd - static_cast<i128>(ld) * d[i] == 0;
    }
    using E = Expansion<512>;
    bool in_range = std::fabs(q.l[i]) == 0.0 || (std::fabs(q.l[i]) >= 0x1p-280 && std::fabs(q.l[i]) <= 0x1p300);
    auto pair = [&in_range](double a, double b) {
        double e;
        const double h = two_sum(a, b, e);
        for (double v : {h, e})
            in_range = in_range && (v == 0.0 || (std::fabs(v) >= 0x1p-280 && std::fabs(v) <= 0x1p300));
        return exp_of_pair<512>(h, e);
    };
    E l[3], d[3];
    for (int k = 0; k < 3; ++k) {
        l[k] = pair(q.l[k], -q.center[k]);
        d[k] = pair(q.s[k], -q.l[k]);
    }
    if (!in_range) return false;
    E dd, ld;
    for (int k = 0; k < 3; ++k) {
        dd = exp_add<512>(dd, exp_mul<512>(d[k], d[k]));
        ld = exp_add<512>(ld, exp_mul<512>(l[k], d[k]));
    }
    const E v = exp_sub<512>(exp_scale<512>(dd, q.l[i]), exp_mul<512>(ld, d[i]));
    const USign sv = exp_sign(v);
    return sv.is(Sign::zero);
}

bool pole_coordinate_is_zero(const DoubleQuery& q, int i) noexcept {
    IntQuery v;
    if (!int_query(q, v)) return false;
    std::int64_t s[3], l[3];
    for (int k = 0; k < 3; ++k) {
        s[k] = v.s[k] - v.c[k];
        l[k] = v.l[k] - v.c[k];
    }
    const std::int64_t a = s[0] * s[0] + s[1] * s[1] + s[2] * s[2], b = s[0] * l[0] + s[1] * l[1] + s[2] * l[2],
                       r2 = v.r * v.r;
    if (b >= 0 || a == 0) return false;
    // N_i = C_i + x s_i + y0 l_i, y0 = -R^2/(2B); with s_i != 0 and x irrational N_i is irrational, not 0.
    Q128 n = q_add(q_make(v.c[i], 1), q_mul(q_make(-static_cast<i128>(r2), 2 * static_cast<i128>(b)), q_make(l[i], 1)));
    if (s[i] != 0) {
        bool rational = false;
        Q128 x;
        if (!pole_x(a, b, r2, rational, x) || !rational) return false;
        n = q_add(n, q_mul(x, q_make(s[i], 1)));
    }
    return n.ok && n.n == 0;
}

bool nonsquare_proved(const DoubleQuery& q, int which) noexcept {
    for (u64 p : big_primes) {
        u64 A = 0, B = 0, K = 0;
        for (int i = 0; i < 3; ++i) {
            const u64 c = mod_of(q.center[i], p);
            const u64 s = (mod_of(q.s[i], p) + p - c) % p, l = (mod_of(q.l[i], p) + p - c) % p;
            A = (A + s * s) % p;
            B = (B + s * l) % p;
            K = (K + l * l) % p;
        }
        u64 v = K;
        if (which == 1) {
            const u64 r = mod_of(q.radius, p), r2 = r * r % p;
            const u64 w = (r2 * ((A + B) % p) + 2 * (A * B % p)) % p;
            v = w * B % p;
        }
        if (v != 0 && core::powmod(v, (p - 1) / 2, p) == p - 1) return true;  // a non-residue
    }
    return false;
}

bool closed_facts(const DoubleQuery& q, ClosedKind kind, const ClosedN& c, bool want_text, ClosedFacts& out,
                  bool use_integers) {
    if (use_integers && closed_facts_int(q, kind, c, want_text, out)) return true;
    out = ClosedFacts{};
    auto point = [&](int i, const mpq_class& v) {
        out.rational[i] = true;
        if (want_text) out.text[i] = Endpoint(core::rational_text(v));
    };
    switch (kind) {
        case ClosedKind::parallel: {
            bool all_exact = c.exact[0] && c.exact[1] && c.exact[2];
            if (all_exact || nonsquare_proved(q, 0)) {
                for (int i = 0; i < 3; ++i)
                    if (c.exact[i]) point(i, mpq_class(q.center[i]));
                return true;
            }
            // K may be a square: then N = C + (R / sqrt K) l is rational (all points).
            mpq_class k = 0;
            mpq_class l[3];
            for (int i = 0; i < 3; ++i) {
                l[i] = mpq_class(q.l[i]) - mpq_class(q.center[i]);
                k += l[i] * l[i];
            }
            if (!mpz_perfect_square_p(k.get_num_mpz_t()) || !mpz_perfect_square_p(k.get_den_mpz_t())) return false;
            mpz_class rn, rd;
            mpz_sqrt(rn.get_mpz_t(), k.get_num_mpz_t());
            mpz_sqrt(rd.get_mpz_t(), k.get_den_mpz_t());
            mpq_class ratio = mpq_class(q.radius) * mpq_class(rd, rn);
            ratio.canonicalize();
            for (int i = 0; i < 3; ++i) point(i, mpq_class(mpq_class(q.center[i]) + ratio * l[i]));
            return true;
        }
        case ClosedKind::grazing: {
            // T = L + t (S - L), t = (K - B)/(A - 2B + K): rational.
            mpq_class A = 0, B = 0, K = 0;
            for (int i = 0; i < 3; ++i) {
                const mpq_class s = mpq_class(q.s[i]) - mpq_class(q.center[i]);
                const mpq_class l = mpq_class(q.l[i]) - mpq_class(q.center[i]);
                A += s * s;
                B += s * l;
                K += l * l;
            }
            const mpq_class t = (K - B) / (A - 2 * B + K);
            for (int i = 0; i < 3; ++i)
                point(i, c.exact[i] ? mpq_class(q.l[i])
                                    : mpq_class(mpq_class(q.l[i]) + t * (mpq_class(q.s[i]) - mpq_class(q.l[i]))));
            return true;
        }
        case ClosedKind::pole: {
            bool need_irr = false, need_y0 = false;
            for (int i = 0; i < 3; ++i) {
                if (c.exact[i]) continue;
                if (q.s[i] == q.center[i]) need_y0 = true;  // s_i = 0: C_i + y0 l_i, rational
                else need_irr = true;
            }
            const bool irrational = !need_irr || nonsquare_proved(q, 1);
            mpq_class y0, x;
            if (need_y0 || !irrational) {
                mpq_class A = 0, B = 0;
                for (int i = 0; i < 3; ++i) {
                    const mpq_class s = mpq_class(q.s[i]) - mpq_class(q.center[i]);
                    A += s * s;
                    B += s * (mpq_class(q.l[i]) - mpq_class(q.center[i]));
                }
                const mpq_class r(q.radius), r2 = r * r;
                y0 = -r2 / (2 * B);
                if (!irrational) {
                    // D = 1 + 2A/R^2 + A/B may be a rational square: then x and N are rational.
                    mpq_class d = 1 + 2 * A / r2 + A / B;
                    if (sgn(d) < 0 || !mpz_perfect_square_p(d.get_num_mpz_t()) || !mpz_perfect_square_p(d.get_den_mpz_t()))
                        return false;
                    mpz_class dn, dd;
                    mpz_sqrt(dn.get_mpz_t(), d.get_num_mpz_t());
                    mpz_sqrt(dd.get_mpz_t(), d.get_den_mpz_t());
                    x = r2 * (1 + mpq_class(dn, dd)) / (2 * A);
                }
            }
            for (int i = 0; i < 3; ++i) {
                const mpq_class li = mpq_class(q.l[i]) - mpq_class(q.center[i]);
                if (c.exact[i]) point(i, mpq_class(q.center[i]));
                else if (q.s[i] == q.center[i]) point(i, mpq_class(mpq_class(q.center[i]) + y0 * li));
                else if (!irrational)
                    point(i, mpq_class(mpq_class(q.center[i]) + x * (mpq_class(q.s[i]) - mpq_class(q.center[i])) + y0 * li));
            }
            return true;
        }
    }
    return false;
}

}  // namespace alhazen::paths
