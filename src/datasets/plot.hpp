// SVG pictures (docs/datasets.md, "plot").
//
// Query cross-section: every point involved (C, S, L, N, the tangency
// points) lies in the plane through C spanned by S-C and L-C (N = C +
// x (S-C) + y (L-C)); the picture uses the frame e1 = (L-C)/|L-C|, e2 = the
// unit component of S-C orthogonal to e1 (any unit vector orthogonal to e1
// when S-C is parallel to it).  In that plane the light's tangency points
// are T = C + R (cos a e1 +- sin a e2) with cos a = R/|L-C|, and the shadow
// is the region beyond the sphere between the two tangent rays from L.  The
// picture is drawn with double arithmetic (a picture, not a decision); the
// status, flags and N shown are the certified ones passed in.
//
// Status map: receivers S on a grid over a plane (origin P, unit directions
// u, v); every cell gets the certified status and the chosen
// implementation's answer; reflecting cells are coloured by the ulp error of
// the implementation's N (log2 scale), others by status; cells the
// implementation misclassifies are marked.
#pragma once

#include <array>
#include <string>

#include "alhazen/alhazen.hpp"
#include "datasets/verify_io.hpp"

namespace alhazen::datasets {

/// Returns an SVG document (width x height pixels) of the cross-section of
/// query `q` with its certified answer `r`: the circle, the shadow region,
/// the lit and seen arcs, the rays L -> N -> S, N, the normal at N and the
/// tangency points, with a title giving the status and flags.  Any finite
/// query, whatever its magnitudes (1e-300 ... DBL_MAX, mixed), gives a valid
/// SVG whose numbers are all finite (exact power-of-two normalisation).
/// Throws std::invalid_argument naming the field when an input is not a
/// finite double (e.g. beyond the double range).
std::string plot_query_svg(const DoubleQuery& q, const Result& r, int width = 900, int height = 700);

/// The same picture on the ellipsoid with centre q.center and semi-axes `axes` (nearest
/// doubles; q.radius unused): the section of the ellipsoid by the plane of incidence (L, S, N:
/// it contains the normal at N) when N exists, else by the plane of C, S, L, drawn as an
/// <ellipse id="section">, with S, L, N, the rays and the normal at N (plot_ellipsoid.cpp derives
/// the section).  Throws std::invalid_argument naming the field for a non-finite input.
std::string plot_ellipsoid_query_svg(const DoubleQuery& q, const std::array<double, 3>& axes, const Result& r,
                                     int width = 900, int height = 700);

/// What a status map shows.
struct MapOptions {
    DoubleQuery base;                    ///< light L, centre and radius (base.s is ignored)
    std::array<double, 3> origin{};      ///< P, the centre of the map
    std::array<double, 3> u{1, 0, 0};    ///< first map axis (unit)
    std::array<double, 3> v{0, 1, 0};    ///< second map axis (unit)
    double half_width = 4, half_height = 3;  ///< the map covers P + [-hw, hw] u + [-hh, hh] v
    int nx = 240, ny = 180;              ///< grid cells
    Builtin implementation = Builtin::fast;
    unsigned threads = 0;
    int cell_pixels = 4;
};

/// Counts shown in the map's legend.
struct MapSummary {
    std::uint64_t cells = 0, reflects = 0, shadowed = 0, invalid = 0, misclassified = 0;
    std::uint64_t max_ulps = 0, exact_cells = 0;  ///< exact_cells: 0-ulp reflecting cells
    std::uint64_t unrepresentable = 0;  ///< cells whose receiver is not a finite double (drawn white, not solved)
    std::uint64_t failed = 0;           ///< cells whose solve failed (a batch error outcome)
};

/// Returns the SVG status map (and fills `summary`); default plane: through
/// C, spanned by L-C and a perpendicular, when the caller sets origin/u/v so.
/// Cells whose receiver is not a finite double are drawn white and counted
/// (summary.unrepresentable), never solved; every number in the SVG is
/// finite.  Throws std::invalid_argument when L, C, R, the plane or the
/// extent is not finite (or the extent not positive).
std::string plot_map_svg(const MapOptions& opt, MapSummary* summary = nullptr);

/// Returns the default map plane for a light: origin C, u = (L-C)/|L-C|, v a
/// unit vector orthogonal to u (in the z = const plane when possible), and
/// half extents covering the sphere and the light with a margin (at most
/// DBL_MAX).  Throws std::invalid_argument when L, C or R is not finite.
void default_map_plane(MapOptions& opt);

/// Escapes & < > " ' for XML text and attribute values.
std::string xml_escape(const std::string& s);

}  // namespace alhazen::datasets
