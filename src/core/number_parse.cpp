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
// Fast path (no allocation): a hex float or decimal whose digits fit in 64
// bits is first tried in integer arithmetic; when the value is provably a
// binary64 value (hex: odd part of M 2^E has <= 53 bits and E in range;
// decimal M 10^-k: 5^k divides M, then the same test), it is returned as
// Number(double) directly.  Everything else takes the exact GMP path above,
// so both paths agree by construction on the values the fast one accepts.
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
#include <string>

#include "alhazen/types.hpp"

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

// Returns true and sets d when m * 2^e (m > 0) is exactly a binary64 value.
bool dyadic_double(std::uint64_t m, long e, double& d) {
    while ((m & 1u) == 0) {
        m >>= 1;
        ++e;
    }
    int len = 64 - __builtin_clzll(m);
    if (len > 53 || e < -1074 || e + len - 1 > 1023) return false;
    d = std::ldexp(static_cast<double>(m), static_cast<int>(e));
    return true;
}

// The allocation-free attempt: returns true and sets d (the value, without
// sign) when the magnitude text t is a plain hex float or decimal whose
// digits fit in 64 bits and whose value is exactly a binary64 value;
// returns false to defer to the exact path (which also reports errors).
bool fast_double(std::string_view t, double& d) {
    std::size_t i = 0, n = t.size();
    bool hex = n >= 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X');
    if (hex) i = 2;
    const unsigned base = hex ? 16 : 10;
    std::uint64_t m = 0;
    int sig = 0;       // significant digits accumulated
    long frac = 0;     // digits after the point
    bool point = false, any = false;
    for (; i < n; ++i) {
        char c = t[i];
        unsigned v;
        if (c >= '0' && c <= '9')
            v = static_cast<unsigned>(c - '0');
        else if (hex && c >= 'a' && c <= 'f')
            v = static_cast<unsigned>(c - 'a' + 10);
        else if (hex && c >= 'A' && c <= 'F')
            v = static_cast<unsigned>(c - 'A' + 10);
        else if (c == '.' && !point) {
            point = true;
            continue;
        } else
            break;
        any = true;
        if (m != 0 || v != 0) {
            if (++sig > (hex ? 15 : 19)) return false;
            m = m * base + v;
        }
        if (point) ++frac;
    }
    if (!any) return false;
    long e = 0;
    if (i < n) {
        char c = t[i];
        if (hex ? (c != 'p' && c != 'P') : (c != 'e' && c != 'E')) return false;
        ++i;
        bool neg = false;
        if (i < n && (t[i] == '+' || t[i] == '-')) neg = t[i++] == '-';
        if (i == n) return false;
        for (; i < n; ++i) {
            if (t[i] < '0' || t[i] > '9' || e > 100000) return false;
            e = e * 10 + (t[i] - '0');
        }
        if (e > 100000) return false;
        if (neg) e = -e;
    }
    if (m == 0) return false;  // zero: the exact path (canonical +0)
    if (hex) return dyadic_double(m, e - 4 * frac, d);
    long net = e - frac;
    if (net >= 0) {
        for (long k = 0; k < net; ++k) {
            if (m > UINT64_MAX / 10) return false;
            m *= 10;
        }
        return dyadic_double(m, 0, d);
    }
    if (net < -27) return false;  // 5^27 < 2^63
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
    double fast = 0.0;
    if (rest.size() <= 64 && fast_double(rest, fast)) {
        r.value = Number(neg ? -fast : fast);
        r.ok = true;
        return r;
    }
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

NumberParse parse_number(std::string_view text) { return parse_number(text, NumberMode::exact); }

NumberParse parse_number(std::string_view text, NumberMode mode) {
    NumberParse r;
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
    double fast = 0.0;
    if (rest.size() <= 64 && fast_double(rest, fast)) {
        r.value = Number(neg ? -fast : fast);
        r.ok = true;
        return r;
    }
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
