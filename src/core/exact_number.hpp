// alhazen core — exact numbers: conversion of inputs to GMP rationals, exact
// text of rationals and dyadics, and arithmetic in a quadratic field Q(sqrt d).
//
// Derivation: a binary64 value is the dyadic rational it denotes (mpq_set_d is
// exact); non-double inputs carry canonical "p/q" text (docs/numeric.md).
// Q(sqrt d): elements p + q*sqrt(d) with p, q, d rational, d >= 0; the sign of
// p + q*sqrt(d) is decided exactly by comparing p^2 with q^2 d when the signs
// of p and q differ.  A field whose d is the square of a rational is
// "collapsed" (normalize_field): every element then becomes rational (q = 0,
// d = 0), so "q == 0" always means "the value is rational".
// Internal header: GMP and MPFR types allowed.
#pragma once

#include <gmpxx.h>
#include <mpfr.h>

#include <string>

#include "alhazen/types.hpp"

namespace alhazen::core {

/// Returns the exact rational value of `n`; throws std::invalid_argument when
/// `n` holds a NaN or an infinity.
mpq_class to_mpq(const Number& n);

/// Returns the canonical text of `v`: "p/q" in lowest terms with q > 1, or "p".
std::string rational_text(const mpq_class& v);

/// Returns the exact text of the dyadic value of `x` as a C99 hexadecimal
/// float ("0x1.8p+1", "-0x1p-3", "0x0p+0"); `x` must be finite.
std::string hex_text(const mpfr_t x);

/// MPFR's "%Ra" text of the finite nonzero z, byte for byte what mpfr_asprintf("%Ra") writes
/// (tests/paths/test_continuation.cpp compares them): [-]0x<lead digit 1-f>[.<hex digits,
/// trailing zeros dropped>]p<+|-><decimal e>, e a multiple of 4 (core::write_hex_dyadic's form
/// for 128-bit dyadics).  hex_text and ra_text are written from z's limbs (no printf, no GMP
/// string conversion).
std::string ra_text(mpfr_srcptr z);

/// Returns true and sets `root` when `d` (>= 0) is the square of a rational.
bool rational_sqrt(const mpq_class& d, mpq_class& root);

/// An element p + q*sqrt(d) of Q(sqrt d); d belongs to the context.
struct Quad {
    mpq_class p{0}, q{0};
    Quad() = default;
    Quad(mpq_class p_, mpq_class q_) : p(std::move(p_)), q(std::move(q_)) {}
    explicit Quad(const mpq_class& p_) : p(p_), q(0) {}
};

/// Returns the exact sign (-1, 0, +1) of p + q*sqrt(d), d >= 0.
int quad_sign(const Quad& v, const mpq_class& d);
Quad quad_add(const Quad& a, const Quad& b);
Quad quad_sub(const Quad& a, const Quad& b);
Quad quad_mul(const Quad& a, const Quad& b, const mpq_class& d);
Quad quad_scale(const Quad& a, const mpq_class& k);
/// Returns a/b exactly; b must be nonzero (std::logic_error otherwise).
Quad quad_div(const Quad& a, const Quad& b, const mpq_class& d);

}  // namespace alhazen::core
