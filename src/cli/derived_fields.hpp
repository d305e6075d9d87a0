// The derived quantities of `solve --derived` as output fields (docs/ellipsoid.md, "Derived
// quantities"; docs/cli.md): the JSON member "derived" of a reflecting record and the CSV columns
// after the result's, for the ellipsoid solver and for the sphere solver (a sphere of radius R is
// the ellipsoid R, R, R: ellipsoid_derived computes the same quantities from N and the exact
// inputs; its "geodetic" latitude is then the latitude of N's normal, i.e. of N - C).
#pragma once

#include <optional>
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

/// The certified derived quantities of a reflecting record (`--derived-enclosure`,
/// docs/ellipsoid.md "Certified enclosures of the derived quantities"): for the sphere solver
/// `sphere` is the record's query and q its ellipsoid R, R, R, else null; r the record's Result
/// (solved at `bits` on `path`, its box is tried first).  std::nullopt for a record that does not
/// reflect or whose enclosures cannot be given (N undecided, the precision cap).
std::optional<DerivedEnclosures> derived_enclosures_of(const EllipsoidQuery& q, const Query* sphere, const Result& r,
                                                       Path path, int bits);

/// For a reflecting `r`: inserts ,"derived_enclosure":{...} (or null when `d` is empty) before
/// the final '}' of the JSON record at the end of `json`; nothing for other statuses.
void insert_derived_enclosure_json(std::string& json, const Result& r, const std::optional<DerivedEnclosures>& d);

/// The CSV columns of --derived-enclosure: <quantity>_lo, _hi, _cr for each of the eleven
/// derived columns, after the result's (and the derived ones).
const std::vector<std::string>& derived_enclosure_csv_columns();

/// Appends the certified cells (each preceded by ','), empty where `d` is empty or the quantity
/// is not given (lat/lon/h off a body of revolution); _cr empty when the rounding is undecided.
void append_derived_enclosure_csv_cells(std::string& row, const std::optional<DerivedEnclosures>& d);

}  // namespace alhazen::cli
