// alhazen paths — the closed-form solutions of the degenerate classes in
// double-double interval arithmetic, correctly rounded when the enclosure
// decides the rounding (docs/paths.md, "Degenerate inputs in floating point").
//
// With the exact scaled differences s, l (ExactDiffs, kernel.hpp), r = R
// scaled, and up the power of two that undoes the scaling:
//   parallel:  N = C + up (r l / sqrt K),          K = l.l
//   grazing:   N = L + up (t d),  d = s - l,  t = (K - B) / (d.d) = -(l.d)/(d.d)
//   pole:      N = C + up (x s + y0 l),  y0 = -R^2/(2B),  x = R^2 (1 + sqrt D)/(2A),
//              D = 1 + 2A/R^2 + A/B  (>= 4 for the pole solution)
//   (S on the sphere, N = S, needs no arithmetic.)
// Each coordinate is enclosed rigorously by the DI operations of
// interval.hpp (di_div and di_sqrt enclose their error a posteriori from a
// rigorous residual); a coordinate that is an input exactly (l_i = 0:
// N_i = C_i; S_i = L_i at grazing: N_i = L_i; s_i = l_i = 0 at the pole:
// N_i = C_i) is marked exact.  The rounding test di_round_nearest then gives
// the correctly rounded coordinate or declines (the caller asks GMP), so the
// bits are those of the exact path whenever this answers.
// Irrationality (for the certified path's n_exact and enclosure form):
// parallel coordinates with l_i != 0 are irrational iff K is not a rational
// square; pole coordinates with s_i != 0 iff D is not, i.e. iff
// w B is not (D = w B R^2 / (B R^2)^2, w = R^2 (A + B) + 2AB).  A dyadic
// rational that is a square maps to a square modulo every odd prime p
// (reduction Z[1/2] -> F_p is a ring homomorphism), so a prime for which its
// residue is a non-residue (Euler's criterion) proves it is not a square; when no prime does, the value
// is tested for being a square exactly (GMP) and, if it is one, N is rational
// (nonsquare_proved, degenerate.cpp).
#pragma once

#include <array>
#include <string>

#include "alhazen/types.hpp"
#include "paths/interval.hpp"
#include "paths/kernel.hpp"

