// alhazen core — binary64 text and ordering (see number_text.hpp).
// %a form: a binary64 with biased exponent e and fraction f (52 bits) is
// 1.f * 2^(e-1023) when e > 0 (printed "0x1.<f>p<e-1023>"), 0.f * 2^-1022
// when e = 0 and f != 0 (printed "0x0.<f>p-1022"), and zero when both
// vanish; the 13 hex digits of f are printed without trailing zeros, and
// without the '.' when none remain.
// %Ra form of k 2^e: strip trailing zero bits of |k| (value unchanged); with
// P the exponent of the leading bit, the printed exponent is e4 = 4 floor(P/4),
// the leading digit floor(v / 2^e4) is in [1, 15], and the remaining bits
// follow as hex digits, the last one padded on the right (so it is nonzero).
#include "core/number_text.hpp"

#include <charconv>
#include <cstring>

namespace alhazen::core {

namespace {

constexpr char hexdigits[] = "0123456789abcdef";
// The two hex digits of every byte, high digit first ("000102...ff").
constexpr struct HexPairs {
    char v[512];
    constexpr HexPairs() : v() {
        for (int b = 0; b < 256; ++b) {
            v[2 * b] = hexdigits[b >> 4];
            v[2 * b + 1] = hexdigits[b & 15];
        }
    }
} hex_pairs{};

char* put(char* p, const char* s) noexcept {
    while (*s) *p++ = *s++;
    return p;
}

std::uint64_t bits_of(double d) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    return bits;
}

// Writes the text of a non-finite value (biased exponent 0x7FF) of bits `bits`.
char* write_nonfinite(char* p, std::uint64_t bits) noexcept {
    if ((bits & ((std::uint64_t{1} << 52) - 1)) != 0) return put(p, "NaN");
    return put(p, (bits >> 63) ? "-Infinity" : "Infinity");
}


int bit_length(u128 v) {
    const unsigned long long hi = static_cast<unsigned long long>(v >> 64), lo = static_cast<unsigned long long>(v);
    if (hi) return 128 - __builtin_clzll(hi);
    if (lo) return 64 - __builtin_clzll(lo);
    return 0;
}

int floor_div4(int p) { return p >= 0 ? p / 4 : -((-p + 3) / 4); }

}  // namespace

std::int64_t binary64_ordinal(double d) noexcept {
    const std::uint64_t b = bits_of(d);
    const auto mag = static_cast<std::int64_t>(b & 0x7fffffffffffffffull);
    return (b >> 63) ? -mag : mag;
}

std::int64_t binary64_order(double d) noexcept {
    return binary64_ordinal(d) - static_cast<std::int64_t>(bits_of(d) >> 63);
}

std::uint64_t ulp_distance(double a, double b) noexcept {
    const std::uint64_t ea = (bits_of(a) >> 52) & 0x7FF, eb = (bits_of(b) >> 52) & 0x7FF;
    if (ea == 0x7FF || eb == 0x7FF) return UINT64_MAX;
    const i128 d = static_cast<i128>(binary64_ordinal(a)) - static_cast<i128>(binary64_ordinal(b));
    return static_cast<std::uint64_t>(d < 0 ? -d : d);
}

char* write_hex_double(char* p, double d) noexcept {
    const std::uint64_t bits = bits_of(d);
    const int e = static_cast<int>((bits >> 52) & 0x7FF);
    if (e == 0x7FF) return write_nonfinite(p, bits);
    if (bits >> 63) *p++ = '-';
    std::uint64_t f = bits & ((std::uint64_t{1} << 52) - 1);
    *p++ = '0';
    *p++ = 'x';
    if (e == 0 && f == 0) return put(p, "0p+0");
    *p++ = e == 0 ? '0' : '1';
    if (f != 0) {
        *p++ = '.';
        int digits = 13;
        while ((f & 0xF) == 0) f >>= 4, --digits;
        for (int i = digits - 1; i >= 0; --i) *p++ = hexdigits[(f >> (4 * i)) & 0xF];
    }
    const int x = e == 0 ? -1022 : e - 1023;
    *p++ = 'p';
    *p++ = x < 0 ? '-' : '+';
    return std::to_chars(p, p + 8, x < 0 ? -x : x).ptr;
}

std::string hex_double(double d) {
    char buf[max_double_text];
    return std::string(buf, write_hex_double(buf, d));
}

char* write_shortest_decimal(char* p, double d) noexcept {
    const std::uint64_t bits = bits_of(d);
    if (((bits >> 52) & 0x7FF) == 0x7FF) return write_nonfinite(p, bits);
    return std::to_chars(p, p + max_double_text, d).ptr;
}

std::string shortest_decimal(double d) {
    char buf[max_double_text];
    return std::string(buf, write_shortest_decimal(buf, d));
}


