// alhazen — public value types.
//
// Plain value types only: no CGAL, GMP or MPFR type appears in any public
// header (docs/architecture.md, "Compilation firewall").  Every number that
// enters the library is exact: a binary64 value is the dyadic rational it
// denotes, and text is parsed to the rational it denotes (NumberMode::exact,
// the default) or first rounded to the nearest binary64 value
// (NumberMode::binary64), docs/numeric.md, "Number modes".  Degenerate
// inputs: a Number or DoubleQuery holding NaN or an infinity is rejected by
// every solver with std::invalid_argument naming the field (require_finite).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace alhazen {

/// One input coordinate, held exactly: either a finite binary64 value, or a
/// rational number that no binary64 value equals (kept as canonical text).
class Number {
public:
    /// Constructs the exact value of `v`.  `v` should be finite: parse_number()
    /// never yields NaN or an infinity; a Number constructed from one has
    /// is_finite() == false, and every solver then throws
    /// std::invalid_argument naming the field (require_finite()).
    Number(double v = 0.0) noexcept : value_(v), is_double_(true) {}

    /// Returns true unless the Number was constructed from NaN or an
    /// infinity (every parsed Number is finite).
    bool is_finite() const noexcept { return !is_double_ || std::isfinite(value_); }

    /// True when the value is exactly a binary64 value (then as_double()
    /// returns it exactly).
    bool is_double() const noexcept { return is_double_; }

    /// Returns the exact binary64 value when is_double(); otherwise the
    /// binary64 value nearest to the rational (round to nearest, ties to
    /// even), useful only as an approximation.
    double as_double() const noexcept { return value_; }

    /// Returns the canonical exact text of the value: "p/q" in lowest terms
    /// with q > 1, or the integer "p", in decimal.  Valid for every Number.
    std::string exact_text() const;

    /// True when `o` has the same exact value (compares the canonical forms;
    /// allocates nothing).
    bool same_value(const Number& o) const noexcept {
        return is_double_ == o.is_double_ && (is_double_ ? value_ == o.value_ : rational_ == o.rational_);
    }

    /// Builds a Number from canonical rational text "p/q" (lowest terms,
    /// q > 0) or an integer, plus its nearest double; used by the parser.
    /// Callers normally use parse_number() instead.
    static Number from_canonical_rational(std::string canonical, double nearest, bool exactly_double);

private:
    double value_;
    bool is_double_;
    std::string rational_;  // canonical "p/q" or "p" when !is_double_
};

/// Outcome of parsing a number from text.
struct NumberParse {
    bool ok = false;
    Number value;
    std::string error;  // empty when ok; otherwise the reason, e.g. "division by zero"
};

/// Resource limit: the most characters accepted in one numeric field
/// (docs/numeric.md, "Resource limits").
inline constexpr std::size_t max_number_chars = 100000;

/// Resource limit: the most bits in the numerator and in the denominator of
/// one input number, in lowest terms.  Every binary64 value qualifies (at most
/// 1024 and 1075 bits); so does any decimal of up to about 1,200 significant
/// digits.  Beyond it the exact solver's time grows past what a batch can
/// afford (docs/numeric.md, "Resource limits").
inline constexpr std::size_t max_number_bits = 4096;

/// How numeric text becomes a Number (docs/numeric.md, "Number modes").
enum class NumberMode : std::uint8_t {
    /// The rational number the text denotes, never rounded ("0.1" is 1/10).
    exact,
    /// The binary64 value nearest to the number the text denotes (round to
    /// nearest, ties to even, subnormals included), as strtod rounds it:
    /// the numbers a program that printed its doubles computed with.
    binary64,
};

/// Returns the exact value of `text`: a decimal ("0.1" is 1/10, "1e-3",
/// "-2.5E+7"), a C99 hexadecimal float ("0x1.8p+1"), an integer, or a
/// rational "p/q" whose parts are integers; or an error naming the reason.
/// Never rounds.  NaN, infinities, over-long fields and numbers of more than
/// max_number_bits bits (numerator or denominator) are errors.  Same as
/// parse_number(text, NumberMode::exact).
NumberParse parse_number(std::string_view text);

