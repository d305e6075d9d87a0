// Exact parsing of numeric text (docs/numeric.md; grammar and limits in
// docs/cli.md, "Numbers").
//
// Grammar (no blanks inside a field; an optional sign '+' or '-' first):
//   decimal   digits [ '.' [digits] ] [ ('e'|'E') [sign] digits ]   or  '.' digits [exponent]
//   hex float ('0x'|'0X') hexdigits [ '.' [hexdigits] ] [ ('p'|'P') [sign] digits ]
//             or '0x' '.' hexdigits [...]   (the binary exponent is optional)
//   rational  digits '/' digits     (the sign belongs to the numerator)
// Value, exactly:
//   decimal  M / 10^f * 10^E   (M the digits without the point, f the digits after it)
//   hex      M / 16^f * 2^P
//   rational p / q              (q = 0 is the error "division by zero")
// The rational is reduced to lowest terms with GMP (mpq canonicalize) and
// its canonical text "p/q" or "p" is kept.  -0 is the value 0.
//
// Exactly-double test and nearest double, by integer arithmetic only: with
// a = |p|, 2^e <= a/q < 2^(e+1) found from bit lengths, the quantum is
// 2^k with k = e - 52 for normal numbers (e >= -1022) and k = -1074 for
// subnormals; m = floor(a / (q 2^k)) with remainder rem.  The value is a
// binary64 value iff rem == 0 and e <= 1023 (then m < 2^53 and m 2^k is the
// value).  Otherwise m is rounded to nearest, ties to even, from the sign
// of 2 rem - q 2^k; a carry to 2^53 moves to the next binade.  Values
// beyond the largest finite double get the nearest finite double, ±DBL_MAX
// (such a Number is never is_double()).
//
// Fast path (no allocation, no GMP; core::read_binary64, also called by the
// record reader): a hex float of at most 16 significant hex digits, or in
// exact mode a decimal of at most 19 significant digits, is read with a
// 256-entry digit table into a 64-bit integer M and an exponent; when the
// value is provably a binary64 value (hex: odd part of M 2^E has <= 53 bits
// and E in range; decimal M 10^-k: 5^k divides M, then the same test; see
// fast_magnitude) the double is built from its bit fields.  In binary64 mode
// a decimal is fast_float's (below).  Everything else takes the exact GMP
// path above, never a silent rounding: a hex float of more than 53
// significant bits or out of range, more digits, a decimal that is not a
// binary64 value in exact mode (its canonical rational text is the Number,
// which the exact solver needs, so an mpq is built), rationals and every
// error (so the messages are the exact parser's).  Both paths agree by
// construction on the values the fast one accepts (a zero is +0 on both).
//
// Limits: at most max_number_chars characters; the written exponent E (or
// P) must satisfy |E| <= 100000 ("exponent out of range"), so that
// 1e999999999 is an error at once instead of a 3-gigabit power; and the
// value in lowest terms must have at most max_number_bits bits in its
// numerator and in its denominator ("number too large"), which every
// binary64 value meets, so that the exact solver's time stays bounded.
//
// NumberMode::binary64 (the same grammar; the result is one double, so the
// exponent and bit limits do not apply, the character limit does):
//   decimal   fast_float::from_chars (Lemire's algorithm with its big-integer
//             fallback: correctly rounded for any number of digits, ties to
//             even, the same result as glibc's strtod); accepted only when
//             it consumes the whole field, else the exact parser reports
//             the syntax error;
//   hex float the exact rational M 2^P' (P' clamped to keep the top bit in
//             [2^-1100, 2^1100]: beyond it the value rounds to 0 or
//             overflows either way) rounded by nearest_double below;
//   rational  p/q reduced and rounded by nearest_double (integer arithmetic,
//             ties to even, subnormals).
//   Overflow: a rounded magnitude of 2^1024 or more (the value >= 2^1024 -
//   2^970, where strtod returns an infinity) is the error "the value
//   overflows binary64"; -0 becomes +0, as in exact mode.
#include <fast_float/fast_float.h>
#include <gmpxx.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

#include "alhazen/types.hpp"
#include "core/number_text.hpp"

