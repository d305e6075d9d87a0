// `plot` (src/datasets/plot*.cpp, src/cli/cmd_plot.cpp): the SVG is well
// formed (a small XML parser written here checks nesting, quoting and
// entities) and has its elements: the sphere, shadow, rays L->N->S, N, the
// tangency points, the title with the certified status; drawn positions are
// consistent (N on the drawn circle, the rays meet at N, the tangency points
// on the circle); the map's cells tile the grid row by row and its legend
// and summary are present.
// Magnitudes (issue 14, item 5): queries with coordinates near 1e300,
// 1e-300, DBL_MAX and mixed give valid SVGs whose numbers all parse as
// finite doubles and with no "nan"/"inf" text; an exact power-of-two scaling
// of a query gives the same picture (the drawing normalises by powers of
// two); a non-finite input is refused with std::invalid_argument naming the
// field; the map with a light near 1e308 is drawn (not all cells invalid).
#define BOOST_TEST_MODULE datasets_plot
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "datasets/plot.hpp"
#include "support/svg_doc.hpp"

using namespace alhazen;
using namespace alhazen::datasets;

namespace {

using namespace alhazen_test::svg;

DoubleQuery dq(std::array<double, 3> s, std::array<double, 3> l) {
    DoubleQuery q;
    q.s = s;
    q.l = l;
    return q;
}

DoubleQuery scaled_query(const DoubleQuery& q, int k) {
    DoubleQuery o = q;
    for (int i = 0; i < 3; ++i) {
        o.s[i] = std::ldexp(q.s[i], k);
        o.l[i] = std::ldexp(q.l[i], k);
        o.center[i] = std::ldexp(q.center[i], k);
    }
    o.radius = std::ldexp(q.radius, k);
    return o;
}

DoubleQuery full(std::array<double, 3> s, std::array<double, 3> l, std::array<double, 3> c, double r) {
    DoubleQuery q;
    q.s = s, q.l = l, q.center = c, q.radius = r;
    return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(query_pictures_at_extreme_magnitudes_have_finite_numbers) {
    const double M = DBL_MAX;
    const std::vector<std::pair<const char*, DoubleQuery>> cases = {
        {"huge 1e300", full({2e300, 0, 0}, {0, 2e300, 0}, {0, 0, 0}, 1e300)},
        {"tiny 1e-300", full({2e-300, 0, 0}, {0, 2e-300, 0}, {0, 0, 0}, 1e-300)},
        {"subnormal", full({4e-323, 0, 0}, {0, 4e-323, 0}, {0, 0, 0}, 2e-323)},
        {"near DBL_MAX, offsets overflow", full({M, M / 2, 0}, {-M, M, 0}, {0, 0, 0}, 1e300)},
        {"centre at -DBL_MAX, light at +DBL_MAX", full({M, -M, 0}, {M, M, M}, {-M, 0, 0}, M / 4)},
        {"mixed: huge points, tiny sphere", full({1e300, 1e299, 0}, {-1e300, 3e299, 0}, {0, 0, 0}, 1e-300)},
        {"mixed: tiny points, huge sphere (S, L inside)", full({1e-300, 0, 0}, {0, 1e-300, 0}, {0, 0, 0}, 1e300)},
        {"mixed: sphere far away, points near it", full({1e300 + 1e290, 0, 0}, {1e300, 1e290, 0}, {1e300, 0, 0}, 1e285)},
        {"everything at one point", full({1e-300, 0, 0}, {1e-300, 0, 0}, {1e-300, 0, 0}, 1e-300)},
        {"all zero, R = 0", full({0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0)},
    };
    for (const auto& [name, q] : cases) {
        BOOST_TEST_CONTEXT(name) {
            Result r = solve(to_query(q), Path::certified);
            std::string svg = plot_query_svg(q, r);
            Doc d = parse_svg(svg);
            check_finite_numbers(svg, d);
            BOOST_TEST(d.by_id("title")->text.find(to_string(r.classification.status)) != std::string::npos);
        }
    }
}

BOOST_AUTO_TEST_CASE(power_of_two_scaling_gives_the_same_picture) {
    // The hand-derived case S = (2,0,0), L = (0,2,0), C = 0, R = 1 reflects at
    // N = (sqrt2/2, sqrt2/2, 0); scaled by 2^k it is the same geometry, and
    // every drawn position must be the same pixel (the title's N differs).
    const DoubleQuery base = full({2, 0, 0}, {0, 2, 0}, {0, 0, 0}, 1);
    Doc d0 = parse_svg(plot_query_svg(base, solve(to_query(base), Path::certified)));
    for (int k : {996, -996, 1020, -1020, 60}) {
        BOOST_TEST_CONTEXT("2^" << k) {
            DoubleQuery q = scaled_query(base, k);
            Result r = solve(to_query(q), Path::certified);
            BOOST_TEST_REQUIRE((r.classification.status == Status::reflects));
            std::string svg = plot_query_svg(q, r);
            Doc d = parse_svg(svg);
            check_finite_numbers(svg, d);
            for (const char* id : {"sphere", "N", "S", "L"}) {
                const Element *a = d0.by_id(id), *b = d.by_id(id);
                BOOST_TEST_REQUIRE((a && b), id);
                BOOST_TEST(std::fabs(num(a, "cx") - num(b, "cx")) < 0.02, id);
                BOOST_TEST(std::fabs(num(a, "cy") - num(b, "cy")) < 0.02, id);
            }
            BOOST_TEST(std::fabs(num(d0.by_id("sphere"), "r") - num(d.by_id("sphere"), "r")) < 0.02);
        }
    }
}

BOOST_AUTO_TEST_CASE(non_finite_inputs_are_refused_naming_the_field) {
    const double inf = HUGE_VAL;
    DoubleQuery q = full({2, 0, 0}, {0, 2, 0}, {0, 0, 0}, 1);
    Result r = solve(to_query(q), Path::certified);
    DoubleQuery bad = q;
    bad.l[1] = inf;
    try {
        plot_query_svg(bad, r);
        BOOST_ERROR("a non-finite light was drawn");
    } catch (const std::invalid_argument& e) {
        BOOST_TEST(std::string(e.what()).find("ly") != std::string::npos, e.what());
    }
    bad = q;
    bad.radius = std::nan("");
    BOOST_CHECK_THROW(plot_query_svg(bad, r), std::invalid_argument);
    MapOptions mo;
    mo.base.l = {inf, 0, 0};
    BOOST_CHECK_THROW(default_map_plane(mo), std::invalid_argument);
    mo.base.l = {3, 0, 0};
    default_map_plane(mo);
    mo.base.center = {0, -inf, 0};
    BOOST_CHECK_THROW(plot_map_svg(mo), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(maps_near_the_double_range) {
    struct Case {
        const char* name;
        std::array<double, 3> l, c;
        double r;
    };
    const double M = DBL_MAX;
    for (const Case& k : {Case{"light at 1e308", {1e308, 0, 0}, {0, 0, 0}, 1},
                          Case{"light and centre at 1e308", {1e308, 1e308, 1e308}, {-1e308, 0, 0}, 1e300},
                          Case{"light at DBL_MAX, centre at -DBL_MAX", {M, 0, 0}, {-M, 0, 0}, 1e308},
                          Case{"tiny", {3e-300, 0, 0}, {0, 0, 0}, 1e-300}}) {
        BOOST_TEST_CONTEXT(k.name) {
            MapOptions mo;
            mo.base.l = k.l, mo.base.center = k.c, mo.base.radius = k.r;
            default_map_plane(mo);
            mo.nx = 24, mo.ny = 18, mo.cell_pixels = 2;
            MapSummary sum;
            std::string svg = plot_map_svg(mo, &sum);
            Doc d = parse_svg(svg);
            check_finite_numbers(svg, d);
            BOOST_TEST(sum.cells == 24u * 18u);
            BOOST_TEST(sum.reflects + sum.shadowed + sum.invalid + sum.unrepresentable + sum.failed == sum.cells);
            // Receivers on the grid are far outside the sphere (nx, ny even: no cell at the centre)
            // except when the sphere is as large as the map: at least some cells are solved and reflect.
            BOOST_TEST(sum.reflects > 0u);
        }
    }
    // Light at 1e308, unit sphere at the origin: the map spans +-1.25e308, the sphere is far
    // below a cell, so no receiver is inside it: no invalid cell (today's code: all invalid).
    MapOptions mo;
    mo.base.l = {1e308, 0, 0};
    default_map_plane(mo);
    mo.nx = 24, mo.ny = 18;
    MapSummary sum;
    plot_map_svg(mo, &sum);
    BOOST_TEST(sum.invalid == 0u);
    BOOST_TEST(sum.unrepresentable == 0u);
}

BOOST_AUTO_TEST_CASE(xml_checker_rejects_malformed) {
    Element e;
    std::string err;
    for (const char* bad : {"<svg><g></svg></g>", "<svg a=1/>", "<svg>&bogus;</svg>", "<svg a=\"1\" a=\"2\"/>", "<svg>", "<svg/><x/>"}) {
        std::string s = bad;
        BOOST_TEST(!Xml(s).parse(e, err), bad);
    }
}

BOOST_AUTO_TEST_CASE(query_picture_has_its_elements_in_place) {
    // Hand-derived case: S = (2,0,0), L = (0,2,0): N = (sqrt2/2, sqrt2/2, 0).
    DoubleQuery q = dq({2, 0, 0}, {0, 2, 0});
    Result r = solve(to_query(q), Path::certified);
    BOOST_TEST_REQUIRE((r.classification.status == Status::reflects));
    Doc d = parse_svg(plot_query_svg(q, r));
    for (const char* id : {"sphere", "shadow", "lit-arc", "seen-arc", "ray-LN", "ray-NS", "N", "S", "L", "normal", "title"})
        BOOST_TEST(d.by_id(id) != nullptr, id);
    BOOST_TEST(d.by_id("title")->text.find("status: reflects") != std::string::npos);
    auto tangency = d.by_class("tangency");
    BOOST_TEST_REQUIRE(tangency.size() == 2u);
    const Element* c = d.by_id("sphere");
    const double cx = num(c, "cx"), cy = num(c, "cy"), rr = num(c, "r");
    auto on_circle = [&](double x, double y) { return std::fabs(std::hypot(x - cx, y - cy) - rr) < 1.0; };
    const Element* n = d.by_id("N");
    BOOST_TEST(on_circle(num(n, "cx"), num(n, "cy")));
    for (auto* t : tangency) BOOST_TEST(on_circle(num(t, "cx"), num(t, "cy")));
    const Element *ln = d.by_id("ray-LN"), *ns = d.by_id("ray-NS"), *L = d.by_id("L"), *S = d.by_id("S");
    BOOST_TEST(std::fabs(num(ln, "x2") - num(n, "cx")) < 0.02);
    BOOST_TEST(std::fabs(num(ln, "y2") - num(n, "cy")) < 0.02);
    BOOST_TEST(std::fabs(num(ns, "x1") - num(n, "cx")) < 0.02);
    BOOST_TEST(std::fabs(num(ln, "x1") - num(L, "cx")) < 0.02);
    BOOST_TEST(std::fabs(num(ns, "x2") - num(S, "cx")) < 0.02);
    // Equal angles at N (reflection law, in pixels): |L-N| and |S-N| symmetric about the normal,
    // here |S| = |L| so the drawn segments have the same length.
    double l1 = std::hypot(num(ln, "x1") - num(ln, "x2"), num(ln, "y1") - num(ln, "y2"));
    double l2 = std::hypot(num(ns, "x1") - num(ns, "x2"), num(ns, "y1") - num(ns, "y2"));
    BOOST_TEST(std::fabs(l1 - l2) < 0.05);
}

BOOST_AUTO_TEST_CASE(shadowed_and_invalid_pictures) {
    DoubleQuery q = dq({3, 0, 0}, {-2, 0.5, 0});  // shadowed (hand-derived: b = -6, G < 0)
    Result r = solve(to_query(q), Path::certified);
    BOOST_TEST_REQUIRE((r.classification.status == Status::shadowed));
    Doc d = parse_svg(plot_query_svg(q, r));
    BOOST_TEST(d.by_id("segment-LS") != nullptr);
    BOOST_TEST(d.by_id("ray-LN") == nullptr);
    BOOST_TEST(d.by_id("N") == nullptr);
    BOOST_TEST(d.by_id("title")->text.find("shadowed") != std::string::npos);
    DoubleQuery bad = dq({3, 0, 0}, {0.5, 0, 0});  // light inside
    Result rb = solve(to_query(bad), Path::certified);
    Doc db = parse_svg(plot_query_svg(bad, rb));
    BOOST_TEST(db.by_id("title")->text.find("invalid") != std::string::npos);
    BOOST_TEST(db.by_id("title")->text.find("light_not_outside") != std::string::npos);
    BOOST_TEST(db.by_id("shadow") == nullptr);
}

BOOST_AUTO_TEST_CASE(map_tiles_the_grid_and_has_a_legend) {
    MapOptions mo;
    mo.base.l = {2.5, 0, 0};
    default_map_plane(mo);
    mo.nx = 40;
    mo.ny = 30;
    mo.cell_pixels = 3;
    mo.implementation = Builtin::seed;
    MapSummary sum;
    Doc d = parse_svg(plot_map_svg(mo, &sum));
    const Element* cells = d.by_id("cells");
    BOOST_TEST_REQUIRE(cells != nullptr);
    std::map<double, double> row_width;
    for (const auto& rc : cells->children) {
        BOOST_TEST(rc.name == "rect");
        const std::string& fill = rc.attrs.at("fill");
        BOOST_TEST((fill.size() == 7 && fill[0] == '#'), fill);
        row_width[std::stod(rc.attrs.at("y"))] += std::stod(rc.attrs.at("width"));
    }
    BOOST_TEST(row_width.size() == 30u);
    for (const auto& [y, w] : row_width) BOOST_TEST(w == 40.0 * 3, "row at y=" << y);
    BOOST_TEST(d.by_id("legend") != nullptr);
    BOOST_TEST(d.by_id("light") != nullptr);
    BOOST_TEST(d.by_id("sphere") != nullptr);
    BOOST_TEST(d.by_id("summary")->text.find("misclassified") != std::string::npos);
    BOOST_TEST(sum.cells == 1200u);
    BOOST_TEST(sum.reflects + sum.shadowed + sum.invalid == sum.cells);
    BOOST_TEST(sum.shadowed > 0u);
    BOOST_TEST(sum.misclassified > 0u);  // the seed's rule reports reflections in the shadow (issue 2)
}

BOOST_AUTO_TEST_CASE(cli_writes_svg) {
    std::string tmpl = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/alhazen_test_plot_XXXXXX";
    BOOST_TEST_REQUIRE(::mkdtemp(tmpl.data()) != nullptr);
    const std::string out = tmpl + "/plot.svg";
    int rc = std::system((std::string(ALHAZEN_CLI_PATH) + " plot query --S=-2,1,0 --L 1,1,1 --output " + out).c_str());
    BOOST_TEST_REQUIRE(WEXITSTATUS(rc) == 0);
    std::ifstream f(out);
    std::stringstream ss;
    ss << f.rdbuf();
    Doc d = parse_svg(ss.str());
    BOOST_TEST(d.by_id("title")->text.find("pole") != std::string::npos);  // the pole example
    rc = std::system((std::string(ALHAZEN_CLI_PATH) + " plot map --L 3,0,0 --grid 20x10 --output " + out + " 2>/dev/null").c_str());
    BOOST_TEST(WEXITSTATUS(rc) == 0);
    rc = std::system((std::string(ALHAZEN_CLI_PATH) + " plot map --grid 20x10 > /dev/null 2>&1").c_str());
    BOOST_TEST(WEXITSTATUS(rc) == 2);  // no light
    rc = std::system((std::string(ALHAZEN_CLI_PATH) + " plot sideways > /dev/null 2>&1").c_str());
    BOOST_TEST(WEXITSTATUS(rc) == 2);
    std::remove(out.c_str());
    ::rmdir(tmpl.c_str());
}