/// Returns the number `text` denotes (same grammar as above) read in `mode`.
/// NumberMode::exact: as parse_number(text).  NumberMode::binary64: the
/// binary64 value nearest to it, guaranteed equal to what strtod returns
/// for a decimal or hexadecimal float (ties to even; a value below half the
/// smallest subnormal is +0, and -0 is +0), and the correctly rounded p/q for
/// a rational; the result is always is_double().  A value whose rounding
/// overflows (magnitude >= 2^1024 - 2^970) is the error "the value overflows
/// binary64 ..."; the exponent limit and max_number_bits of exact mode do
/// not apply (the result is one double: "1e-400000" is +0, "1e400000"
/// overflows); max_number_chars does.
NumberParse parse_number(std::string_view text, NumberMode mode);

using Point = std::array<Number, 3>;

/// One reflection query: receiver S, light L, sphere centre C and radius R.
struct Query {
    Point s{};
    Point l{};
    Point center{Number(0.0), Number(0.0), Number(0.0)};
    Number radius{1.0};
};

/// A query whose inputs are binary64 values (the fast and certified paths).
struct DoubleQuery {
    std::array<double, 3> s{};
    std::array<double, 3> l{};
    std::array<double, 3> center{0.0, 0.0, 0.0};
    double radius = 1.0;
};

/// Returns the Query with the same exact values as `q`.
Query to_query(const DoubleQuery& q);

/// Returns true when every input of `q` is exactly a binary64 value (then the
/// fast path accepts it and the certified path can filter it).
bool is_double_query(const Query& q) noexcept;

/// Returns the DoubleQuery with exactly the values of `q` when every input is
/// exactly a binary64 value (is_double_query(q)), guaranteed nothing rounded;
/// std::nullopt otherwise (non_double_field(q) names the first such input).
std::optional<DoubleQuery> to_double_query(const Query& q) noexcept;

/// The names of the ten inputs, as in messages and the CSV header:
/// "sx","sy","sz","lx","ly","lz","cx","cy","cz","r".
inline constexpr std::array<const char*, 10> input_field_names = {"sx", "sy", "sz", "lx", "ly",
                                                                  "lz", "cx", "cy", "cz", "r"};

/// Returns the name (input_field_names) of the first input of `q` that is
/// not exactly a binary64 value, or nullptr when is_double_query(q).
const char* non_double_field(const Query& q) noexcept;

/// Returns normally when every input of `q` is finite; otherwise throws
/// std::invalid_argument naming the first non-finite field, e.g. "input sx
/// is NaN (every input must be finite)".  Every solver (solve_exact,
/// solve_certified, solve_fast, classify) calls it first.
void require_finite(const Query& q);
void require_finite(const DoubleQuery& q);

/// The three outcomes of a query (docs/classification.md).
enum class Status : std::uint8_t {
    reflects,  ///< exactly one reflection point N exists
    shadowed,  ///< S is outside or on the sphere, but no reflected ray from L reaches it
    invalid,   ///< the input violates R > 0, |L-C| > R or |S-C| >= R
};

/// Facts about a query; several may hold at once (docs/classification.md
/// gives each one's exact meaning and the precedence rules).
enum class Flag : std::uint16_t {
    light_not_outside = 1u << 0,   ///< |L-C| <= R
    receiver_inside = 1u << 1,     ///< |S-C| < R
    bad_radius = 1u << 2,          ///< R <= 0
    receiver_on_sphere = 1u << 3,  ///< |S-C| = R
    receiver_at_light = 1u << 4,   ///< S = L
    parallel = 1u << 5,            ///< S-C = t (L-C) with t > 0
    antiparallel = 1u << 6,        ///< S-C = t (L-C) with t < 0
    grazing = 1u << 7,             ///< S on the shadow boundary; N is the tangency point
    pole = 1u << 8,                ///< seed eq. (11) is 0/0 at the solution root
    multiple_root = 1u << 9,       ///< the solution is a repeated root of r(y)
    /// Ellipsoid only (docs/ellipsoid.md §6): the status and the other flags are exact, but N's
    /// rounding (or the certificate) was not decided within the precision cap: n is NaN and no
    /// enclosure is given, never a guess.  The sphere solver never sets it.
    undecided = 1u << 10,
};

