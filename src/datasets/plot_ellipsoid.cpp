// The query picture on an ellipsoid (plot.hpp, plot_ellipsoid_query_svg; docs/datasets.md, "plot").
//
// The plane.  On a sphere N lies in the plane of C, S and L; on an ellipsoid it does not in
// general (N = C + x (S - C) + y (L - C) is the sphere's symmetry).  The picture therefore uses
// the plane of incidence when N exists: it contains L, S, N and, by the reflection law (u, v and
// the normal n at N are coplanar, docs/ellipsoid.md §1), the normal at N, so the section is the
// curve the rays reflect off and the mirror law shows in true angles.  Frame: origin N,
// e1 = (L - N)/|L - N|, e2 the unit component of S - N orthogonal to e1, else (S, L, N
// collinear: grazing, or S = N) of n, else any perpendicular.  Without N (shadowed, invalid): the
// plane of C, S and L, origin C, e1 along L - C, e2 from S - C (or any perpendicular).
//
// The section.  With p = origin - C and <x, y> = sum_i x_i y_i / A_i^2, the plane's points
// X = C + p + a e1 + b e2, w = (a, b), satisfy q(X - C) = w^T M w + 2 g^T w + q(p) with
// M_jk = <e_j, e_k> (positive definite: e1, e2 are independent) and g_j = <p, e_j>.  Completing the
// square, w0 = -M^-1 g and rho = 1 - q(p) + g^T M^-1 g, the section is
// (w - w0)^T M (w - w0) = rho: an ellipse when rho > 0 (a point when rho = 0, empty when < 0).
// With M = R(phi) diag(l1, l2) R(phi)^T, tan 2 phi = 2 M_12 / (M_11 - M_22), it is
// w(t) = w0 + R(phi) (sqrt(rho/l1) cos t, sqrt(rho/l2) sin t): drawn as an SVG <ellipse> with
// those centre and radii, rotated by -phi (the screen's y axis points down).  The normal drawn at
// N is n projected on the plane (n itself for the plane of incidence).
//
// Magnitudes and degenerate cases as in plot.cpp: the inputs are scaled by one power of two, the
// offsets from C by another (exact), so every later quantity is bounded; a section whose numbers
// are not finite at that scale (a body far below a pixel) is not drawn and the title says so.
// The picture uses the nearest doubles of the semi-axes; the status, flags and N shown are the
// certified ones passed in.
#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

#include "datasets/plot.hpp"
#include "datasets/plot_svg.hpp"

namespace alhazen::datasets {

namespace {

using namespace plot_svg;

V3 unit(const V3& a) {
    const double n = norm(a);
    return {a[0] / n, a[1] / n, a[2] / n};
}
V3 minus_along(const V3& a, const V3& e) {
    const double k = dot(a, e);
    return {a[0] - k * e[0], a[1] - k * e[1], a[2] - k * e[2]};
}
// The unit component of the first candidate not (nearly) parallel to e, else any perpendicular.
V3 second_axis(const V3& e, std::initializer_list<V3> candidates) {
    for (const V3& c : candidates) {
        const V3 w = minus_along(c, e);
        if (norm(w) > 1e-12 * std::max(norm(c), 1e-300)) return unit(w);
    }
    return unit(minus_along(std::fabs(e[0]) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0}, e));
}

struct Section {
    bool drawn = false;
    P2 centre{0, 0};
    double r1 = 0, r2 = 0, phi = 0;
};

Section section(const V3& p, const V3& e1, const V3& e2, const V3& d) {
    auto form = [&d](const V3& x, const V3& y) { return d[0] * x[0] * y[0] + d[1] * x[1] * y[1] + d[2] * x[2] * y[2]; };
    const double m11 = form(e1, e1), m12 = form(e1, e2), m22 = form(e2, e2), g1 = form(p, e1), g2 = form(p, e2);
    const double det = m11 * m22 - m12 * m12;
    Section s;
    if (!(det > 0) || !std::isfinite(det)) return s;
    const double w1 = -(m22 * g1 - m12 * g2) / det, w2 = -(m11 * g2 - m12 * g1) / det;
    const double rho = 1 - form(p, p) - (g1 * w1 + g2 * w2);  // g^T M^-1 g = -g . w0
    const double phi = 0.5 * std::atan2(2 * m12, m11 - m22), c = std::cos(phi), sn = std::sin(phi);
    const double l1 = m11 * c * c + 2 * m12 * sn * c + m22 * sn * sn, l2 = m11 * sn * sn - 2 * m12 * sn * c + m22 * c * c;
    s.centre = {w1, w2};
    s.r1 = rho > 0 ? std::sqrt(rho / l1) : 0;
    s.r2 = rho > 0 ? std::sqrt(rho / l2) : 0;
    s.phi = phi;
    s.drawn = rho > 0 && std::isfinite(s.r1) && std::isfinite(s.r2) && std::isfinite(w1) && std::isfinite(w2);
    return s;
}

}  // namespace

