// `alhazen plot`: SVG pictures (docs/datasets.md, "plot").
//   plot query  one query's cross-section (from --S/--L/... or a dataset record)
//   plot map    a status map of receiver positions for a fixed light, coloured
//               by the ulp error of an implementation (fast or seed)
// Degenerate cases: numbers are parsed exactly (parse_number); the query is
// solved exactly as given (certified path), the picture drawn from the
// nearest doubles; the map's inputs are the nearest doubles (the map is a
// grid of binary64 receivers).  Bad options: exit 2 naming the option.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "cli/app.hpp"
#include "cli/command.hpp"
#include "cli/ellipsoid_cli.hpp"
#include "datasets/plot.hpp"
#include "datasets/verify_io.hpp"

namespace alhazen::cli {

namespace {

const char* const plot_text =
    "Usage: alhazen plot query (--S x,y,z --L x,y,z [--center x,y,z] [--radius r | --ellipsoid A,B,C] |\n"
    "                           --dataset FILE --index G) [--output FILE.svg] [--size WxH]\n"
    "       alhazen plot map --L x,y,z [--center x,y,z] [--radius r] [--implementation fast|seed]\n"
    "                        [--grid NXxNY] [--cell PX] [--extent HW,HH] [--origin x,y,z --u x,y,z\n"
    "                        --v x,y,z] [--threads N] [--output FILE.svg]\n"
    "\n"
    "query: the cross-section of one query in the plane of C, S and L: the sphere, the\n"
    "       shadow region, the arcs lit from L and seen from S, the tangency points, the\n"
    "       rays L -> N -> S, N and the normal; the title gives the certified status and flags.\n"
    "       On an ellipsoid (--ellipsoid A,B,C|wgs84|grs80, or an ellipsoid record): the\n"
    "       section by the plane of incidence (L, S, N), or of C, S, L when there is no N.\n"
    "map:   receivers S on an NX x NY grid over a plane (default: through C, containing L,\n"
    "       covering the sphere and the light); each cell is coloured by the ulp error of\n"
    "       the implementation's N against the certified N, or by status; misclassified\n"
    "       cells are marked.  Default grid 240x180, implementation fast.\n";

const char* const plot_epilog =
    "Output: standard output unless --output.  Render: rsvg-convert -o out.png out.svg\n"
    "Exit status: 0 written; 1 a write error; 2 usage or input error.\n";

// Reads "AxB" (sep 'x') or "A,B" (sep ','), two decimal integers in [lo, hi].
bool parse_pair(const std::string& v, char sep, std::uint64_t lo, std::uint64_t hi, int& a, int& b) {
    const auto p = v.find(sep);
    if (p == std::string::npos) return false;
    std::uint64_t x = 0, y = 0;
    if (!App::parse_unsigned("", v.substr(0, p), lo, hi, Radix::decimal, x).empty() ||
        !App::parse_unsigned("", v.substr(p + 1), lo, hi, Radix::decimal, y).empty())
        return false;
    a = static_cast<int>(x), b = static_cast<int>(y);
    return true;
}

// Reads a finite positive number (exactly, then its nearest double).
bool parse_positive(const std::string& text, double& out) {
    NumberParse p = parse_number(text);
    if (!p.ok) return false;
    const double d = p.value.as_double();
    if (!(d > 0) || !std::isfinite(d)) return false;
    out = d;
    return true;
}

bool parse_vec(const std::string& text, std::array<Number, 3>& out, NumberMode mode, std::string& err) {
    std::string t = text;
    for (char& c : t)
        if (c == ' ') c = ',';
    std::size_t pos = 0;
    for (int i = 0; i < 3; ++i) {
        while (pos < t.size() && t[pos] == ',') ++pos;
        std::size_t end = t.find(',', pos);
        std::string f = t.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        NumberParse p = parse_number(f, mode);
        if (f.empty() || !p.ok) {
            err = "'" + text + "' is not three numbers x,y,z" + (p.error.empty() ? "" : ": " + p.error);
            return false;
        }
        out[i] = p.value;
        pos = end == std::string::npos ? t.size() : end + 1;
    }
    while (pos < t.size() && t[pos] == ',') ++pos;
    if (pos < t.size()) return err = "'" + text + "' has more than three numbers", false;
    return true;
}

std::array<double, 3> nearest(const std::array<Number, 3>& v) { return {v[0].as_double(), v[1].as_double(), v[2].as_double()}; }

int run_plot(int argc, char** argv) {
    std::string mode;
    Query q;
    std::string output = "-", dataset, impl = "fast", err;
    std::uint64_t index = 0;
    int width = 900, height = 700;
    datasets::MapOptions mo;
    std::array<Number, 3> origin, u, v;
    NumberMode numbers = NumberMode::exact;
    App app("plot", plot_text);
    app.positional("MODE", mode, "query or map");
    app.add_numbers(numbers);  // first: the points below convert in this mode
    auto vec = [&app, &numbers](const std::string& name, std::array<Number, 3>& target, const std::string& help) {
        app.custom(name, "x,y,z", help, [name, &target, &numbers](const std::string& val) {
            std::string e;
            return parse_vec(val, target, numbers, e) ? std::string() : name + " " + e;
        });
    };
    vec("--S", q.s, "receiver S (query)");
    vec("--L", q.l, "light L");
    vec("--center", q.center, "sphere centre (default 0,0,0)");
    app.custom("--radius", "r", "sphere radius (default 1)", [&q, &numbers](const std::string& val) {
        NumberParse p = parse_number(val, numbers);
        if (!p.ok) return "--radius: " + p.error;
        q.radius = p.value;
        return std::string();
    });
    Point axes{Number(1.0), Number(1.0), Number(1.0)};
    app.custom("--ellipsoid", "A,B,C", "query: on the ellipsoid of semi-axes A, B, C (centred at --center), or wgs84, grs80",
               [&axes, &numbers](const std::string& val) {
                   std::string e;
                   return parse_ellipsoid_axes(val, numbers, axes, e) ? std::string() : e;
               });
    app.text("--dataset", "FILE", dataset, "query: take the query from this dataset (with --index)");
    app.number("--index", "G", index, 0, UINT64_MAX, "query: the record's global \"index\" in --dataset (decimal)");
    app.custom("--size", "WxH", "query: picture size in pixels, 100..10000 each (default 900x700)",
               [&](const std::string& val) {
                   return parse_pair(val, 'x', 100, 10000, width, height)
                              ? std::string()
                              : "--size must be WxH with 100 <= W, H <= 10000, got '" + val + "'";
               });
    app.choice("--implementation", "I", impl, {{"fast", std::string("fast")}, {"seed", std::string("seed")}},
               "map: fast (default) or seed");
    app.custom("--grid", "NXxNY", "map: grid cells, 1..4000 each (default 240x180)", [&](const std::string& val) {
        return parse_pair(val, 'x', 1, 4000, mo.nx, mo.ny) ? std::string()
                                                           : "--grid must be NXxNY with 1 <= NX, NY <= 4000, got '" + val + "'";
    });
    app.number("--cell", "PX", mo.cell_pixels, 1, 64, "map: pixels per cell, 1..64 (default 4)");
    double hw = 0, hh = 0;
    app.custom("--extent", "HW,HH", "map: half width and half height of the plane covered", [&](const std::string& val) {
        const auto c = val.find(',');
        if (c == std::string::npos || !parse_positive(val.substr(0, c), hw) || !parse_positive(val.substr(c + 1), hh))
            return "--extent must be HW,HH, two finite positive numbers, got '" + val + "'";
        return std::string();
    });
    vec("--origin", origin, "map: centre P of the plane (with --u and --v)");
    vec("--u", u, "map: first axis of the plane");
    vec("--v", v, "map: second axis of the plane");
    app.add_threads(mo.threads);
    app.add_output(output, "the SVG");
    app.set_epilog(plot_epilog);
    app.check([&] {
        if (mode != "query" && mode != "map")
            return mode.empty() ? std::string("give the mode: 'query' or 'map'")
                                : "the first argument must be 'query' or 'map', got '" + mode + "'";
        const bool plane = app.given("--origin") || app.given("--u") || app.given("--v");
        if (plane && !(app.given("--origin") && app.given("--u") && app.given("--v")))
            return std::string("--origin, --u and --v go together");
        if (app.given("--ellipsoid") && (mode != "query" || app.given("--radius") || !dataset.empty()))
            return std::string("--ellipsoid is for plot query with --S and --L, without --radius");
        if (mode == "query") {
            if (!dataset.empty() && !app.given("--index")) return std::string("--dataset needs --index");
            if (dataset.empty() && app.given("--index")) return std::string("--index needs --dataset");
            if (dataset.empty() && !(app.given("--S") && app.given("--L")))
                return std::string("plot query needs --S and --L (or --dataset and --index)");
        } else if (!app.given("--L")) {
            return std::string("plot map needs --L");
        }
        return std::string();
    });
    if (int rc = app.parse(argc, argv); rc >= 0) return rc;
    const bool custom_plane = app.given("--origin"), custom_extent = app.given("--extent");
    Output out(app);
    auto write_svg = [&](const std::string& svg) { return out.open(output) && (out.write(svg), out.finish()); };
    // The plotters refuse (std::invalid_argument) an input whose nearest
    // double is not finite: a usage error naming the input, exit 2.
    try {
        if (mode == "query") {
            DoubleQuery dq;
            if (!dataset.empty()) {
                std::ifstream f(dataset, std::ios::binary);
                if (!f) return app.usage_error("cannot open '" + dataset + "'");
                datasets::DatasetReader reader(f);
                datasets::DatasetRecord rec;
                std::string line;
                bool ok = true, found = false;
                while (reader.next(rec, line, ok, err))
                    if (ok && rec.key.index == index) {
                        found = true;
                        break;
                    }
                if (!found) return app.usage_error("no record with index " + std::to_string(index) + " in '" + dataset + "'");
                if (rec.ellipsoid) {
                    const EllipsoidQuery eq = datasets::to_ellipsoid_query(rec.query, rec.axes);
                    Result r = solve_ellipsoid(eq, Path::certified);
                    return write_svg(datasets::plot_ellipsoid_query_svg(rec.query, nearest(rec.axes), r, width, height))
                               ? exit_ok
                               : exit_failure;
                }
                dq = rec.query;
                q = to_query(dq);
            } else {
                dq.s = nearest(q.s), dq.l = nearest(q.l), dq.center = nearest(q.center), dq.radius = q.radius.as_double();
            }
            if (app.given("--ellipsoid")) {
                EllipsoidQuery eq;
                eq.s = q.s, eq.l = q.l, eq.center = q.center, eq.axes = axes;
                Result r = solve_ellipsoid(eq, Path::certified);
                return write_svg(datasets::plot_ellipsoid_query_svg(dq, nearest(axes), r, width, height)) ? exit_ok
                                                                                                          : exit_failure;
            }
            Result r = solve(q, Path::certified);
            return write_svg(datasets::plot_query_svg(dq, r, width, height)) ? exit_ok : exit_failure;
        }
        if (!datasets::parse_builtin(impl, mo.implementation)) return app.usage_error("--implementation must be fast or seed");
        mo.base.l = nearest(q.l), mo.base.center = nearest(q.center), mo.base.radius = q.radius.as_double();
        datasets::default_map_plane(mo);
        if (custom_extent) mo.half_width = hw, mo.half_height = hh;
        if (custom_plane) mo.origin = nearest(origin), mo.u = nearest(u), mo.v = nearest(v);
        datasets::MapSummary sum;
        if (!write_svg(datasets::plot_map_svg(mo, &sum))) return exit_failure;
        std::fprintf(stderr, "plot map: %llu cells, %llu reflect, %llu shadowed, %llu invalid, %llu misclassified, max %s ulps\n",
                     static_cast<unsigned long long>(sum.cells), static_cast<unsigned long long>(sum.reflects),
                     static_cast<unsigned long long>(sum.shadowed), static_cast<unsigned long long>(sum.invalid),
                     static_cast<unsigned long long>(sum.misclassified),
                     sum.max_ulps == UINT64_MAX ? "inf" : std::to_string(sum.max_ulps).c_str());
        return 0;
    } catch (const std::invalid_argument& e) {
        return app.fail(e.what(), exit_usage);
    } catch (const std::runtime_error& e) {  // a solver failure (resources): exit 1 naming it
        return app.fail(e.what(), exit_failure);
    }
}

const Registration reg{{"plot", "SVG pictures: one query's cross-section, or a status/ulp-error map", &run_plot}};

}  // namespace

}  // namespace alhazen::cli
