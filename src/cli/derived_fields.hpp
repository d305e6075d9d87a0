// The derived quantities of `solve --derived` as output fields (docs/ellipsoid.md, "Derived
// quantities"; docs/cli.md): the JSON member "derived" of a reflecting record and the CSV columns
// after the result's, for the ellipsoid solver and for the sphere solver (a sphere of radius R is
// the ellipsoid R, R, R: ellipsoid_derived computes the same quantities from N and the exact
// inputs; its "geodetic" latitude is then the latitude of N's normal, i.e. of N - C).
#pragma once

#include <string>
#include <vector>

#include "alhazen/ellipsoid.hpp"

namespace alhazen::cli {

/// The ellipsoid query of a sphere query: axes (R, R, R).
EllipsoidQuery sphere_as_ellipsoid(const Query& q);

/// For a reflecting `r`: inserts ,"derived":{...} before the final '}' of the JSON record at the
/// end of `json` (,"derived":null when they cannot be computed); nothing for other statuses.
void insert_derived_json(std::string& json, const EllipsoidQuery& q, const Result& r);

/// The CSV columns of the derived quantities, appended after the result's columns.
const std::vector<std::string>& derived_csv_columns();

/// Appends the derived cells (each preceded by ','), empty for a record that does not reflect
/// (r == nullptr: an error row), whose quantities cannot be computed, or (lat/lon/h) when the
/// body is not of revolution.
void append_derived_csv_cells(std::string& row, const EllipsoidQuery& q, const Result* r);

}  // namespace alhazen::cli
