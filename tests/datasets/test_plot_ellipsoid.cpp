// `plot query` on an ellipsoid (src/datasets/plot_ellipsoid.cpp): the SVG is well formed and its
// drawing is consistent with facts derived here, not with the drawing code:
//  - semi-axes (3, 2, 1) with S and L in the plane z = 0: N_z = 0 (docs/ellipsoid.md Lemma E4), so
//    the plane of incidence is z = 0 and the section is x^2/9 + y^2/4 = 1: the drawn ellipse has
//    semi-axes in the ratio 3 : 2, is centred on C's pixel, and its radius along C -> S's direction
//    matches |S - C| at the picture's scale; N lies on it within the drawing's resolution;
//  - WGS84 (a LEO receiver, N off the plane of C, S, L): N on the drawn ellipse; the drawn normal
//    at N is perpendicular to the ellipse's tangent there (the 3-D normal lies in the plane of
//    incidence, so it is the section's normal); the rays make equal angles with it (mirror law in
//    pixels); the section's axis ratio is between 1 and a/b (every plane section of an ellipsoid
//    of revolution with semi-axes a, a, b);
//  - shadowed: the section by the plane of C, S, L is centred on C; the CLI draws --ellipsoid and
//    an ellipsoid dataset record, and refuses --ellipsoid with --radius.
#define BOOST_TEST_MODULE datasets_plot_ellipsoid
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "alhazen/ellipsoid.hpp"
#include "datasets/plot.hpp"
#include "hardening/process.hpp"
#include "support/svg_doc.hpp"

using namespace alhazen;
using namespace alhazen::datasets;
using namespace alhazen_test::svg;

namespace {

struct Drawn {
    double cx, cy, rx, ry, phi;  // phi: the SVG rotation in radians (screen orientation)
};

Drawn ellipse_of(const Doc& d) {
    const Element* e = d.by_id("section");
    BOOST_TEST_REQUIRE(e != nullptr);
    Drawn s{num(e, "cx"), num(e, "cy"), num(e, "rx"), num(e, "ry"), 0};
    const std::string t = e->attrs.at("transform");  // "rotate(DEG CX CY)"
    BOOST_TEST_REQUIRE(t.rfind("rotate(", 0) == 0);
    s.phi = std::stod(t.substr(7)) * M_PI / 180;
    return s;
}

// Ellipse-local coordinates of pixel (x, y) (undoing the rotation) divided by the radii.
std::array<double, 2> local(const Drawn& s, double x, double y) {
    const double dx = x - s.cx, dy = y - s.cy, c = std::cos(s.phi), sn = std::sin(s.phi);
    return {(c * dx + sn * dy) / s.rx, (-sn * dx + c * dy) / s.ry};
}

double level(const Drawn& s, double x, double y) {
    const auto u = local(s, x, y);
    return std::hypot(u[0], u[1]);  // 1 on the ellipse
}

double angle(double ax, double ay, double bx, double by) {
    return std::acos(std::clamp((ax * bx + ay * by) / (std::hypot(ax, ay) * std::hypot(bx, by)), -1.0, 1.0));
}

EllipsoidQuery eq(const DoubleQuery& q, const Point& axes) { return to_ellipsoid_query(q, axes); }

std::array<double, 3> near3(const Point& p) { return {p[0].as_double(), p[1].as_double(), p[2].as_double()}; }

}  // namespace

BOOST_AUTO_TEST_CASE(section_in_a_symmetry_plane) {
    DoubleQuery q;
    q.s = {5, 1, 0};
    q.l = {1, 4, 0};
    const Point axes{Number(3.0), Number(2.0), Number(1.0)};
    const Result r = solve_ellipsoid(eq(q, axes), Path::certified);
    BOOST_TEST_REQUIRE((r.classification.status == Status::reflects));
    BOOST_TEST(r.n[2] == 0.0);
    const std::string svg = plot_ellipsoid_query_svg(q, near3(axes), r);
    const Doc d = parse_svg(svg);
    check_finite_numbers(svg, d);
    for (const char* id : {"section", "ray-LN", "ray-NS", "N", "S", "L", "normal", "title", "plane"})
        BOOST_TEST(d.by_id(id) != nullptr, id);
    BOOST_TEST(d.by_id("plane")->text.find("plane of incidence") != std::string::npos);
    const Drawn s = ellipse_of(d);
    BOOST_TEST(std::max(s.rx, s.ry) / std::min(s.rx, s.ry) == 1.5, boost::test_tools::tolerance(1e-3));
    const Element *n = d.by_id("N"), *S = d.by_id("S"), *L = d.by_id("L");
    const double res = 1.0 / std::min(s.rx, s.ry);  // one pixel, relative
    BOOST_TEST(std::fabs(level(s, num(n, "cx"), num(n, "cy")) - 1) < 2 * res);
    // C is on the plane z = 0: its pixel is the ellipse's centre. The picture's scale from S and L:
    // |S - C| = sqrt 26 and |L - C| = sqrt 17 map to the pixel distances from the centre.
    const double ps = std::hypot(num(S, "cx") - s.cx, num(S, "cy") - s.cy) / std::sqrt(26.0);
    const double pl = std::hypot(num(L, "cx") - s.cx, num(L, "cy") - s.cy) / std::sqrt(17.0);
    BOOST_TEST(ps == pl, boost::test_tools::tolerance(1e-3));
    BOOST_TEST(std::max(s.rx, s.ry) == 3 * ps, boost::test_tools::tolerance(1e-3));
    BOOST_TEST(std::min(s.rx, s.ry) == 2 * ps, boost::test_tools::tolerance(1e-3));
    BOOST_TEST(level(s, num(S, "cx"), num(S, "cy")) > 1);  // S outside the section
}