namespace alhazen {

namespace {

constexpr long max_exponent = 100000;

bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }
bool is_hex_digit(char c) noexcept {
    return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

bool iequals(std::string_view a, std::string_view b) noexcept {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

std::string show_char(char c) {
    unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) return std::string("'") + c + "'";
    static const char hex[] = "0123456789abcdef";
    return std::string("byte 0x") + hex[u >> 4] + hex[u & 15];
}

struct Parser {
    std::string_view t;
    std::size_t i = 0;
    std::string error;
    bool saturate = false;  // binary64 mode: a hex exponent saturates instead of failing

    bool at_end() const noexcept { return i >= t.size(); }
    char peek() const noexcept { return at_end() ? '\0' : t[i]; }
    bool fail(std::string msg) {
        if (error.empty()) error = std::move(msg);
        return false;
    }
    bool unexpected() { return fail("unexpected " + show_char(t[i]) + " at position " + std::to_string(i + 1)); }

    // Reads a run of digits (hex when `hex`) into `out`; returns the count.
    std::size_t digits(std::string& out, bool hex) {
        std::size_t n = 0;
        while (!at_end() && (hex ? is_hex_digit(t[i]) : is_digit(t[i]))) {
            out.push_back(t[i++]);
            ++n;
        }
        return n;
    }

    // Reads an optionally signed decimal exponent; |value| <= max_exponent.
    bool exponent(long& value) {
        bool neg = false;
        if (peek() == '+' || peek() == '-') neg = t[i++] == '-';
        if (!is_digit(peek())) return at_end() ? fail("missing exponent digits") : unexpected();
        long v = 0;
        const long cap = saturate ? 4000000000L : max_exponent;
        while (!at_end() && is_digit(t[i])) {
            if (v <= cap) v = v * 10 + (t[i] - '0');
            ++i;
        }
        if (v > cap && saturate) v = cap;
        if (v > cap)
            return fail("exponent out of range (the limit is |exponent| <= " + std::to_string(max_exponent) + ")");
        value = neg ? -v : v;
        return true;
    }

    // Parses t[i..] as the magnitude; sets value.
    bool magnitude(mpq_class& value) {
        if (t.size() - i >= 2 && t[i] == '0' && (t[i + 1] == 'x' || t[i + 1] == 'X')) {
            i += 2;
            return hex_float(value);
        }
        if (!is_digit(peek()) && peek() != '.') return fail("not a number");
        if (t.find('/', i) != std::string_view::npos) return rational(value);
        return decimal(value);
    }

    // Reads digits [. digits] (hexadecimal when hex) into mant; sets n_frac
    // to the count after the point and returns the count of all digits.
    std::size_t mantissa(std::string& mant, bool hex, std::size_t& n_frac) {
        const std::size_t n_int = digits(mant, hex);
        n_frac = 0;
        if (peek() == '.') {
            ++i;
            n_frac = digits(mant, hex);
        }
        return n_int + n_frac;
    }

    // Reads an optional exponent introduced by `mark` (either case) into e
    // (0 when absent); returns false after a malformed exponent (failed).
    bool optional_exponent(char mark, long& e) {
        e = 0;
        if (peek() != mark && peek() != mark - 'a' + 'A') return true;
        ++i;
        return exponent(e);
    }

    bool decimal(mpq_class& value) {
        std::string mant;
        std::size_t n_frac = 0;
        if (mantissa(mant, false, n_frac) == 0) return fail("no digits");
        long e = 0;
        if (!optional_exponent('e', e)) return false;
        if (!at_end()) return unexpected();
        if (e > max_exponent || e < -max_exponent)  // only when saturating (binary64 mode)
            return fail("exponent out of range (the limit is |exponent| <= " + std::to_string(max_exponent) + ")");
        mpz_class m(mant, 10);
        long net = e - static_cast<long>(n_frac);
        if (m == 0) {
            value = 0;
            return true;
        }
        mpz_class p;
        mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(net < 0 ? -net : net));
        if (net >= 0) {
            value = mpq_class(m * p);
        } else {
            value = mpq_class(m, p);
            value.canonicalize();
        }
        return true;
    }

    bool hex_float(mpq_class& value) {
        std::string mant;
        std::size_t n_frac = 0;
        if (mantissa(mant, true, n_frac) == 0) return at_end() ? fail("no hexadecimal digits after 0x") : unexpected();
        long e = 0;
        if (!optional_exponent('p', e)) return false;
        if (!at_end()) return unexpected();
        mpz_class m(mant, 16);
        long net = e - 4 * static_cast<long>(n_frac);
        if (m == 0) {
            value = 0;
            return true;
        }
        if (saturate) {
            // Keep the top bit of m 2^net within [2^-1100, 2^1100]: a value
            // beyond rounds to 0 (below 2^-1075) or overflows either way.
            const long top = static_cast<long>(mpz_sizeinbase(m.get_mpz_t(), 2)) + net;
            if (top > 1100) net += 1100 - top;
            if (top < -1100) net += -1100 - top;
        }
        if (net >= 0) {
            mpz_class p = m << static_cast<mp_bitcnt_t>(net);
            value = mpq_class(p);
        } else {
            mpz_class d = mpz_class(1) << static_cast<mp_bitcnt_t>(-net);
            value = mpq_class(m, d);
            value.canonicalize();
        }
        return true;
    }

    bool rational(mpq_class& value) {
        std::string num, den;
        if (digits(num, false) == 0) return peek() == '/' ? fail("missing numerator") : unexpected();
        if (peek() != '/') return unexpected();
        ++i;
        if (peek() == '+' || peek() == '-') return fail("the denominator must be an unsigned integer");
        if (digits(den, false) == 0) return at_end() ? fail("missing denominator") : unexpected();
        if (!at_end()) return unexpected();
        mpz_class q(den, 10);
        if (q == 0) return fail("division by zero");
        value = mpq_class(mpz_class(num, 10), q);
        value.canonicalize();
        return true;
    }
};

// Returns the binary64 value nearest to value (ties to even; ±DBL_MAX
// beyond the finite range, and then `overflow` is set) and whether it equals
// value exactly.
double nearest_double(const mpq_class& value, bool& exact, bool& overflow) {
    exact = true;
    overflow = false;
    if (value == 0) return 0.0;
    mpz_class a = abs(value.get_num());
    const mpz_class& q = value.get_den();
    long e = static_cast<long>(mpz_sizeinbase(a.get_mpz_t(), 2)) - static_cast<long>(mpz_sizeinbase(q.get_mpz_t(), 2));
    // 2^(e-1) < a/q < 2^(e+1); decide which side of 2^e.
    bool below = e >= 0 ? a < (q << static_cast<mp_bitcnt_t>(e)) : (a << static_cast<mp_bitcnt_t>(-e)) < q;
    if (below) --e;
    const double sign = value < 0 ? -1.0 : 1.0;
    if (e > 1023) {
        exact = false;
        overflow = true;
        return sign * DBL_MAX;
    }
    long k = e >= -1022 ? e - 52 : -1074;
    mpz_class num = a, den = q;
    if (k <= 0)
        num <<= static_cast<mp_bitcnt_t>(-k);
    else
        den <<= static_cast<mp_bitcnt_t>(k);
    mpz_class m, rem;
    mpz_fdiv_qr(m.get_mpz_t(), rem.get_mpz_t(), num.get_mpz_t(), den.get_mpz_t());
    if (rem != 0) {
        exact = false;
        int c = cmp(rem << 1, den);
        if (c > 0 || (c == 0 && mpz_odd_p(m.get_mpz_t()))) ++m;
        if (m == (mpz_class(1) << 53)) {
            m = mpz_class(1) << 52;
            ++k;
            if (k + 52 > 1023) {
                overflow = true;
                return sign * DBL_MAX;
            }
        }
    }
    return sign * std::ldexp(m.get_d(), static_cast<int>(k));
}

// The 256-entry digit table of the allocation-free reader: the value of a
// hexadecimal digit (so also of a decimal one), 0xFF for any other byte.
struct DigitTable {
    unsigned char v[256];
    constexpr DigitTable() : v() {
        for (int c = 0; c < 256; ++c) v[c] = 0xFF;
        for (int c = '0'; c <= '9'; ++c) v[c] = static_cast<unsigned char>(c - '0');
        for (int c = 'a'; c <= 'f'; ++c) v[c] = static_cast<unsigned char>(c - 'a' + 10);
        for (int c = 'A'; c <= 'F'; ++c) v[c] = static_cast<unsigned char>(c - 'A' + 10);
    }
};
constexpr DigitTable digit_table{};
inline unsigned digit_of(char c) noexcept { return digit_table.v[static_cast<unsigned char>(c)]; }

// Returns true and sets d when m * 2^e (m > 0) is exactly a binary64 value:
// with m = m' 2^z (m' odd), the value is a binary64 value iff m' < 2^53,
// its quantum 2^(e+z) >= 2^-1074 and its top bit 2^(e+z+len-1) <= 2^1023
// (len the bit length of m').  The double is built from its fields, no
// rounding anywhere: normal (top exponent t >= -1022): biased exponent
// t + 1023 and the 52 bits below m's top bit; subnormal: exponent field 0
// and the field m' 2^(e+z+1074) (< 2^52 because t < -1022).
bool dyadic_double(std::uint64_t m, long e, double& d) noexcept {
    const int z = __builtin_ctzll(m);
    m >>= z;
    e += z;
    const int len = 64 - __builtin_clzll(m);
    const long t = e + len - 1;
    if (len > 53 || e < -1074 || t > 1023) return false;
    std::uint64_t bits;
    if (t >= -1022)
        bits = (static_cast<std::uint64_t>(t + 1023) << 52) | ((m << (53 - len)) & ((std::uint64_t(1) << 52) - 1));
    else
        bits = m << (e + 1074);
    std::memcpy(&d, &bits, sizeof d);
    return true;
}

// Reads [digits][.digits] in base 16 (Hex) or 10 from p (no sign): the
// significant digits (after leading zeros) into m, `sig` their count (m is
// exact when sig <= 16 hex or 19 decimal digits), `frac` the digits after
// the point, `any` whether there was a digit; p is left after them.
template <bool Hex>
void read_mantissa(const char*& p, const char* end, std::uint64_t& m, long& sig, long& frac, bool& any) noexcept {
    constexpr unsigned base = Hex ? 16 : 10;
    const char* const int0 = p;
    while (p < end && *p == '0') ++p;
    const char* s0 = p;
    m = 0;
    unsigned v;
    while (p < end && (v = digit_of(*p)) < base) {
        m = m * base + v;
        ++p;
    }
    sig = p - s0;
    any = p > int0;
    frac = 0;
    if (p < end && *p == '.') {
        const char* const f0 = ++p;
        if (sig == 0)
            while (p < end && *p == '0') ++p;
        s0 = p;
        while (p < end && (v = digit_of(*p)) < base) {
            m = m * base + v;
            ++p;
        }
        sig += p - s0;
        frac = p - f0;
        any = any || p > f0;
    }
}

// Reads an optional exponent introduced by `mark` (either case) from p to
// the end: false (defer) when malformed, when anything follows it, or when
// |E| > max_exponent (the exact parser's error, or its saturation).
inline bool read_exponent_to_end(const char* p, const char* end, char mark, long& e) noexcept {
    e = 0;
    if (p == end) return true;
    if (*p != mark && *p != mark - 'a' + 'A') return false;
    ++p;
    bool neg = false;
    if (p < end && (*p == '+' || *p == '-')) neg = *p++ == '-';
    if (p == end) return false;
    for (; p < end; ++p) {
        const unsigned v = static_cast<unsigned>(static_cast<unsigned char>(*p)) - '0';
        if (v > 9 || e > max_exponent) return false;
        e = e * 10 + static_cast<long>(v);
    }
    if (e > max_exponent) return false;
    if (neg) e = -e;
    return true;
}

// Eight hex digits at p (all of them [0-9a-fA-F]): true and their value
// in v (the first digit most significant).  SWAR on the 8 bytes x (byte i
// = p[i]): with every byte < 0x80, adding 0x80 - k to a byte sets its top
// bit iff the byte is >= k, without carries between bytes; a byte is a
// digit iff >= '0' and not >= ':', a letter iff (byte | 0x20) >= 'a' and
// not >= 'g'.  A digit's value is its low nibble; a letter's is its low
// nibble + 9 (bit 6 is set exactly for letters).  The nibbles are then
// gathered pairwise into bytes, 16-bit and 32-bit groups, first digit high.
inline bool hex8(const char* p, std::uint64_t& v) noexcept {
    std::uint64_t x;
    std::memcpy(&x, p, 8);
    constexpr std::uint64_t ones = 0x0101010101010101ULL, high = 0x8080808080808080ULL;
    if (x & high) return false;
    const std::uint64_t lower = x | (0x20 * ones);
    const std::uint64_t digit = (x + (0x80 - '0') * ones) & ~(x + (0x80 - ':') * ones);
    const std::uint64_t alpha = (lower + (0x80 - 'a') * ones) & ~(lower + (0x80 - 'g') * ones);
    if (((digit | alpha) & high) != high) return false;
    std::uint64_t n = (x & (0x0F * ones)) + 9 * ((x >> 6) & ones);
    n = ((n & 0x000F000F000F000FULL) << 4) | ((n >> 8) & 0x000F000F000F000FULL);
    n = ((n & 0x000000FF000000FFULL) << 8) | ((n >> 16) & 0x000000FF000000FFULL);
    v = ((n & 0xFFFFULL) << 16) | ((n >> 32) & 0xFFFFULL);
    return true;
}

#if defined(__SSE2__) && defined(__x86_64__)
// The k (8 <= k <= 15) hex digits at p, sixteen bytes readable there: true
// and their value in v (the first digit most significant) when all k are
// [0-9a-fA-F].  SSE2 (every x86-64), the tests of hex8 on sixteen bytes at
// once: signed byte compares (a byte >= 0x80 is negative, so neither a digit
// nor a letter) for '0'..'9' and, on the byte | 0x20, 'a'..'f'; the mask of
// the first k bytes must be full.  A byte's nibble is its low four bits, plus
// 9 for a letter (<= 15 for every byte, letters 'a'-'f' having low bits 1-6);
// each 16-bit lane (nibbles n0 low, n1 high) becomes the byte 16 n0 + n1,
// the eight bytes are packed (digit pair 0 first), byte-swapped to put
// digit 0 on top, and the 16 - k digits past the field dropped by a shift.
inline bool hex_digits_sse2(const char* p, long k, std::uint64_t& v) noexcept {
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const __m128i l = _mm_or_si128(x, _mm_set1_epi8(0x20));
    const __m128i digit =
        _mm_and_si128(_mm_cmpgt_epi8(x, _mm_set1_epi8('0' - 1)), _mm_cmpgt_epi8(_mm_set1_epi8('9' + 1), x));
    const __m128i alpha =
        _mm_and_si128(_mm_cmpgt_epi8(l, _mm_set1_epi8('a' - 1)), _mm_cmpgt_epi8(_mm_set1_epi8('f' + 1), l));
    const unsigned ok = static_cast<unsigned>(_mm_movemask_epi8(_mm_or_si128(digit, alpha)));
    const unsigned need = (1u << k) - 1;
    if ((ok & need) != need) return false;
    const __m128i nib = _mm_add_epi8(_mm_and_si128(x, _mm_set1_epi8(0x0F)), _mm_and_si128(alpha, _mm_set1_epi8(9)));
    const __m128i pairs =
        _mm_or_si128(_mm_slli_epi16(_mm_and_si128(nib, _mm_set1_epi16(0x00FF)), 4), _mm_srli_epi16(nib, 8));
    const std::uint64_t w = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_packus_epi16(pairs, pairs)));
    v = __builtin_bswap64(w) >> (4 * (16 - k));
    return true;
}
#endif