std::string plot_ellipsoid_query_svg(const DoubleQuery& q, const std::array<double, 3>& axes, const Result& r, int width,
                                     int height) {
    static const char* const names[12] = {"sx", "sy", "sz", "lx", "ly", "lz", "cx", "cy", "cz", "a", "b", "c"};
    const double* f[12] = {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2],
                           &q.center[0], &q.center[1], &q.center[2], &axes[0], &axes[1], &axes[2]};
    for (int i = 0; i < 12; ++i)
        if (!std::isfinite(*f[i]))
            throw std::invalid_argument(std::string("cannot plot: input ") + names[i] + " is not a finite double");
    const bool n_drawn = r.classification.status == Status::reflects && finite3(r.n);
    double m1 = std::max({max_abs(q.s), max_abs(q.l), max_abs(q.center), max_abs(axes)});
    if (n_drawn) m1 = std::max(m1, max_abs(r.n));
    const int k1 = m1 > 0 ? std::ilogb(m1) : 0;
    const V3 c1 = scaled(q.center, -k1);
    V3 ls = sub(scaled(q.l, -k1), c1), ss = sub(scaled(q.s, -k1), c1);
    V3 ns = n_drawn ? sub(scaled(r.n, -k1), c1) : V3{0, 0, 0};
    const double m2 = std::max({max_abs(ls), max_abs(ss), max_abs(ns), max_abs(scaled(axes, -k1))});
    int k2 = m2 > 0 ? std::ilogb(m2) : 0;
    ls = scaled(ls, -k2), ss = scaled(ss, -k2), ns = scaled(ns, -k2);
    const V3 ax = scaled(axes, -k1 - k2);
    const V3 d{1 / (ax[0] * ax[0]), 1 / (ax[1] * ax[1]), 1 / (ax[2] * ax[2])};
    const bool body_ok = ax[0] > 0 && ax[1] > 0 && ax[2] > 0;
    const V3 nrm = n_drawn && body_ok ? unit(V3{d[0] * ns[0], d[1] * ns[1], d[2] * ns[2]}) : V3{0, 0, 0};

    V3 origin{0, 0, 0}, e1{1, 0, 0}, e2{0, 1, 0};
    if (n_drawn) {
        origin = ns;
        const V3 toward_l = sub(ls, ns);
        e1 = norm(toward_l) > 0 ? unit(toward_l) : (body_ok ? nrm : V3{1, 0, 0});
        e2 = second_axis(e1, {sub(ss, ns), nrm});
    } else {
        e1 = norm(ls) > 0 ? unit(ls) : V3{1, 0, 0};
        e2 = second_axis(e1, {ss});
    }
    auto proj = [&](const V3& y) {
        const V3 t = sub(y, origin);
        return P2{dot(t, e1), dot(t, e2)};
    };
    const P2 L2 = proj(ls), S2 = proj(ss), N2 = proj(ns), C2 = proj(V3{0, 0, 0});
    const Section sec = body_ok ? section(sub(origin, V3{0, 0, 0}), e1, e2, d) : Section{};
    non_finite_seen = false;

    // View: the section's bounding box, S, L (and N) with a margin; the legend strip on top.
    double xmin = std::min(L2.x, S2.x), xmax = std::max(L2.x, S2.x), ymin = std::min(L2.y, S2.y), ymax = std::max(L2.y, S2.y);
    if (sec.drawn) {
        const double c = std::cos(sec.phi), s = std::sin(sec.phi);
        const double hx = std::hypot(sec.r1 * c, sec.r2 * s), hy = std::hypot(sec.r1 * s, sec.r2 * c);
        xmin = std::min(xmin, sec.centre.x - hx), xmax = std::max(xmax, sec.centre.x + hx);
        ymin = std::min(ymin, sec.centre.y - hy), ymax = std::max(ymax, sec.centre.y + hy);
    }
    double span = 0;
    const View v = fit_view(xmin, xmax, ymin, ymax, width, height, span);

    std::string o = svg_open(width, height);
    if (sec.drawn) {
        const P2 c = v.px(sec.centre);
        o += "<ellipse id=\"section\" cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" rx=\"" + num(v.scale * sec.r1) +
             "\" ry=\"" + num(v.scale * sec.r2) + "\" transform=\"rotate(" + num(-sec.phi * 180 / pi) + " " + num(c.x) +
             " " + num(c.y) + ")\" fill=\"#d6eaf8\" stroke=\"#1b4f72\" stroke-width=\"2\"/>\n";
    }
    if (!n_drawn) {
        const P2 c = v.px(C2);
        o += "<circle id=\"C\" cx=\"" + num(c.x) + "\" cy=\"" + num(c.y) + "\" r=\"3\" fill=\"#1b4f72\"/>\n";
        o += "<text x=\"" + num(c.x + 6) + "\" y=\"" + num(c.y + 16) + "\" font-family=\"sans-serif\" font-size=\"14\">C</text>\n";
    }
    auto seg = [&](const char* id, P2 a, P2 b, const char* extra) {
        const P2 p = v.px(a), q2 = v.px(b);
        o += std::string("<line id=\"") + id + "\" x1=\"" + num(p.x) + "\" y1=\"" + num(p.y) + "\" x2=\"" + num(q2.x) +
             "\" y2=\"" + num(q2.y) + "\" " + extra + "/>\n";
    };
    if (n_drawn) {
        const P2 n2{dot(nrm, e1), dot(nrm, e2)};
        const double len = 0.3 * span;
        seg("normal", P2{N2.x - len * n2.x, N2.y - len * n2.y}, P2{N2.x + len * n2.x, N2.y + len * n2.y},
            "stroke=\"#1b4f72\" stroke-dasharray=\"2,4\"");
        seg("ray-LN", L2, N2, "stroke=\"#c0392b\" stroke-width=\"2.5\" marker-end=\"url(#arrow)\"");
        seg("ray-NS", N2, S2, "stroke=\"#c0392b\" stroke-width=\"2.5\" marker-end=\"url(#arrow)\"");
        const P2 n = v.px(N2);
        o += "<circle id=\"N\" cx=\"" + num(n.x) + "\" cy=\"" + num(n.y) + "\" r=\"6\" fill=\"#c0392b\"/>\n";
        o += "<text x=\"" + num(n.x + 9) + "\" y=\"" + num(n.y - 9) +
             "\" font-family=\"sans-serif\" font-size=\"16\" font-weight=\"bold\">N</text>\n";
    } else if (r.classification.status == Status::shadowed) {
        seg("segment-LS", L2, S2, "stroke=\"#c0392b\" stroke-width=\"2\" stroke-dasharray=\"8,5\"");
    }
    append_endpoints(o, v, L2, S2);
    std::string flags;
    for (const auto& fl : flag_names(r.classification.flags)) flags += (flags.empty() ? "" : ", ") + fl;
    std::string title = std::string("ellipsoid   status: ") + to_string(r.classification.status) +
                        (flags.empty() ? "" : "   flags: " + flags);
    if (n_drawn) title += "   N = (" + short_num(r.n[0]) + ", " + short_num(r.n[1]) + ", " + short_num(r.n[2]) + ")";
    o += "<text id=\"title\" x=\"12\" y=\"24\" font-family=\"sans-serif\" font-size=\"16\">" + xml_escape(title) + "</text>\n";
    o += std::string("<text id=\"plane\" x=\"12\" y=\"50\" font-family=\"sans-serif\" font-size=\"12\">") +
         (n_drawn ? "section of the ellipsoid by the plane of incidence (L, S, N and the normal at N), to scale"
                  : "section of the ellipsoid by the plane of C, S, L, to scale") +
         (sec.drawn ? "" : " (the section is below the drawing's resolution: not drawn)") + "</text>\n";
    o += "</svg>\n";
    if (non_finite_seen) throw std::logic_error("plot query: a non-finite pixel coordinate (a bug: please report the query)");
    return o;
}

}  // namespace alhazen::datasets
