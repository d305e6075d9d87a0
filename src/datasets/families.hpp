// Deterministic, counter-based case generators for the reference datasets
// (docs/datasets.md, "Families").
//
// Record `index` of family `f` under `seed` is a pure function of
// (seed, name of f, index): a splitmix64 stream keyed by those three values
// and used only for that record.  Sharding by index ranges is therefore
// trivial and every run is reproducible.  Only IEEE-754 operations that are
// correctly rounded (+, -, *, /, sqrt, ldexp, nextafter) are used, never libm
// transcendental functions, so the records are the same on every conforming
// machine.  Every coordinate is a finite binary64 value, hence an exact
// dyadic rational.
//
// The exactly degenerate families (shadow boundary, parallel, antiparallel,
// on the sphere, pole, repeated root, shadowed, invalid) are built from
// integer geometry (integer quaternion rotations, Pythagorean quadruples,
// integer tangent directions) scaled by powers of two, so the degeneracy holds
// exactly for the double inputs.  For those cases the generator also states
// the classification it constructed (`Intent`), an expectation independent of
// the classifier.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "alhazen/ellipsoid.hpp"
#include "alhazen/types.hpp"

namespace alhazen::datasets {

/// The case families, in canonical output order.
enum class Family : std::uint8_t {
    generic_near,        ///< |S-C|, |L-C| in [1.01R, 2R], unit sphere
    generic_mid,         ///< |S-C|, |L-C| in [2R, 100R], unit sphere
    generic_far,         ///< |S-C|, |L-C| in [100R, 1e6R], unit sphere
    generic_offcenter,   ///< random centre and radius, distances in [1.01R, 1e3R]
    gnss_leo,            ///< Earth sphere, GPS-altitude light, receivers at 400-600 km
    gnss_aircraft,       ///< receivers at 1-12 km
    gnss_surface,        ///< receivers at 2-100 m
    gnss_offcenter,      ///< Earth-sized sphere whose centre is away from the origin
    shadow_boundary,     ///< line LS exactly tangent to the sphere (G = 0 exactly)
    shadow_boundary_near,///< the above with S moved by 1-8 ulps in one coordinate
    parallel,            ///< S-C = t (L-C) exactly, t > 0
    parallel_near,       ///< within a few ulps of parallel
    antiparallel,        ///< S-C = t (L-C) exactly, t < 0
    antiparallel_near,   ///< within a few ulps of antiparallel
    on_sphere,           ///< |S-C| = R exactly
    on_sphere_near,      ///< a few ulps off the sphere
    pole,                ///< c = 2b^2 - b, b < 0, the pole root is the solution
    pole_near,           ///< a few ulps from a pole case
    repeated_root,       ///< the solution is a repeated root (tangent at S on the sphere; pole)
    repeated_root_near,  ///< a few ulps from a repeated-root case
    extreme_large,       ///< coordinates about 1e150..1e300
    extreme_small,       ///< coordinates about 1e-150..1e-300
    extreme_ratio,       ///< |S-C|, |L-C| from 1e8 R to 1e15 R, random centre
    extreme_offset,      ///< |C| from 1e6 R to 1e12 R, S and L near the sphere
    shadowed,            ///< the segment [L,S] crosses the ball by a wide margin
    invalid,             ///< bad radius, light not outside, receiver inside
    // The ellipsoid families (family_ellipsoid.cpp; records of schema 2 that carry the
    // semi-axes): never in all_families(), chosen by name or the group "ellipsoid".
    wgs84_leo,           ///< WGS84, GPS-altitude light, LEO receivers (400-600 km above E)
    wgs84_aircraft,      ///< receivers 1-12 km above E
    wgs84_surface,       ///< receivers 2-100 m above E
    wgs84_grazing,       ///< S and L above the tangent plane at a point of E, elevation 0.006-1.7 deg
    ellipsoid_tangent,   ///< rational ellipsoid, line LS exactly tangent (grazing by construction)
    ellipsoid_offcenter, ///< triaxial ellipsoid centred 1e6-1e12 semi-axes from the origin
};

/// Number of sphere families (all_families(): the default of generate, schema 1).
inline constexpr std::size_t family_count = 26;

/// Number of ellipsoid families (ellipsoid_families(), schema 2).
inline constexpr std::size_t ellipsoid_family_count = 6;

/// Returns every sphere family, in canonical order (the default of generate;
/// the group "all").
const std::vector<Family>& all_families();

/// Returns the ellipsoid families, in canonical order (the group "ellipsoid").
const std::vector<Family>& ellipsoid_families();

/// Returns true for an ellipsoid family (its cases carry Case::ellipsoid).
bool is_ellipsoid_family(Family f) noexcept;

/// Returns the family's name as written in records (e.g. "shadow_boundary").
const char* family_name(Family f) noexcept;

/// Returns a one-line description of how the family is built and why it exists.
const char* family_description(Family f) noexcept;

/// Returns true when the family's classification is known by construction
/// for every record (Intent::known is then always true).
bool family_is_constructed(Family f) noexcept;

/// Returns the family named `name` in `out`, or false when no family has it.
bool parse_family(std::string_view name, Family& out) noexcept;

/// Parses a comma-separated list of family names and group names ("all" =
/// the sphere families, "generic", "gnss", "extreme", "near", "exact" = the
/// constructed sphere families, "ellipsoid" = the ellipsoid families, "wgs84")
/// into `out` (canonical order, no duplicates); on failure returns false and
/// names the unknown entry in `error`.
bool parse_family_list(std::string_view list, std::vector<Family>& out, std::string& error);

/// The classification a case was constructed to have.  When `known`, the
/// correct status is `status`, and every flag whose bit is set in
/// `flag_mask` is present iff its bit is set in `flags` (flags outside the
/// mask are not asserted).
struct Intent {
    bool known = false;
    Status status = Status::invalid;
    std::uint16_t flag_mask = 0;
    Flags flags{};
};

/// One generated case: its inputs, the construction's intent, and a short
/// label of the sub-construction used (e.g. "tangent_between").
/// For an ellipsoid family, query.radius is unused and the body is the
/// ellipsoid with centre query.center and semi-axes `axes` (exact Numbers:
/// WGS84's b is a rational, docs/ellipsoid.md "Datums").
struct Case {
    DoubleQuery query;
    Intent intent;
    const char* construction = "";
    bool ellipsoid = false;
    Point axes{Number(1.0), Number(1.0), Number(1.0)};
};

/// Returns record `index` of family `f` for `seed`; a pure function of its
/// arguments (same result on every call, thread and conforming machine).
Case make_case_with_intent(Family f, std::uint64_t seed, std::uint64_t index);

/// Returns the inputs of record `index` of family `f` for `seed`
/// (make_case_with_intent(f, seed, index).query).
DoubleQuery make_case(Family f, std::uint64_t seed, std::uint64_t index);

/// Returns the ellipsoid query of an ellipsoid case or record: S, L, the centre
/// of `q` (its radius unused) and the semi-axes `axes`.
EllipsoidQuery to_ellipsoid_query(const DoubleQuery& q, const Point& axes);

/// Returns true when `q` is the unit sphere at the origin (records then omit
/// `center` and `radius`).
bool is_unit_sphere(const DoubleQuery& q) noexcept;

}  // namespace alhazen::datasets