// The shape "%a" writes, after "0x": one digit, '.', k = 8..15 digits, then
// 'p' or 'P' and an exponent of at most 8 characters (found from the end).
// The k digits are read at once by hex_digits_sse2 when sixteen bytes of the
// field follow the point (k = 13, the full binary64 fraction, with any
// exponent), else as two overlapping groups of eight (hex8): the
// first eight, and the last eight, of which the last k - 8 are new.  Then
// M = lead 16^k + fraction < 16^16 and the value is M 2^(E - 4k), exactly
// what fast_magnitude<true> computes by digits (the same M, the same
// decision); false when the text has another shape (the digit loop decides).
bool hex_a_shape(const char* q, const char* end, std::uint64_t& m, long& e2) noexcept {
    if (end - q < 12 || q[1] != '.') return false;
    const unsigned lead = digit_of(q[0]);
    if (lead > 15) return false;
    const char* const d0 = q + 2;
    const char* pp = end - 2;
    while (pp > d0 && end - pp <= 8 && (*pp | 0x20) != 'p') --pp;  // c | 0x20 is 'p' for 'p' and 'P' only
    if ((*pp | 0x20) != 'p') return false;
    const long k = pp - d0;
    if (k < 8 || k > 15) return false;
    std::uint64_t fraction;
#if defined(__SSE2__) && defined(__x86_64__)
    if (end - d0 >= 16) {
        if (!hex_digits_sse2(d0, k, fraction)) return false;
    } else
#endif
    {
        std::uint64_t first, last;
        if (!hex8(d0, first) || !hex8(pp - 8, last)) return false;
        const int tail = static_cast<int>(4 * (k - 8));
        fraction = (first << tail) | (last & ((std::uint64_t(1) << tail) - 1));
    }
    long e = 0;
    if (!read_exponent_to_end(pp, end, 'p', e)) return false;
    m = (static_cast<std::uint64_t>(lead) << (4 * k)) | fraction;
    e2 = e - 4 * k;
    return true;
}

