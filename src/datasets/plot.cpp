// The query cross-section picture (plot.hpp; docs/datasets.md, "plot").
// Geometry in the frame of plot.hpp: C at the origin, L on the positive
// first axis at distance d = |L-C|, tangency points at angles +-a with
// cos a = R/d, the shadow = the region beyond the circle between the tangent
// rays (drawn as the polygon T+ -> far side of the circle -> T- -> far points
// on the tangent rays; the disk is drawn over it), the lit arc |theta| <= a,
// and the arc seen from S, |theta - phi_S| <= b with cos b = R/|S-C|.
// Degenerate cases: S on the line CL (any perpendicular second axis), S on
// or inside the sphere (no seen arc; S drawn), L inside (no tangency
// points), R <= 0 (no circle; the title says invalid), points far from the
// sphere (drawn to scale: the sphere may be small).
// Magnitudes: the drawing never computes with the raw coordinates.  All
// inputs are first scaled by one power of two (exact) so the largest is in
// [1, 2); the offsets from C are then scaled again by the power of two that
// brings the largest of them (and R, rescaled directly from the input so a
// tiny R does not underflow) to [1, 2).  Every later quantity is a bounded
// function of those, so coordinates from 1e-300 to DBL_MAX, mixed, give
// finite pixel coordinates; points that coincide at that scale are drawn on
// top of each other, a sphere far below a pixel as a point.  A query with a
// non-finite input (a coordinate beyond the double range, as `plot query
// --S 1e400,...` gives) is refused: std::invalid_argument naming the field.
// A certified N that rounds to infinity is not drawn (the title says so).
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "datasets/plot.hpp"
#include "datasets/plot_svg.hpp"

namespace alhazen::datasets {

namespace {

using plot_svg::finite3;
using plot_svg::max_abs;
using plot_svg::non_finite_seen;
using plot_svg::num;
using plot_svg::P2;
using plot_svg::pi;
using plot_svg::pt;
using plot_svg::scaled;
using plot_svg::short_num;
using plot_svg::View;
using V3 = plot_svg::V3;
using plot_svg::dot;
using plot_svg::norm;
using plot_svg::sub;

}  // namespace

std::string xml_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            case '\'': o += "&apos;"; break;
            default: o.push_back(c);
        }
    }
    return o;
}