char* write_hex_dyadic(char* p, bool neg, u128 u, int e) noexcept {
    if (u == 0) {
        std::memcpy(p, "0x0p+0", 6);
        return p + 6;
    }
    if (neg) *p++ = '-';
    const unsigned long long lo64 = static_cast<unsigned long long>(u);
    const int tz = lo64 ? __builtin_ctzll(lo64) : 64 + __builtin_ctzll(static_cast<unsigned long long>(u >> 64));
    u >>= tz;
    e += tz;
    const int nb = bit_length(u);
    const int P = nb - 1 + e;
    const int e4 = 4 * floor_div4(P);
    const int f = e4 - e;  // number of fraction bits, f <= nb - 1
    *p++ = '0';
    *p++ = 'x';
    if (f <= 0) {
        *p++ = hexdigits[static_cast<unsigned>(u << (-f))];
    } else {
        // Digits of V = u 2^pad (lead digit then nd fraction digits; V may
        // need 131 bits): the words lo, hi, top of V written right-aligned
        // into tmp two digits per table lookup, the last `total` kept.
        const int nd = (f + 3) / 4, pad = 4 * nd - f;
        const unsigned long long lo = static_cast<unsigned long long>(u << pad);
        const unsigned long long hi = static_cast<unsigned long long>((u << pad) >> 64);
        const unsigned long long top = pad ? static_cast<unsigned long long>(u >> (128 - pad)) : 0;
        const int total = nd + 1;
        char digits[40];
        char* q = digits + sizeof digits;
        auto put16 = [&q](unsigned long long w) {
            for (int k = 0; k < 8; ++k) {
                q -= 2;
                std::memcpy(q, &hex_pairs.v[2 * (w & 255)], 2);
                w >>= 8;
            }
        };
        put16(lo);
        if (total > 16) put16(hi);
        if (total > 32) *--q = hexdigits[top & 15];
        const char* tmp = digits + sizeof digits - total;
        *p++ = tmp[0];
        *p++ = '.';
        std::memcpy(p, tmp + 1, static_cast<std::size_t>(total - 1));
        p += total - 1;
    }
    *p++ = 'p';
    *p++ = e4 < 0 ? '-' : '+';
    unsigned ex = static_cast<unsigned>(e4 < 0 ? -e4 : e4);
    char tmp[12];
    int t = 0;
    do {
        tmp[t++] = static_cast<char>('0' + ex % 10);
        ex /= 10;
    } while (ex);
    while (t) *p++ = tmp[--t];
    return p;
}

std::string hex_dyadic(i128 k, int e) {
    char buf[max_dyadic_text];
    u128 u = k < 0 ? static_cast<u128>(-(k + 1)) + 1 : static_cast<u128>(k);  // |k| without overflow
    return std::string(buf, write_hex_dyadic(buf, k < 0, u, e));
}

namespace {

// A non-negative integer in base 10^9 limbs (least significant first), big
// enough for m 2^e with m < 2^128, 0 <= e <= max_dyadic_exponent (< 10^432).
struct Decimal {
    std::uint32_t limb[48];
    int n = 0;
    explicit Decimal(u128 v) {
        do {
            limb[n++] = static_cast<std::uint32_t>(v % 1000000000u);
            v /= 1000000000u;
        } while (v);
    }
    void shift(int e) {  // *= 2^e
        while (e > 0) {
            const int s = e < 29 ? e : 29;
            std::uint64_t carry = 0;
            for (int i = 0; i < n; ++i) {
                const std::uint64_t t = (static_cast<std::uint64_t>(limb[i]) << s) + carry;
                limb[i] = static_cast<std::uint32_t>(t % 1000000000u);
                carry = t / 1000000000u;
            }
            while (carry) {
                limb[n++] = static_cast<std::uint32_t>(carry % 1000000000u);
                carry /= 1000000000u;
            }
            e -= s;
        }
    }
    char* write(char* p) const {
        p = std::to_chars(p, p + 10, limb[n - 1]).ptr;
        for (int i = n - 2; i >= 0; --i) {
            std::uint32_t v = limb[i];
            for (int k = 8; k >= 0; --k) {
                p[k] = static_cast<char>('0' + v % 10);
                v /= 10;
            }
            p += 9;
        }
        return p;
    }
};

}  // namespace

char* write_dyadic_rational(char* p, bool neg, u128 m, int e) noexcept {
    if (m == 0) {
        *p++ = '0';
        return p;
    }
    if (neg) *p++ = '-';
    while (e < 0 && (m & 1) == 0) {
        m >>= 1;
        ++e;
    }
    if (e >= 0) {
        if (e == 0 || bit_length(m) + e <= 128) {
            Decimal d(m << e);
            return d.write(p);
        }
        Decimal d(m);
        d.shift(e);
        return d.write(p);
    }
    p = Decimal(m).write(p);
    *p++ = '/';
    if (e >= -127) return Decimal(static_cast<u128>(1) << -e).write(p);
    Decimal q(static_cast<u128>(1) << 127);
    q.shift(-e - 127);
    return q.write(p);
}

Endpoint double_endpoint(double d) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    const int be = static_cast<int>((bits >> 52) & 0x7FF);
    std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
    int e = -1074;
    if (be != 0) {
        m |= std::uint64_t(1) << 52;
        e = be - 1075;
    }
    return Endpoint::dyadic(Endpoint::Form::dyadic_rational, m != 0 && (bits >> 63) != 0, 0, m, e);
}

}  // namespace alhazen::core
