// alhazen ellipsoid — the certified derived quantities (ell_derived_enclosure.cpp), with a hook
// for a caller that already holds N's enclosure (the CLI's record).
// Internal header.
#pragma once

#include "alhazen/ellipsoid.hpp"

namespace alhazen::ellipsoid {

/// ellipsoid_derived_enclosures(q, path, bits) when `sphere` is null, else
/// sphere_derived_enclosures(*sphere, path, bits) (q is then the ellipsoid R, R, R of *sphere);
/// `first`, when not null, must be the Result of that same query and path (solve_ellipsoid(q,
/// path, ...) or solve(*sphere, path, ...) at these bits, with its enclosure): its box is tried
/// before N is solved again at a higher precision.
DerivedEnclosures derived_enclosures_from(const EllipsoidQuery& q, const Query* sphere, Path path, int bits,
                                          const Result* first);

}  // namespace alhazen::ellipsoid