std::string plot_query_svg(const DoubleQuery& q, const Result& r, int width, int height) {
    {
        const double* f[10] = {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2],
                               &q.center[0], &q.center[1], &q.center[2], &q.radius};
        for (int i = 0; i < 10; ++i)
            if (!std::isfinite(*f[i]))
                throw std::invalid_argument(std::string("cannot plot: input ") + input_field_names[i] +
                                            " is not a finite double (beyond the double range?)");
    }
    const bool reflects = r.classification.status == Status::reflects;
    const bool n_drawn = reflects && finite3(r.n);
    // Exact power-of-two normalisation (file comment).
    double m1 = std::max({max_abs(q.s), max_abs(q.l), max_abs(q.center), std::fabs(q.radius)});
    if (n_drawn) m1 = std::max(m1, max_abs(r.n));
    const int k1 = m1 > 0 ? std::ilogb(m1) : 0;
    const V3 c1 = scaled(q.center, -k1);
    V3 ls = sub(scaled(q.l, -k1), c1), ss = sub(scaled(q.s, -k1), c1);
    V3 ns = n_drawn ? sub(scaled(r.n, -k1), c1) : V3{0, 0, 0};
    // The second scale: the largest offset from C, or R (its exponent taken
    // from the input, so a tiny R does not underflow at the first scale).
    const double m2 = std::max({max_abs(ls), max_abs(ss), max_abs(ns)});
    int k2 = m2 > 0 ? std::ilogb(m2) : INT_MIN;
    if (q.radius != 0) k2 = std::max(k2, std::ilogb(q.radius) - k1);
    if (k2 == INT_MIN) k2 = 0;  // every point at C and R = 0
    ls = scaled(ls, -k2), ss = scaled(ss, -k2), ns = scaled(ns, -k2);
    const double R = std::ldexp(q.radius, -k1 - k2);
    const double d = norm(ls);
    V3 e1 = d > 0 ? V3{ls[0] / d, ls[1] / d, ls[2] / d} : V3{1, 0, 0};
    V3 w = sub(ss, V3{dot(ss, e1) * e1[0], dot(ss, e1) * e1[1], dot(ss, e1) * e1[2]});
    if (!(norm(w) > 1e-12 * std::max(norm(ss), 1e-300))) {  // S on the line CL: any perpendicular
        V3 t = std::fabs(e1[0]) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
        w = sub(t, V3{dot(t, e1) * e1[0], dot(t, e1) * e1[1], dot(t, e1) * e1[2]});
    }
    const double wn = norm(w);
    const V3 e2{w[0] / wn, w[1] / wn, w[2] / wn};
    auto proj = [&](const V3& y) { return P2{dot(y, e1), dot(y, e2)}; };
    const P2 L2 = proj(ls), S2 = proj(ss), C2{0, 0};
    const P2 N2 = n_drawn ? proj(ns) : P2{0, 0};
    non_finite_seen = false;

    // View box: the circle, S, L (and N) with a margin; the legend strip on top.
    double xmin = -std::fabs(R), xmax = std::fabs(R), ymin = -std::fabs(R), ymax = std::fabs(R);
    for (P2 p : {L2, S2}) xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    double span = 0;  // every point at C and R = 0: span 1
    const View v = plot_svg::fit_view(xmin, xmax, ymin, ymax, width, height, span);
    const double far = 4 * span;  // beyond the view

    std::string o = plot_svg::svg_open(width, height);
    const bool sphere_ok = R > 0;
    const bool light_out = sphere_ok && d > R;
    double a = light_out ? std::acos(R / d) : 0;
    P2 Tp{R * std::cos(a), R * std::sin(a)}, Tm{R * std::cos(a), -R * std::sin(a)};
    if (light_out) {
        // Shadow: T+ -> far side of the circle -> T- -> far along the tangent rays.
        std::string path = "M" + pt(v, Tp);
        const int steps = 96;
        for (int i = 1; i <= steps; ++i) {
            double th = a + (2 * pi - 2 * a) * i / steps;
            path += " L" + pt(v, P2{R * std::cos(th), R * std::sin(th)});
        }
        auto farp = [&](P2 t) {
            double dx = t.x - L2.x, dy = t.y - L2.y, n = std::hypot(dx, dy);
            return n > 0 ? P2{t.x + far * dx / n, t.y + far * dy / n} : t;
        };
        path += " L" + pt(v, farp(Tm)) + " L" + pt(v, farp(Tp)) + " Z";
        o += "<path id=\"shadow\" d=\"" + path + "\" fill=\"#5d6d7e\" fill-opacity=\"0.35\" stroke=\"none\"/>\n";
        o += "<line id=\"tangent-plus\" x1=\"" + num(v.px(L2).x) + "\" y1=\"" + num(v.px(L2).y) + "\" x2=\"" +
             num(v.px(Tp).x) + "\" y2=\"" + num(v.px(Tp).y) + "\" stroke=\"#7f8c8d\" stroke-dasharray=\"4,4\"/>\n";
        o += "<line id=\"tangent-minus\" x1=\"" + num(v.px(L2).x) + "\" y1=\"" + num(v.px(L2).y) + "\" x2=\"" +
             num(v.px(Tm).x) + "\" y2=\"" + num(v.px(Tm).y) + "\" stroke=\"#7f8c8d\" stroke-dasharray=\"4,4\"/>\n";
    }
    if (sphere_ok) {
        P2 c = v.px(C2);
        o += "<circle id=\"sphere\" cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"" + num(v.scale * R) +
             "\" fill=\"#d6eaf8\" stroke=\"#1b4f72\" stroke-width=\"2\"/>\n";
        // The lit arc just outside the circle, the seen arc just inside: N lies where both show.
        auto arc = [&](const char* id, double from, double to, const char* colour, double offset_px) {
            std::string p;
            const int steps = 64;
            const double rr = R + offset_px / v.scale;
            for (int i = 0; i <= steps; ++i) {
                double th = from + (to - from) * i / steps;
                p += (i ? " L" : "M") + pt(v, P2{rr * std::cos(th), rr * std::sin(th)});
            }
            o += std::string("<path id=\"") + id + "\" d=\"" + p + "\" fill=\"none\" stroke=\"" + colour +
                 "\" stroke-width=\"5\"/>\n";
        };
        if (light_out) arc("lit-arc", -a, a, "#f4d03f", 3.5);
        const double ds = std::hypot(S2.x, S2.y);
        if (ds > R) {
            double b = std::acos(R / ds), phi = std::atan2(S2.y, S2.x);
            arc("seen-arc", phi - b, phi + b, "#5dade2", -3.5);
        }
        o += "<circle cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"3\" fill=\"#1b4f72\"/>\n";
        o += "<text x=\"" + num(c.x + 6) + "\" y=\"" + num(c.y + 16) + "\" font-family=\"sans-serif\" font-size=\"14\">C</text>\n";
    }
    if (light_out)
        for (P2 t : {Tp, Tm}) {
            P2 p = v.px(t);
            o += "<circle class=\"tangency\" cx=\"" + num(p.x) + "\" cy=\"" + num(p.y) +
                 "\" r=\"4\" fill=\"#ffffff\" stroke=\"#7f8c8d\" stroke-width=\"2\"/>\n";
        }
    auto seg = [&](const char* id, P2 p, P2 q2, const char* extra) {
        P2 a1 = v.px(p), b1 = v.px(q2);
        o += std::string("<line id=\"") + id + "\" x1=\"" + num(a1.x) + "\" y1=\"" + num(a1.y) + "\" x2=\"" + num(b1.x) +
             "\" y2=\"" + num(b1.y) + "\" " + extra + "/>\n";
    };
    if (n_drawn) {
        seg("normal", C2, P2{N2.x * 1.35, N2.y * 1.35}, "stroke=\"#1b4f72\" stroke-dasharray=\"2,4\"");
        seg("ray-LN", L2, N2, "stroke=\"#c0392b\" stroke-width=\"2.5\" marker-end=\"url(#arrow)\"");
        seg("ray-NS", N2, S2, "stroke=\"#c0392b\" stroke-width=\"2.5\" marker-end=\"url(#arrow)\"");
        P2 n = v.px(N2);
        o += "<circle id=\"N\" cx=\"" + num(n.x) + "\" cy=\"" + num(n.y) + "\" r=\"6\" fill=\"#c0392b\"/>\n";
        o += "<text x=\"" + num(n.x + 9) + "\" y=\"" + num(n.y - 9) + "\" font-family=\"sans-serif\" font-size=\"16\" font-weight=\"bold\">N</text>\n";
    } else if (r.classification.status == Status::shadowed) {
        seg("segment-LS", L2, S2, "stroke=\"#c0392b\" stroke-width=\"2\" stroke-dasharray=\"8,5\"");
    }
    plot_svg::append_endpoints(o, v, L2, S2);
    // Title and legend.
    std::string flags;
    for (const auto& f : flag_names(r.classification.flags)) flags += (flags.empty() ? "" : ", ") + f;
    std::string title = std::string("status: ") + to_string(r.classification.status) + (flags.empty() ? "" : "   flags: " + flags);
    if (n_drawn) title += "   N = (" + short_num(r.n[0]) + ", " + short_num(r.n[1]) + ", " + short_num(r.n[2]) + ")";
    else if (reflects) title += "   N beyond the double range (not drawn)";
    o += "<text id=\"title\" x=\"12\" y=\"24\" font-family=\"sans-serif\" font-size=\"16\">" + xml_escape(title) + "</text>\n";
    o += "<g font-family=\"sans-serif\" font-size=\"12\">"
         "<rect x=\"12\" y=\"38\" width=\"14\" height=\"14\" fill=\"#5d6d7e\" fill-opacity=\"0.35\"/>"
         "<text x=\"30\" y=\"50\">shadow of the sphere</text>"
         "<rect x=\"170\" y=\"43\" width=\"22\" height=\"5\" fill=\"#f4d03f\"/><text x=\"196\" y=\"50\">lit from L</text>"
         "<rect x=\"270\" y=\"43\" width=\"22\" height=\"5\" fill=\"#5dade2\"/><text x=\"296\" y=\"50\">seen from S</text>"
         "<circle cx=\"386\" cy=\"46\" r=\"4\" fill=\"#ffffff\" stroke=\"#7f8c8d\" stroke-width=\"2\"/>"
         "<text x=\"394\" y=\"50\">tangency points (from L)</text>"
         "<text x=\"560\" y=\"50\">plane of C, S, L (to scale)</text></g>\n";
    o += "</svg>\n";
    if (non_finite_seen) throw std::logic_error("plot query: a non-finite pixel coordinate (a bug: please report the query)");
    return o;
}

}  // namespace alhazen::datasets