BOOST_AUTO_TEST_CASE(wgs84_section_normal_and_mirror_law) {
    DoubleQuery q;
    q.s = {5.18881e6, 9.14927e5, 4.42109e6};  // docs/ellipsoid.md's worked example
    q.l = {1.43214e7, -5.21256e6, 2.17657e7};
    Point axes;
    BOOST_TEST_REQUIRE(ellipsoid_datum("wgs84", axes));
    const Result r = solve_ellipsoid(eq(q, axes), Path::certified);
    BOOST_TEST_REQUIRE((r.classification.status == Status::reflects));
    const std::string svg = plot_ellipsoid_query_svg(q, near3(axes), r);
    const Doc d = parse_svg(svg);
    check_finite_numbers(svg, d);
    const Drawn s = ellipse_of(d);
    const double ratio = std::max(s.rx, s.ry) / std::min(s.rx, s.ry);
    BOOST_TEST(ratio >= 1 - 1e-9);
    BOOST_TEST(ratio <= 298.257223563 / 297.257223563 + 1e-6);
    const Element *n = d.by_id("N"), *ln = d.by_id("ray-LN"), *ns = d.by_id("ray-NS"), *nl = d.by_id("normal");
    const double nx = num(n, "cx"), ny = num(n, "cy");
    BOOST_TEST(std::fabs(level(s, nx, ny) - 1) < 2.0 / std::min(s.rx, s.ry));
    // The ellipse's normal at N (the gradient of its implicit equation, in pixels).
    const auto u = local(s, nx, ny);
    const double c = std::cos(s.phi), sn = std::sin(s.phi);
    const double gx = c * u[0] / s.rx - sn * u[1] / s.ry, gy = sn * u[0] / s.rx + c * u[1] / s.ry;
    const double dx = num(nl, "x2") - num(nl, "x1"), dy = num(nl, "y2") - num(nl, "y1");
    const double a = angle(gx, gy, dx, dy);
    BOOST_TEST(std::min(a, M_PI - a) < 0.01, "drawn normal vs the section's normal: " << a << " rad");
    BOOST_TEST(std::fabs(num(ln, "x2") - nx) < 0.02);
    BOOST_TEST(std::fabs(num(ns, "x1") - nx) < 0.02);
    const double al = angle(num(ln, "x1") - nx, num(ln, "y1") - ny, -dx, -dy);
    const double as = angle(num(ns, "x2") - nx, num(ns, "y2") - ny, -dx, -dy);
    const double al2 = std::min(al, M_PI - al), as2 = std::min(as, M_PI - as);
    BOOST_TEST(std::fabs(al2 - as2) < 0.01, "angles with the normal: " << al2 << " vs " << as2);
}

BOOST_AUTO_TEST_CASE(shadowed_section_through_the_centre_and_cli) {
    DoubleQuery q;
    q.s = {4, 0.5, 0.25};
    q.l = {-4, -0.5, 0};
    q.center = {1, 2, 3};
    q.s = {q.s[0] + 1, q.s[1] + 2, q.s[2] + 3};
    q.l = {q.l[0] + 1, q.l[1] + 2, q.l[2] + 3};
    const Point axes{Number(3.0), Number(2.0), Number(1.0)};
    const Result r = solve_ellipsoid(eq(q, axes), Path::certified);
    BOOST_TEST_REQUIRE((r.classification.status == Status::shadowed));
    const Doc d = parse_svg(plot_ellipsoid_query_svg(q, near3(axes), r));
    const Drawn s = ellipse_of(d);
    const Element* c = d.by_id("C");
    BOOST_TEST_REQUIRE(c != nullptr);
    BOOST_TEST(std::fabs(num(c, "cx") - s.cx) < 0.02);
    BOOST_TEST(std::fabs(num(c, "cy") - s.cy) < 0.02);
    BOOST_TEST(d.by_id("segment-LS") != nullptr);
    BOOST_TEST(d.by_id("N") == nullptr);

    alhazen_test::TempDir dir("test_plot_ellipsoid");
    auto cli = [&](std::vector<std::string> a) {
        a.insert(a.begin(), ALHAZEN_CLI_PATH);
        return alhazen_test::run_process(a, "", dir, 120 * alhazen_test::timeout_scale());
    };
    const std::string out = dir.file("e.svg");
    auto p = cli({"plot", "query", "--S", "5188807.95,914926.84,4421093.18", "--L", "14321400,-5212560,21765700",
                  "--ellipsoid", "wgs84", "--output", out});
    BOOST_TEST(p.code == 0, p.err);
    const Doc dp = parse_svg(alhazen_test::slurp_file(out));
    BOOST_TEST(dp.by_id("title")->text.find("ellipsoid   status: reflects") != std::string::npos);
    const std::string ds = dir.file("d.jsonl");
    BOOST_TEST(cli({"generate", "--families", "ellipsoid_tangent", "--count", "3", "--output", ds}).code == 0);
    auto pr = cli({"plot", "query", "--dataset", ds, "--index", "1", "--output", out});
    BOOST_TEST(pr.code == 0, pr.err);
    BOOST_TEST(parse_svg(alhazen_test::slurp_file(out)).by_id("section") != nullptr);
    auto bad = cli({"plot", "query", "--S", "5,1,0", "--L", "1,4,0", "--ellipsoid", "3,2,1", "--radius", "2"});
    BOOST_TEST(bad.code == 2);
    BOOST_TEST(bad.err.find("--ellipsoid is for plot query") != std::string::npos, bad.err);
}
