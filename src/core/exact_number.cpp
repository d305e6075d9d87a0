// alhazen core — exact numbers (see exact_number.hpp for the derivation).
#include "core/exact_number.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace alhazen::core {

mpq_class to_mpq(const Number& n) {
    mpq_class v;
    if (n.is_double()) {
        double d = n.as_double();
        if (!std::isfinite(d)) throw std::invalid_argument("a Number holds a NaN or an infinity");
        mpq_set_d(v.get_mpq_t(), d);  // exact: a double is a dyadic rational
        return v;
    }
    std::string t = n.exact_text();
    if (v.set_str(t, 10) != 0) throw std::invalid_argument("malformed canonical rational '" + t + "'");
    if (v.get_den() == 0) throw std::invalid_argument("zero denominator in '" + t + "'");
    v.canonicalize();
    return v;
}

std::string rational_text(const mpq_class& v) { return v.get_str(10); }

namespace {

// The exact hexadecimal text of the finite nonzero z from its limbs.  z = 0.b_0 b_1 ... 2^E
// (b_0 = 1) in the limbs d[nl-1] (most significant) down to d[0] (bits past the precision 0);
// P = E - 1 is the exponent of b_0.  The lead digit holds b_0 .. b_(L-1) and the exponent
// written is P - L + 1: L = 1 for hex_text (lead digit 1), L = P - 4 floor(P/4) + 1 for
// MPFR's "%Ra" (exponent a multiple of 4).  The fraction digits are the nibbles from b_L
// through the last 1 bit (the last nibble zero-padded); none, and no point, when b_L .. are 0.
std::string limb_hex(mpfr_srcptr z, bool ra) {
    static_assert(GMP_NUMB_BITS == 64, "64-bit limbs");
    static const char hex[] = "0123456789abcdef";
    const mp_limb_t* d = static_cast<const mp_limb_t*>(mpfr_custom_get_significand(z));
    const long nl = (static_cast<long>(mpfr_get_prec(z)) + 63) / 64;
    // The 64 bits b_i .. b_(i+63) (0 past the significand), i < 64 nl.
    auto word = [&](long i) -> std::uint64_t {
        const long a = nl - 1 - i / 64, off = i % 64;
        std::uint64_t w = static_cast<std::uint64_t>(d[a]) << off;
        if (off != 0 && a > 0) w |= static_cast<std::uint64_t>(d[a - 1]) >> (64 - off);
        return w;
    };
    long last = 0;  // the index of the last 1 bit (b_0 = 1)
    for (long j = 0; j < nl; ++j)
        if (d[j] != 0) {
            last = (nl - 1 - j) * 64 + (63 - __builtin_ctzll(static_cast<unsigned long long>(d[j])));
            break;
        }
    const long P = static_cast<long>(mpfr_get_exp(z)) - 1;
    const long L = ra ? P - 4 * (P >= 0 ? P / 4 : -((-P + 3) / 4)) + 1 : 1;  // 1 to 4
    const long ex = P - L + 1;
    const long nd = last >= L ? (last - L) / 4 + 1 : 0;
    std::string out(static_cast<std::size_t>(nd + 32), '\0');
    char* o = &out[0];
    if (mpfr_signbit(z)) *o++ = '-';
    *o++ = '0';
    *o++ = 'x';
    *o++ = hex[static_cast<std::uint64_t>(d[nl - 1]) >> (64 - L)];
    if (nd > 0) {
        *o++ = '.';
        for (long k = 0; k < nd; k += 16) {
            std::uint64_t w = word(L + 4 * k);
            const long n = std::min(16L, nd - k);
            for (long j = 0; j < n; ++j, w <<= 4) *o++ = hex[w >> 60];
        }
    }
    *o++ = 'p';
    *o++ = ex < 0 ? '-' : '+';
    unsigned long u = static_cast<unsigned long>(ex < 0 ? -ex : ex);
    char tmp[24];
    int t = 0;
    do {
        tmp[t++] = static_cast<char>('0' + u % 10);
        u /= 10;
    } while (u);
    while (t) *o++ = tmp[--t];
    out.resize(static_cast<std::size_t>(o - out.data()));
    return out;
}

}  // namespace

std::string hex_text(const mpfr_t x) {
    if (!mpfr_number_p(x)) throw std::invalid_argument("hex_text of a non-finite value");
    if (mpfr_zero_p(x)) return "0x0p+0";
    return limb_hex(x, false);
}

std::string ra_text(mpfr_srcptr z) { return limb_hex(z, true); }

bool rational_sqrt(const mpq_class& d, mpq_class& root) {
    if (sgn(d) < 0) return false;
    if (sgn(d) == 0) {
        root = 0;
        return true;
    }
    if (!mpz_perfect_square_p(d.get_num_mpz_t()) || !mpz_perfect_square_p(d.get_den_mpz_t())) return false;
    mpz_class n, m;
    mpz_sqrt(n.get_mpz_t(), d.get_num_mpz_t());
    mpz_sqrt(m.get_mpz_t(), d.get_den_mpz_t());
    root = mpq_class(n, m);
    root.canonicalize();
    return true;
}

int quad_sign(const Quad& v, const mpq_class& d) {
    int sp = sgn(v.p);
    int sq = (sgn(d) == 0) ? 0 : sgn(v.q);
    if (sq == 0) return sp;
    if (sp == 0 || sp == sq) return sq;
    // Opposite signs: compare p^2 with q^2 d.
    mpq_class lhs = v.p * v.p, rhs = v.q * v.q * d;
    int c = cmp(lhs, rhs);
    if (c > 0) return sp;
    if (c < 0) return sq;
    return 0;
}

Quad quad_add(const Quad& a, const Quad& b) { return Quad(a.p + b.p, a.q + b.q); }
Quad quad_sub(const Quad& a, const Quad& b) { return Quad(a.p - b.p, a.q - b.q); }
Quad quad_mul(const Quad& a, const Quad& b, const mpq_class& d) {
    return Quad(a.p * b.p + a.q * b.q * d, a.p * b.q + a.q * b.p);
}
Quad quad_scale(const Quad& a, const mpq_class& k) { return Quad(a.p * k, a.q * k); }
Quad quad_div(const Quad& a, const Quad& b, const mpq_class& d) {
    // a/b = a * conj(b) / (b.p^2 - b.q^2 d); the norm is nonzero iff b != 0
    // (d is not a rational square, or the field is collapsed with q = 0).
    mpq_class norm = b.p * b.p - b.q * b.q * d;
    if (sgn(norm) == 0) throw std::logic_error("division by zero in Q(sqrt d)");
    Quad conj(b.p, -b.q);
    Quad num = quad_mul(a, conj, d);
    return Quad(num.p / norm, num.q / norm);
}

}  // namespace alhazen::core