// The allocation-free reading of the magnitude text t (no sign; a hex
// float when Hex, after its "0x"): true and d set (+0 for a zero) when t is
// a plain hex float or decimal whose value is exactly a binary64 value,
// found by integer arithmetic; false to defer to the exact path (which also
// reports every error).
//   hex float M 16^-f 2^P: at most 16 significant hex digits (M < 2^64),
//     then dyadic_double(M, P - 4f);
//   decimal M 10^(E-f), at most 19 significant digits (M < 10^19 < 2^64):
//     net = E - f >= 0: M 10^net while it fits in 64 bits, then
//     dyadic_double(M 10^net, 0); net < 0: the value M 2^net / 5^-net is
//     dyadic iff 5^-net divides M (5 is prime to 2), checked for -net <=
//     27 (5^27 < 2^63); then dyadic_double(M / 5^-net, net).
template <bool Hex>
bool fast_magnitude(std::string_view t, double& d) noexcept {
    const char* p = t.data() + (Hex ? 2 : 0);
    const char* const end = t.data() + t.size();
    std::uint64_t m = 0;
    long sig = 0, frac = 0, e = 0;
    bool any = false;
    if (Hex) {
        long e2 = 0;
        if (hex_a_shape(p, end, m, e2)) {
            if (m == 0) {
                d = 0.0;
                return true;
            }
            return dyadic_double(m, e2, d);
        }
    }
    read_mantissa<Hex>(p, end, m, sig, frac, any);
    if (!any || sig > (Hex ? 16 : 19)) return false;
    if (!read_exponent_to_end(p, end, Hex ? 'p' : 'e', e)) return false;
    if (m == 0) {
        d = 0.0;  // the exact path's value 0 (canonical +0), for either sign
        return true;
    }
    if (Hex) return dyadic_double(m, e - 4 * frac, d);
    const long net = e - frac;
    if (net >= 0) {
        for (long k = 0; k < net; ++k) {
            if (m > UINT64_MAX / 10) return false;
            m *= 10;
        }
        return dyadic_double(m, 0, d);
    }
    if (net < -27) return false;
    std::uint64_t five = 1;
    for (long k = 0; k < -net; ++k) five *= 5;
    if (m % five != 0) return false;
    return dyadic_double(m / five, net, d);
}

