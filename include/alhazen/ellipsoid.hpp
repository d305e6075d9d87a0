// alhazen — the reflection point on an ellipsoid (docs/ellipsoid.md).
//
// An axis-aligned ellipsoid E with centre C and semi-axes (A, B, C3) along
// x, y, z: E = { X : sum_i (X_i - C_i)^2 / A_i^2 <= 1 }.  Every input is an
// exact Number, as for the sphere.  The statuses and flags are those of the
// sphere (types.hpp) with the meanings of docs/ellipsoid.md, "Classification";
// on A = B = C3 = R they are exactly the sphere's.  Plain value types only.
// Errors: a NaN or infinite input throws std::invalid_argument naming the
// field ("input sx is NaN ..."), bits outside [1, max_bits] throws
// std::invalid_argument.  An N whose rounding (or certificate) the solver could
// not decide within its precision cap (docs/ellipsoid.md, "Undecided") is a
// Result with the exact status and flags plus Flag::undecided, N = NaN and no
// enclosure — never a guess.
#pragma once

#include <array>
#include <string>

#include "alhazen/paths.hpp"
#include "alhazen/types.hpp"

namespace alhazen {

/// One reflection query on an ellipsoid: receiver S, light L, centre and
/// semi-axes (along x, y, z).  The default is the unit sphere at the origin.
struct EllipsoidQuery {
    Point s{};
    Point l{};  ///< the light; with l_is_direction, the direction towards a light at infinity
    Point center{Number(0.0), Number(0.0), Number(0.0)};
    Point axes{Number(1.0), Number(1.0), Number(1.0)};
    /// A light at infinity (the sun): l is a direction (any positive multiple; not
    /// translated by the centre), the incoming rays travel along -l (docs/ellipsoid.md §8).
    bool l_is_direction = false;
};

/// The names of the twelve inputs of an ellipsoid record, in record order:
/// "sx","sy","sz","lx","ly","lz","cx","cy","cz","a","b","c".
inline constexpr std::array<const char*, 12> ellipsoid_field_names = {"sx", "sy", "sz", "lx", "ly", "lz",
                                                                      "cx", "cy", "cz", "a",  "b",  "c"};

/// Returns the semi-axes (a, a, b) of a named geodetic datum, as exact
/// rationals, and true; false for an unknown name.  Names: "wgs84"
/// (a = 6378137 m, 1/f = 298.257223563) and "grs80" (a = 6378137 m,
/// 1/f = 298.257222101), with b = a (1 - f) exactly.
bool ellipsoid_datum(const std::string& name, Point& axes);

/// Returns the exact status and flags of the query (docs/ellipsoid.md).
Classification classify_ellipsoid(const EllipsoidQuery& q);

/// Returns the certified answer: status and flags as classify_ellipsoid; when
/// reflects, N correctly rounded to binary64 and (opt.want_enclosure)
/// enclosures of width <= 2^-opt.bits.  Path::exact: the certified MPFR method
/// of docs/ellipsoid.md (§4, "Certification"), no floating-point shortcut.
/// Path::certified: the floating-point filter first (§9: double-double interval
/// Krawczyk), the MPFR method when the filter cannot decide; the same status,
/// flags, N and n_exact as Path::exact (enclosure endpoints may differ: each
/// contains N and has width <= 2^-bits).  Path::fast: see solve_ellipsoid_fast.
/// opt.want_algebraic is not supported (ignored: has_algebraic stays false).
Result solve_ellipsoid(const EllipsoidQuery& q, Path path = Path::certified, const SolveOptions& opt = {});

/// As above; on Path::certified, stats (when not null) counts the queries, the
/// classifications the filter left to GMP and the answers it left to the MPFR
/// method, by reason (docs/ellipsoid.md §9 lists what each FallbackReason means here).
Result solve_ellipsoid(const EllipsoidQuery& q, Path path, const SolveOptions& opt, CertifiedStats* stats);

/// The fast path: exact classification (the filter's interval predicates, else
/// GMP), N approximated by Newton's method on the KKT system in double with a
/// last step in double-double (docs/ellipsoid.md §7); no enclosure.  Any exact
/// inputs are accepted.  N is never NaN for a reflecting query unless the flag
/// undecided is set: when the double iteration does not converge, the certified
/// N is returned (or NaN with Flag::undecided, as the certified path).
FastResult solve_ellipsoid_fast(const EllipsoidQuery& q);

/// Quantities GNSS users need, derived from a reflecting Result (docs/ellipsoid.md,
/// "Derived quantities").  Computed in MPFR at 256 bits from the correctly rounded N
/// (r.n) and the exact inputs, then rounded to binary64: accurate, not certified (N's
/// rounding, at most half an ulp per coordinate, is the dominant error).
struct DerivedQuantities {
    double elevation_deg = 0;             ///< angle between the incoming ray and the tangent plane at N
    double excess_delay = 0;              ///< |L - N| + |N - S| - |L - S|, input units
    std::array<double, 3> normal{};       ///< outward unit normal at N
    std::array<double, 3> reflected{};    ///< unit direction of the reflected ray, 2 (u.n) n - u
    bool geodetic = false;                ///< true when A = B (an ellipsoid of revolution)
    double lat_deg = 0, lon_deg = 0, h = 0;  ///< geodetic latitude/longitude of N (h = 0: N is on E)
};

/// Returns the derived quantities at the reflection point n of q (n = Result::n of a
/// reflecting solve_ellipsoid or solve_ellipsoid_fast); std::invalid_argument when n is
/// not finite or degenerate (n = L, or n = C).
DerivedQuantities ellipsoid_derived(const EllipsoidQuery& q, const std::array<double, 3>& n);

/// One derived quantity, certified (docs/ellipsoid.md, "Certified enclosures of the derived
/// quantities"): an enclosure guaranteed to contain the quantity of the true reflection point N
/// (not of N's rounding), and the quantity's correctly rounded binary64 value when the enclosure
/// decides it.
struct CertifiedValue {
    Enclosure enclosure;       ///< exact endpoints (hex floats, or "0" for the exact zero)
    bool rounded_ok = false;   ///< true: `rounded` is the correctly rounded value (to nearest, ties to even)
    double rounded = 0;        ///< when !rounded_ok: the rounding of the enclosure's midpoint, not certified
};

/// The certified derived quantities of a reflecting query; the members mean what those of
/// DerivedQuantities mean.  Each enclosure has width <= 2^-bits in its own unit (degrees, input
/// units, or none).  lon_deg is an interval of angles modulo 360: when N's box straddles the
/// antimeridian (N - C in the half-plane x < 0 with y of either sign) its upper end may exceed 180
/// (a value above 180 stands for that value minus 360).  h is exactly 0 (N is on E).
struct DerivedEnclosures {
    int bits = 64;
    CertifiedValue elevation_deg, excess_delay;
    std::array<CertifiedValue, 3> normal, reflected;
    bool geodetic = false;  ///< true when A = B: lat_deg, lon_deg and h are given
    CertifiedValue lat_deg, lon_deg, h;
};

/// Returns enclosures guaranteed to contain the derived quantities of q's true reflection point,
/// each of width <= 2^-bits, with their correctly rounded doubles where the enclosures decide them
/// (N's enclosure from solve_ellipsoid(q, path) at escalating precision; path certified or exact).
/// Throws std::invalid_argument when q does not reflect, path is Path::fast or bits is outside
/// [1, max_bits]; std::runtime_error when N is undecided (Flag::undecided) or the width is not
/// reached within the precision cap.
DerivedEnclosures ellipsoid_derived_enclosures(const EllipsoidQuery& q, Path path = Path::certified, int bits = 64);

/// The same for the sphere query q (N's enclosure from solve(q, path); the quantities of the
/// ellipsoid R, R, R, so lat/lon are those of N - C).
DerivedEnclosures sphere_derived_enclosures(const Query& q, Path path = Path::certified, int bits = 64);

}  // namespace alhazen