namespace alhazen::paths {

/// The degenerate classes with a closed form evaluated here.
enum class ClosedKind { parallel, grazing, pole };

/// Enclosures of N's coordinates; exact[i]: coordinate i is exactly n[i].m.h.
struct ClosedN {
    std::array<DI, 3> n;
    std::array<bool, 3> exact{};
};

/// Returns the closed-form kind of a reflecting classification's flags
/// (parallel, grazing, pole in the exact path's order), false for others.
inline bool closed_kind_of(Flags fl, ClosedKind& k) noexcept {
    if (fl.has(Flag::parallel)) k = ClosedKind::parallel;
    else if (fl.has(Flag::receiver_on_sphere)) return false;
    else if (fl.has(Flag::grazing)) k = ClosedKind::grazing;
    else if (fl.has(Flag::pole)) k = ClosedKind::pole;
    else return false;
    return true;
}

/// Encloses N for a reflecting input of class `kind` (see the header);
/// false when a magnitude guard fails (callers fall back).
template <bool F>
ALHAZEN_INLINE bool closed_form_n(const DoubleQuery& q, const ExactDiffs& e, double up, ClosedKind kind,
                                  ClosedN& out) noexcept {
    if (!e.exact || !(e.r >= 0x1p-400) || !(up >= 0x1p-1000 && up <= 0x1p1000)) return false;
    std::array<DI, 3> S, L;
    for (int i = 0; i < 3; ++i) {
        S[i] = di_exact(e.s[i]);
        L[i] = di_exact(e.l[i]);
    }
    auto zero = [](DD v) { return v.h == 0.0 && v.l == 0.0; };
    auto set_exact = [&out](int i, double v) {
        out.n[i] = di_exact(v + 0.0);  // an exact 0 is +0
        out.exact[i] = true;
    };
    switch (kind) {
        case ClosedKind::parallel: {
            DI k = di_exact(0.0);
            for (int i = 0; i < 3; ++i) k = di_add<F>(k, di_mul<F>(L[i], L[i]));
            const DI ratio = di_div<F>(di_exact(e.r), di_sqrt<F>(k));
            for (int i = 0; i < 3; ++i) {
                if (zero(e.l[i])) set_exact(i, q.center[i]);
                else out.n[i] = di_add_d<F>(di_scale(di_mul<F>(L[i], ratio), up), q.center[i]);
            }
            break;
        }
        case ClosedKind::grazing: {
            std::array<DI, 3> d;
            DI ld = di_exact(0.0), dd = di_exact(0.0);
            for (int i = 0; i < 3; ++i) {
                d[i] = di_sub<F>(S[i], L[i]);
                ld = di_add<F>(ld, di_mul<F>(L[i], d[i]));
                dd = di_add<F>(dd, di_mul<F>(d[i], d[i]));
            }
            const DI t = di_div<F>(DI{DD{-ld.m.h, -ld.m.l}, ld.r}, dd);
            for (int i = 0; i < 3; ++i) {
                if (q.s[i] == q.l[i]) set_exact(i, q.l[i]);
                else out.n[i] = di_add_d<F>(di_scale(di_mul<F>(t, d[i]), up), q.l[i]);
            }
            break;
        }
        case ClosedKind::pole: {
            DI a = di_exact(0.0), b = di_exact(0.0);
            for (int i = 0; i < 3; ++i) {
                a = di_add<F>(a, di_mul<F>(S[i], S[i]));
                b = di_add<F>(b, di_mul<F>(S[i], L[i]));
            }
            const DI r2 = di_exact(dd_exact_prod<F>(e.r, e.r));
            const DI dsc = di_add_d<F>(di_add<F>(di_mul_d<F>(di_div<F>(a, r2), 2.0), di_div<F>(a, b)), 1.0);
            const DI x = di_div<F>(di_mul<F>(di_add_d<F>(di_sqrt<F>(dsc), 1.0), r2), di_mul_d<F>(a, 2.0));
            const DI y0 = di_div<F>(r2, di_mul_d<F>(b, -2.0));
            for (int i = 0; i < 3; ++i) {
                if (zero(e.s[i]) && zero(e.l[i])) set_exact(i, q.center[i]);
                else
                    out.n[i] = di_add_d<F>(di_scale(di_add<F>(di_mul<F>(x, S[i]), di_mul<F>(y0, L[i])), up),
                                           q.center[i]);
            }
            break;
        }
    }
    return true;
}

/// Returns true when coordinate i of the grazing point T is exactly 0, decided
/// by expansions (expansion.hpp): T_i |d|^2 = L_i |d|^2 - (l.d) d_i, degree 3
/// in exact pairs, every nonzero component in [2^-280, 2^300] (else false,
/// nothing proved: products stay normal, so the expansions are exact).
bool grazing_coordinate_is_zero(const DoubleQuery& q, int i) noexcept;

/// Returns true when coordinate i of the pole solution N = C + x s + y0 l is
/// exactly 0, decided in exact integer arithmetic for small dyadic inputs
/// (degenerate_int.hpp; false otherwise, nothing proved): N_i is rational
/// when s_i = 0 or D is a rational square, and only then can it be 0.
bool pole_coordinate_is_zero(const DoubleQuery& q, int i) noexcept;

/// Sets n to the correctly rounded N from the enclosures (exact coordinates
/// as they are); false when a rounding test declines.  A grazing or pole
/// coordinate whose enclosure contains 0 is tested for being exactly 0 (then
/// +0, as RN(0)); T is rational, and so is the pole's N_i when s_i = 0, so
/// that case is common on integer geometry.
inline bool round_closed(const DoubleQuery& q, ClosedKind kind, const ClosedN& c, std::array<double, 3>& n) noexcept {
    for (int i = 0; i < 3; ++i) {
        if (c.exact[i]) {
            n[i] = c.n[i].m.h;
        } else if (!di_round_nearest(c.n[i], n[i])) {
            const bool may_be_zero = std::fabs(c.n[i].m.h) <= c.n[i].r;
            if (!(may_be_zero && ((kind == ClosedKind::grazing && grazing_coordinate_is_zero(q, i)) ||
                                  (kind == ClosedKind::pole && pole_coordinate_is_zero(q, i)))))
                return false;
            n[i] = 0.0;
        }
    }
    return true;
}

/// The certified path's facts about a closed form's coordinates: rational[i]
/// (the exact path reports it as a point, with the endpoint text[i] when
/// want_text: the exact path's rational text) or proved irrational; false
/// when neither could be decided (the caller falls back).  Small dyadic
/// inputs (degenerate_int.hpp) are decided in exact integer arithmetic
/// (a rational square root tested exactly, the rational texts written from
/// 128-bit fractions); others, or an intermediate beyond 126 bits, use the
/// modular proof and GMP as before.
struct ClosedFacts {
    std::array<bool, 3> rational{};
    std::array<Endpoint, 3> text;
};
/// (use_integers false: the modular proof and GMP only, for the tests.)
bool closed_facts(const DoubleQuery& q, ClosedKind kind, const ClosedN& c, bool want_text, ClosedFacts& out,
                  bool use_integers = true);

/// Returns true only when the dyadic rational value `which` of q (0: K =
/// |L-C|^2; 1: w B with w = R^2 (A+B) + 2AB) is certainly not a rational
/// square (a non-residue modulo one of sixteen primes near 2^31).
bool nonsquare_proved(const DoubleQuery& q, int which) noexcept;

}  // namespace alhazen::paths