const char* const overflow_message =
    "the value overflows binary64 (its magnitude rounds to 2^1024 or more; the largest finite binary64 value is "
    "about 1.7976931348623157e308)";

// The binary64 reading of the magnitude `rest` (no sign, not NaN/inf, not
// empty); see the file comment.
NumberParse parse_binary64(std::string_view rest, bool neg) {
    NumberParse r;
    const bool hex = rest.size() >= 2 && rest[0] == '0' && (rest[1] == 'x' || rest[1] == 'X');
    if (!hex && rest.find('/') == std::string_view::npos && (is_digit(rest[0]) || rest[0] == '.')) {
        double d = 0.0;
        const auto res = fast_float::from_chars(rest.data(), rest.data() + rest.size(), d);
        if (res.ec == std::errc() && res.ptr == rest.data() + rest.size()) {
            if (std::isinf(d)) {
                r.error = overflow_message;
                return r;
            }
            r.value = Number((neg ? -d : d) + 0.0);  // -0 is +0
            r.ok = true;
            return r;
        }
        // Not the whole field: the exact parser names the syntax error.
    }
    // (The allocation-free reader, core::read_binary64, was tried first.)
    Parser p{rest, 0, {}, true};
    mpq_class value;
    if (!p.magnitude(value)) {
        r.error = p.error;
        return r;
    }
    bool exact = false, overflow = false;
    const double d = nearest_double(value, exact, overflow);
    if (overflow) {
        r.error = overflow_message;
        return r;
    }
    r.value = Number((neg ? -d : d) + 0.0);
    r.ok = true;
    return r;
}

}  // namespace

