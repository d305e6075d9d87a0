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

__extension__ typedef unsigned __int128 u128;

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


std::string hex_dyadic(i128 k, int e) {
    if (k == 0) return "0x0p+0";
    char buf[64];
    int n = 0;
    u128 u;
    if (k < 0) {
        buf[n++] = '-';
        u = static_cast<u128>(-(k + 1)) + 1;  // |k| without overflow
    } else {
        u = static_cast<u128>(k);
    }
    const unsigned long long lo64 = static_cast<unsigned long long>(u);
    const int tz = lo64 ? __builtin_ctzll(lo64) : 64 + __builtin_ctzll(static_cast<unsigned long long>(u >> 64));
    u >>= tz;
    e += tz;
    const int nb = bit_length(u);
    const int P = nb - 1 + e;
    const int e4 = 4 * floor_div4(P);
    const int f = e4 - e;  // number of fraction bits
    buf[n++] = '0';
    buf[n++] = 'x';
    if (f <= 0) {
        buf[n++] = hexdigits[static_cast<unsigned>(u << (-f))];
    } else {
        // Digits of u << pad (lead digit then nd fraction digits), from two
        // 64-bit words, least significant first.
        const int nd = (f + 3) / 4, pad = 4 * nd - f;
        const u128 w = u << pad;
        unsigned long long lo = static_cast<unsigned long long>(w), hi = static_cast<unsigned long long>(w >> 64);
        char tmp[40];
        const int total = nd + 1;
        for (int i = total - 1; i >= 0; --i) {
            tmp[i] = hexdigits[lo & 15];
            lo = (lo >> 4) | (hi << 60);
            hi >>= 4;
        }
        buf[n++] = tmp[0];
        buf[n++] = '.';
        for (int i = 1; i < total; ++i) buf[n++] = tmp[i];
    }
    buf[n++] = 'p';
    buf[n++] = e4 < 0 ? '-' : '+';
    unsigned ex = static_cast<unsigned>(e4 < 0 ? -e4 : e4);
    char tmp[12];
    int t = 0;
    do {
        tmp[t++] = static_cast<char>('0' + ex % 10);
        ex /= 10;
    } while (ex);
    while (t) buf[n++] = tmp[--t];
    return std::string(buf, static_cast<std::size_t>(n));
}

}  // namespace alhazen::core
