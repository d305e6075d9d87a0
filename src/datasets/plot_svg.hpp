// Internal to the plots (plot.cpp, plot_ellipsoid.cpp): the SVG number writer, the
// plane-to-pixel view and the small vector helpers the query pictures share
// (docs/datasets.md, "plot").  Pixel coordinates are bounded by construction in each
// picture (its file comment); num() clamps a pathological value and records a
// non-finite one in non_finite_seen, which the pictures report as a bug.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace alhazen::datasets::plot_svg {

constexpr double pi = 3.14159265358979323846;

using V3 = std::array<double, 3>;
struct P2 {
    double x, y;
};

inline V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const V3& a) { return std::sqrt(dot(a, a)); }

// Pixel coordinates are bounded by construction (see the file comment);
// this clamp only keeps a pathological value from printing 300 digits or a
// "nan": a non-finite value is a bug, reported by plot_query_svg.
inline thread_local bool non_finite_seen = false;

inline std::string num(double v) {
    if (!std::isfinite(v)) {
        non_finite_seen = true;
        v = 0;
    }
    v = std::max(-1e7, std::min(1e7, v));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

inline double max_abs(const V3& a) { return std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])}); }

inline V3 scaled(const V3& a, int e) { return {std::ldexp(a[0], e), std::ldexp(a[1], e), std::ldexp(a[2], e)}; }

inline bool finite3(const V3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

inline std::string short_num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// Maps plane coordinates to pixels (y up in the plane, down on screen).
struct View {
    double scale = 1, ox = 0, oy = 0;
    P2 px(P2 p) const { return {ox + scale * p.x, oy - scale * p.y}; }
};

// The view of the box [xmin, xmax] x [ymin, ymax] with a margin of 12% of its span (set in
// `span`; 1 for an empty box) below a 70-pixel legend strip, centred, to scale.
inline View fit_view(double xmin, double xmax, double ymin, double ymax, int width, int height, double& span) {
    span = std::max(xmax - xmin, ymax - ymin);
    if (!(span > 0)) span = 1;
    xmin -= 0.12 * span, xmax += 0.12 * span, ymin -= 0.12 * span, ymax += 0.12 * span;
    const double top = 70;
    View v;
    v.scale = std::min(width / (xmax - xmin), (height - top) / (ymax - ymin));
    v.ox = (width - v.scale * (xmax + xmin)) / 2;
    v.oy = top + ((height - top) + v.scale * (ymax + ymin)) / 2;
    return v;
}

inline std::string pt(const View& v, P2 p) {
    P2 q = v.px(p);
    return num(q.x) + "," + num(q.y);
}

// The document's start: XML declaration, <svg>, the arrow marker of the rays, white background.
inline std::string svg_open(int width, int height) {
    std::string o;
    o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
         std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) + "\">\n";
    o += "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
         "orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#c0392b\"/></marker></defs>\n";
    o += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(width) + "\" height=\"" + std::to_string(height) +
         "\" fill=\"#ffffff\"/>\n";
    return o;
}

// The light L and the receiver S: labelled dots (ids "L", "S").
inline void append_endpoints(std::string& o, const View& v, P2 l, P2 s) {
    const P2 pts[2] = {l, s};
    const char* labels[2] = {"L", "S"};
    const char* colours[2] = {"#d68910", "#1e8449"};
    for (int i = 0; i < 2; ++i) {
        const P2 p = v.px(pts[i]);
        o += std::string("<circle id=\"") + labels[i] + "\" cx=\"" + num(p.x) + "\" cy=\"" + num(p.y) + "\" r=\"7\" fill=\"" +
             colours[i] + "\"/>\n";
        o += "<text x=\"" + num(p.x + 10) + "\" y=\"" + num(p.y - 10) +
             "\" font-family=\"sans-serif\" font-size=\"16\" font-weight=\"bold\">" + labels[i] + "</text>\n";
    }
}

}  // namespace alhazen::datasets::plot_svg