namespace core {

bool read_binary64(std::string_view text, NumberMode mode, double& d) noexcept {
    if (text.empty() || text.size() > max_number_chars) return false;
    bool neg = false;
    if (text[0] == '+' || text[0] == '-') {
        neg = text[0] == '-';
        text.remove_prefix(1);
    }
    if (text.empty()) return false;
    const bool hex = text.size() >= 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
    double mag = 0.0;
    if (hex) {
        if (!fast_magnitude<true>(text, mag)) return false;
    } else if (mode == NumberMode::binary64) {
        // The decimal reading of parse_binary64 (file comment); an
        // infinity is the overflow error, reported there.
        if (!is_digit(text[0]) && text[0] != '.') return false;
        const auto res = fast_float::from_chars(text.data(), text.data() + text.size(), mag);
        if (res.ec != std::errc() || res.ptr != text.data() + text.size() || std::isinf(mag)) return false;
    } else if (!fast_magnitude<false>(text, mag)) {
        return false;
    }
    d = mag == 0.0 ? 0.0 : (neg ? -mag : mag);  // -0 is the value 0
    return true;
}

}  // namespace core

NumberParse parse_number(std::string_view text) { return parse_number(text, NumberMode::exact); }

NumberParse parse_number(std::string_view text, NumberMode mode) {
    NumberParse r;
    double fast = 0.0;
    if (core::read_binary64(text, mode, fast)) {
        r.value = Number(fast);
        r.ok = true;
        return r;
    }
    if (text.empty()) {
        r.error = "empty field";
        return r;
    }
    if (text.size() > max_number_chars) {
        // The record reader keeps max_number_chars + 1 characters of a longer
        // field, so the true length is not known here: say "more than".
        r.error = "number too long (more than " + std::to_string(max_number_chars) + " characters)";
        return r;
    }
    Parser p{text, 0, {}};
    bool neg = false;
    if (text[0] == '+' || text[0] == '-') {
        neg = text[0] == '-';
        p.i = 1;
    }
    std::string_view rest = text.substr(p.i);
    if (iequals(rest, "nan") || (rest.size() > 3 && iequals(rest.substr(0, 4), "nan("))) {
        r.error = "NaN is not a finite number";
        return r;
    }
    if (iequals(rest, "inf") || iequals(rest, "infinity")) {
        r.error = "infinity is not a finite number";
        return r;
    }
    if (rest.empty()) {
        r.error = "a sign without a number";
        return r;
    }
    if (mode == NumberMode::binary64) return parse_binary64(rest, neg);
    mpq_class value;
    if (!p.magnitude(value)) {
        r.error = p.error;
        return r;
    }
    if (neg) value = -value;
    const std::size_t num_bits = mpz_sizeinbase(value.get_num_mpz_t(), 2);
    const std::size_t den_bits = mpz_sizeinbase(value.get_den_mpz_t(), 2);
    if (num_bits > max_number_bits || den_bits > max_number_bits) {
        r.error = "number too large: its exact value needs " + std::to_string(std::max(num_bits, den_bits)) +
                  " bits in the " + (num_bits >= den_bits ? "numerator" : "denominator") + " (the limit is " +
                  std::to_string(max_number_bits) + ")";
        return r;
    }
    bool exact = false, overflow = false;
    double d = nearest_double(value, exact, overflow);
    r.value = Number::from_canonical_rational(value.get_str(10), d, exact);
    r.ok = true;
    return r;
}

}  // namespace alhazen