/// A set of Flag values.
struct Flags {
    std::uint16_t bits = 0;
    bool has(Flag f) const noexcept { return (bits & static_cast<std::uint16_t>(f)) != 0; }
    void set(Flag f) noexcept { bits = static_cast<std::uint16_t>(bits | static_cast<std::uint16_t>(f)); }
    bool empty() const noexcept { return bits == 0; }
    friend bool operator==(Flags a, Flags b) noexcept { return a.bits == b.bits; }
    friend bool operator!=(Flags a, Flags b) noexcept { return a.bits != b.bits; }
};

/// Every flag, in the canonical output order.
inline constexpr std::array<Flag, 11> all_flags = {
    Flag::light_not_outside, Flag::receiver_inside, Flag::bad_radius, Flag::receiver_on_sphere,
    Flag::receiver_at_light, Flag::parallel, Flag::antiparallel, Flag::grazing,
    Flag::pole, Flag::multiple_root, Flag::undecided};

/// Returns the documented name of `s` ("reflects", "shadowed", "invalid").
const char* to_string(Status s) noexcept;
/// Returns the documented name of `f` (e.g. "light_not_outside").
const char* to_string(Flag f) noexcept;
/// Returns the names of the flags in `f`, in canonical order.
std::vector<std::string> flag_names(Flags f);
/// Returns the status named `name`, or false when no status has that name.
bool status_from_string(std::string_view name, Status& out) noexcept;
/// Returns the flag named `name`, or false when no flag has that name.
bool flag_from_string(std::string_view name, Flag& out) noexcept;

/// The exact status and flags of a query.
struct Classification {
    Status status = Status::invalid;
    Flags flags{};
};

/// One endpoint of an Enclosure: an exact number, held in binary where it
/// can be (docs/paths.md, "Enclosure endpoints").  Three forms, each with
/// its own exact text (the output format, docs/cli.md):
///   - hex dyadic: (-1)^neg m 2^e with m < 2^128, written in MPFR's "%Ra"
///     form ("0xb.504f333f9de64844p-4"; "0x0p+0" for zero): the certified
///     path's endpoints;
///   - dyadic rational: the same kind of value written as the canonical
///     rational "p/q" (lowest terms) or integer "p" ("3/4", "-2", "0"): the
///     certified path's exact points, e.g. a coordinate of C;
///   - text: any other exact text, kept on the heap (the exact path's MPFR
///     and rational endpoints, or text read back from a dataset).
/// Constructing one from text, comparing it with text and converting it to
/// std::string (text()) behave as the former std::string endpoint did; the
/// binary forms allocate nothing until text() is called.  Two endpoints
/// compare equal when their texts are equal.  Size: 32 bytes.
class Endpoint {
public:
    enum class Form : std::uint8_t { text, hex_dyadic, dyadic_rational };

    Endpoint() noexcept = default;
    Endpoint(const std::string& text);
    Endpoint(std::string&& text);
    Endpoint(const char* text);
    Endpoint(const Endpoint& o);
    Endpoint(Endpoint&& o) noexcept : bits_(o.bits_), text_(o.text_) { o.text_ = nullptr; }
    Endpoint& operator=(const Endpoint& o);
    Endpoint& operator=(Endpoint&& o) noexcept {
        if (this != &o) {
            release();
            bits_ = o.bits_;
            text_ = o.text_;
            o.text_ = nullptr;
        }
        return *this;
    }
    ~Endpoint() { release(); }

    /// The dyadic (-1)^neg (hi 2^64 + lo) 2^e in `form` (hex_dyadic or dyadic_rational).
    static Endpoint dyadic(Form form, bool neg, std::uint64_t hi, std::uint64_t lo, std::int32_t e) noexcept {
        Endpoint x;
        x.bits_ = Bits{form, neg, e, hi, lo};
        return x;
    }

    Form form() const noexcept { return bits_.form; }
    bool negative() const noexcept { return bits_.neg; }
    std::uint64_t mantissa_hi() const noexcept { return bits_.hi; }
    std::uint64_t mantissa_lo() const noexcept { return bits_.lo; }
    std::int32_t exponent() const noexcept { return bits_.e; }

    /// True for the default (text form, empty text): no endpoint.
    bool empty() const noexcept { return bits_.form == Form::text && (!text_ || text_->empty()); }

    /// Returns the exact text.
    std::string text() const;
    operator std::string() const { return text(); }
    /// The stored text of the text form (empty for the binary forms).
    std::string_view stored_text() const noexcept { return text_ ? std::string_view(*text_) : std::string_view(); }

