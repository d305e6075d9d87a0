// `alhazen solve|classify --ellipsoid A,B,C|wgs84|grs80` (docs/ellipsoid.md,
// "Command line"): the option, and the whole run of a command in ellipsoid
// mode (its own record reading: records of 6 fields `sx sy sz lx ly lz` use
// --center and --ellipsoid, records of 12 fields `sx sy sz lx ly lz cx cy cz
// a b c` carry their own ellipsoid; the output is that of the sphere: the
// same JSON/CSV writers, keys and exit codes).
#pragma once

#include "alhazen/alhazen.hpp"
#include "alhazen/ellipsoid.hpp"
#include "alhazen/types.hpp"
#include "cli/app.hpp"
#include "cli/options.hpp"

namespace alhazen::cli {

struct EllipsoidOption {
    bool given = false;
    bool derived = false;  ///< --derived (solve only): append the derived quantities
    bool derived_enclosure = false;  ///< --derived-enclosure (solve only): their certified enclosures
    bool l_direction = false;  ///< --L-direction (single query) or --L-is-direction (records)
    Point axes{Number(1.0), Number(1.0), Number(1.0)};
};

/// Declares --ellipsoid on `app` (after add_record_options: it reads
/// opt.numbers) and its checks (no --radius, no --example, no --algebraic);
/// with `with_derived` also --derived and --derived-enclosure (the sphere solver's too:
/// cli/derived_fields.hpp);
/// --L-direction x,y,z (instead of --L) and --L-is-direction (records) for a
/// light at infinity (sphere or ellipsoid; not with --example or --algebraic).
void add_ellipsoid_option(App& app, EllipsoidOption& e, Options& opt, bool with_derived);

/// The ellipsoid query of a sphere record (or --S/--L-direction query) whose lx ly lz are the
/// direction towards a light at infinity: axes (R, R, R), l_is_direction (docs/ellipsoid.md §8).
EllipsoidQuery direction_query(const Query& q);

/// Parses the value of --ellipsoid ("A,B,C" in `mode`, or "wgs84" / "grs80") into `axes`;
/// false with the reason in `error`.
bool parse_ellipsoid_axes(const std::string& v, NumberMode mode, Point& axes, std::string& error);

/// Runs solve (classify_only false) or classify on the ellipsoid records of
/// the input selected by `opt`; returns the exit code.
int run_ellipsoid(const App& app, const Options& opt, const EllipsoidOption& e, Output& out, bool classify_only);

}  // namespace alhazen::cli
