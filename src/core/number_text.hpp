// alhazen core — the one module for binary64 text and binary64 ordering
// (docs/cli.md "JSON Lines output", docs/paths.md "Contracts"; used by core,
// paths, formats, datasets and cli).
//
// Two hexadecimal forms, both exact, both kept byte for byte as the outputs
// have always printed them:
//   - hex_double / write_hex_double: a binary64 value in the C99 / glibc "%a"
//     form, "[-]0x1.<hex digits, trailing zeros dropped>p<+|->E" (normal),
//     "[-]0x0.<hex digits>p-1022" (subnormal), "0x0p+0" / "-0x0p+0" (zeros);
//     used for N ("n", CSV n_*) and for dataset inputs;
//   - hex_dyadic: a dyadic k 2^e in MPFR's "%Ra" form, leading hex digit 1-f
//     (not normalised to 1), binary exponent a multiple of 4, no trailing
//     zeros, "0x0p+0" for zero; used for the certified path's enclosure
//     endpoints (e.g. "0xb.5p-4").  (The exact path's endpoints are MPFR
//     values printed by core::hex_text, exact_number.hpp, in the normalised
//     "0x1." form.)
// Non-finite values (never an answer, but a rounding can overflow) are
// "Infinity", "-Infinity" and "NaN" in both hex_double and shortest_decimal
// (docs/cli.md, "Infinities").
// One ordering of binary64 values: binary64_ordinal (±0 the same, adjacent
// values one apart), from which binary64_order (-0 just below +0, a strict
// total order of the non-NaN values) and ulp_distance are derived.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "alhazen/types.hpp"

namespace alhazen::core {

__extension__ typedef __int128 i128;

/// The most characters write_hex_double and write_shortest_decimal write.
inline constexpr std::size_t max_double_text = 32;

/// The allocation-free reading of one numeric field (no GMP; file comment of
/// number_parse.cpp): returns true and sets d when `text`, read in `mode`, is
/// a number parse_number(text, mode) gives as the binary64 value d (+0 for
/// any zero); false when the exact parser must decide (a value that is not a
/// binary64 value in exact mode, a hex float of more than 53 significant
/// bits or of more than 16 significant hex digits, a rational, any error).
bool read_binary64(std::string_view text, NumberMode mode, double& d) noexcept;

/// Returns the signed count of binary64 values from 0 to d: +0 and -0 are 0,
/// the smallest subnormal 1, -x is -ordinal(x), +inf one above DBL_MAX;
/// guaranteed monotone (a < b implies ordinal(a) < ordinal(b) unless a, b are
/// both zeros).  NaN: unspecified.
std::int64_t binary64_ordinal(double d) noexcept;

/// Returns the position of d in the ordered sequence of binary64 values with
/// -0 just below +0 (-0 is -1, +0 is 0): strictly monotone on non-NaN values.
std::int64_t binary64_order(double d) noexcept;

/// Returns the number of binary64 steps between a and b (|ordinal(a) -
/// ordinal(b)|; 0 for -0 vs +0), or UINT64_MAX when either is not finite.
std::uint64_t ulp_distance(double a, double b) noexcept;

/// Writes `d` in the "%a" form (header) at p, at most max_double_text chars,
/// no terminator; returns the end.  Byte-equal to glibc's snprintf("%a").
/// The caller provides max_double_text bytes at p: the fraction's digits
/// are stored sixteen at a time, so bytes past the returned end (within
/// max_double_text of p) may be overwritten.
char* write_hex_double(char* p, double d) noexcept;

/// Returns the text write_hex_double writes.
std::string hex_double(double d);

/// Writes the shortest decimal that reads back (strtod) as `d`, as
/// std::to_chars writes it, at p (at most max_double_text chars; non-finite
/// as in the header); returns the end.
char* write_shortest_decimal(char* p, double d) noexcept;

/// Returns the text write_shortest_decimal writes.
std::string shortest_decimal(double d);

__extension__ typedef unsigned __int128 u128;

/// The exponents write_dyadic_rational accepts: |e| <= max_dyadic_exponent.
inline constexpr int max_dyadic_exponent = 1200;
/// The most characters write_hex_dyadic or write_dyadic_rational writes.
inline constexpr std::size_t max_dyadic_text = 448;

/// Writes (-1)^neg m 2^e in MPFR's "%Ra" form (below) at p, at most
/// max_dyadic_text chars, no terminator; returns the end.
char* write_hex_dyadic(char* p, bool neg, u128 m, int e) noexcept;

/// Writes (-1)^neg m 2^e (|e| <= max_dyadic_exponent) as its canonical
/// rational text: "p/q" in lowest terms with q a power of two > 1, or the
/// integer "p" (decimal; "0" for zero, never "-0"), at most
/// max_dyadic_text chars; returns the end.  Equal to rational_text of the
/// same value (core/exact_number.hpp), without GMP or allocation.
char* write_dyadic_rational(char* p, bool neg, u128 m, int e) noexcept;

/// Writes the text of a binary-form Endpoint (hex_dyadic: write_hex_dyadic;
/// dyadic_rational: write_dyadic_rational) at p; writes nothing for the
/// text form (its text is stored_text()); returns the end.
char* write_endpoint(char* p, const Endpoint& x) noexcept;

/// Returns the hex_dyadic Endpoint of k 2^e (|k| < 2^127): its text is hex_dyadic(k, e).
inline Endpoint dyadic_endpoint(i128 k, int e) noexcept {
    const u128 u = k < 0 ? static_cast<u128>(-(k + 1)) + 1 : static_cast<u128>(k);
    return Endpoint::dyadic(Endpoint::Form::hex_dyadic, k < 0, static_cast<std::uint64_t>(u >> 64),
                            static_cast<std::uint64_t>(u), e);
}

/// Returns the dyadic_rational Endpoint of the finite binary64 value d: its
/// text is the canonical rational of d ("0" for both zeros), as
/// rational_text(mpq_class(d)) writes it.
Endpoint double_endpoint(double d) noexcept;

/// Returns the exact text of k 2^e in MPFR's "%Ra" form (header),
/// guaranteed equal to mpfr_asprintf("%Ra") of that value
/// (tests/paths/test_certified.cpp checks it against MPFR).
std::string hex_dyadic(i128 k, int e);

}  // namespace alhazen::core