    friend bool operator==(const Endpoint& a, const Endpoint& b);
    friend bool operator!=(const Endpoint& a, const Endpoint& b) { return !(a == b); }
    friend bool operator==(const Endpoint& a, const std::string& b) { return a.text() == b; }
    friend bool operator!=(const Endpoint& a, const std::string& b) { return !(a == b); }
    friend bool operator==(const std::string& a, const Endpoint& b) { return b == a; }
    friend bool operator!=(const std::string& a, const Endpoint& b) { return !(b == a); }
    friend bool operator==(const Endpoint& a, const char* b) { return a.text() == b; }
    friend bool operator!=(const Endpoint& a, const char* b) { return !(a == b); }
    friend bool operator==(const char* a, const Endpoint& b) { return b == a; }
    friend bool operator!=(const char* a, const Endpoint& b) { return !(b == a); }
    friend std::string operator+(const std::string& a, const Endpoint& b) { return a + b.text(); }
    friend std::string operator+(const Endpoint& a, const std::string& b) { return a.text() + b; }
    friend std::string operator+(const char* a, const Endpoint& b) { return a + b.text(); }
    friend std::string operator+(const Endpoint& a, const char* b) { return a.text() + b; }
    friend std::ostream& operator<<(std::ostream& os, const Endpoint& e);

private:
    struct Bits {
        Form form = Form::text;
        bool neg = false;
        std::int32_t e = 0;
        std::uint64_t hi = 0, lo = 0;
    };
    void release() noexcept;
    Bits bits_{};
    std::string* text_ = nullptr;  // the text form's text (owned; null: empty)
};

/// A closed interval [lo, hi] guaranteed to contain one real coordinate.
/// Endpoints are exact (Endpoint): their text is a hexadecimal float
/// ("0x1.6a09e667f3bccp-1", "0xb.504f333f9de64844p-4") or a rational "p/q" /
/// integer.  lo == hi (same text) means the value is exactly that number.
struct Enclosure {
    Endpoint lo;
    Endpoint hi;
};

/// The algebraic description of the solution: y is the unique root of the
/// square-free integer polynomial `factor` inside the isolating interval
/// [lo, hi] (rationals as exact text), and N = C + x (S-C) + y (L-C)
/// (docs/derivation.md, "Algebraic description").  `kind` says which of the
/// documented representations applies ("quartic_factor", "pole",
/// "parallel", "receiver_on_sphere").
struct AlgebraicDescription {
    std::string kind;
    std::vector<std::string> factor;  ///< integer coefficients, constant term first
    std::string lo, hi;               ///< isolating interval for y (for "pole": y exactly, lo == hi)
    std::string x_expression;          ///< how x follows from y, in words/formula
};

/// The certified answer to one query.
struct Result {
    Classification classification;
    /// Valid only when status == reflects: each coordinate of N, correctly
    /// rounded to binary64 (to nearest, ties to even).
    std::array<double, 3> n{};
    /// Valid only when status == reflects: enclosures of N's coordinates in
    /// the original coordinates, each of width <= 2^-bits.
    std::array<Enclosure, 3> enclosure{};
    /// True when N is rational and the enclosures are exact points.
    bool n_exact = false;
    /// Present when requested and status == reflects.
    bool has_algebraic = false;
    AlgebraicDescription algebraic{};
    /// Empty for an answer; non-empty only in results of solve_batch when
    /// this record's solve failed (names the reason: "memory exhausted", a
    /// resource limit, the fast path's binary64 requirement ...); then nothing
    /// else in this Result is meaningful.
    std::string error;
};

/// The paths a query can take (docs/paths.md).
enum class Path : std::uint8_t {
    exact,      ///< exact arithmetic throughout (CGAL algebraic kernel, GMP, MPFR)
    certified,  ///< floating point with proofs; exact only where a proof fails
    fast,       ///< double arithmetic; exact classification, approximate N
};

/// Options for solving.
struct SolveOptions {
    /// Enclosure width bound: each enclosure has width <= 2^-bits.
    /// 1 <= bits <= max_bits.
    int bits = 64;
    bool want_enclosure = true;
    bool want_algebraic = false;
};

/// The largest accepted `bits`.
inline constexpr int max_bits = 100000;

}  // namespace alhazen
