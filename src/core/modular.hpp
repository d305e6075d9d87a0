// alhazen core — modular arithmetic for the rational-root tests of the exact
// and certified paths (docs/paths.md, "Irrationality certificate").
//
// Argument (used by core/refinement.cpp and paths/irrationality.cpp): for a
// polynomial f with integer coefficients and a prime p not dividing its
// leading coefficient, a rational root P/Q of f (Q | lc(f)) reduces to a root
// of f modulo p.  So a prime p with lc(f) != 0 mod p and no root of f mod p
// proves that f has no rational root.  Every modulus here is below 2^32, so
// products of two residues fit in 64 bits.  Degenerate cases: p = 1 gives the
// residue 0 everywhere (powmod returns 0); an empty coefficient list has no
// leading coefficient and proves nothing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/quartic.hpp"

namespace alhazen::core {

/// The odd primes the rational-root tests try, in order (3 is left out: the
/// quartic r of docs/classification.md always has a root modulo 3).
inline constexpr unsigned small_primes[] = {5,  7,  11, 13, 17, 19, 23, 29, 31,  37,  41,  43,  47,  53,  59,
                                            61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};

/// Returns b^e mod m (m >= 1, m < 2^32), guaranteed in [0, m).
std::uint64_t powmod(std::uint64_t b, std::uint64_t e, std::uint64_t m) noexcept;

/// Returns true only if the polynomial c[0] + c[1] y + ... + c[n-1] y^(n-1)
/// (residues already reduced modulo the prime p < 2^32) has a nonzero leading
/// coefficient and no root modulo p; false otherwise (nothing proved).
bool no_root_mod(const std::uint64_t* c, std::size_t n, std::uint64_t p) noexcept;

/// Returns true only if f (degree <= 7) certainly has no rational root: some
/// prime of small_primes leaves f without a root modulo p (no_root_mod);
/// false means "not proved".
bool no_rational_root_mod(const ZPoly& f);

}  // namespace alhazen::core
