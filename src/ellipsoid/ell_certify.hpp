// alhazen ellipsoid — the certificate: Krawczyk's test on the KKT system in
// MPFR interval arithmetic, at any precision (docs/ellipsoid.md §4).
//
// z = (X, mu) in scaled coordinates, F(z) = (u + v - mu D X, (q(X) - 1)/2)
// (ell_approx.hpp).  With m an approximate zero, Z = m + [-r, r]^4, J(Z) an
// interval enclosure of F's Jacobian over Z and Y any real 4x4 matrix
// (here an approximate inverse of J(m)):
//   K(Z) = m - Y F(m) + (I - Y J(Z)) (Z - m)  inside int Z
// implies that F has exactly one zero in Z, and it lies in K(Z) (Krawczyk
// 1969, Moore 1977).  If moreover mu > 0 on K(Z), the zero is a KKT point
// of the convex problem min f on E with a positive multiplier, hence the
// unique minimiser of f on E, hence the reflection point (docs/ellipsoid.md
// §1, Theorem E1 and Lemma E3).  |l - X| and |s - X| are proved > 0 on Z
// (their interval square roots must have positive lower ends).
// Approximation: approximate_kkt in double, then Newton's method in MPFR at
// doubling precision (F and J evaluated at the thin interval of m, their
// midpoints used, Y the inverse of mid J(m) by Gauss-Jordan elimination).
// Any failed step returns false; nothing uncertified is ever returned.
// Internal header: GMP/MPFR types allowed.
#pragma once

#include <mpfr.h>

#include <memory>

#include "ellipsoid/ell_internal.hpp"

namespace alhazen::ellipsoid {

/// Certified enclosures of N (original coordinates) at increasing precision.
class Certifier {
public:
    explicit Certifier(const ExactSetup& st);
    ~Certifier();
    Certifier(const Certifier&) = delete;
    Certifier& operator=(const Certifier&) = delete;

    /// Returns true and encloses N_i (original units) in [lo_i, hi_i] at
    /// working precision about `prec` bits plus the scale exponent; the width
    /// is about 2^(e + 16 - prec).  False when the certificate failed.
    bool certify(long prec);

    /// certify(prec) from a given approximation (docs/ellipsoid.md §9 step 6): the
    /// scaled KKT point X_i = (hi_i + lo_i) 2^shift, mu 2^shift (the filter's
    /// double-double point, in a scaling 2^shift times this setup's), one Newton step
    /// at the working precision, then Krawczyk's test; when that fails, certify(prec)
    /// (Newton's method from there).  The setup's invariants are not used.
    bool certify_from(const double hi[3], const double lo[3], double mu, long shift, long prec);

    /// The enclosure of N_i from the last successful certify (MPFR values).
    void get(int i, mpfr_t lo, mpfr_t hi) const;

    /// The enclosure of the multiplier (scaled problem), for tests.
    void multiplier(mpfr_t lo, mpfr_t hi) const;

    /// Precision of the last success (0: none yet).
    long certified_prec() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> p_;
};

}  // namespace alhazen::ellipsoid
