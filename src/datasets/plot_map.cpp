// The status map (plot.hpp; docs/datasets.md, "plot").  Receiver cell
// (i, j) is S = P + x_i u + y_j v at the cell centre (rounded to doubles:
// those doubles ARE the receivers whose certified answer is computed).
// Colour of a cell:
//   S inside the sphere (certified invalid)           light grey
//   certified shadowed, implementation agrees         dark grey
//   certified reflects, implementation reflects       ramp by ulp error e:
//       bucket 0 for e = 0, bucket 1 + floor(log2 e) for e >= 1, capped at
//       the last bucket (>= 2^20 ulps or non-finite)
//   implementation reflects where the certified answer does not   magenta
//   implementation does not reflect where the certified one does  cyan
// Cells are run-length merged per row (one <rect> per run).  The overlay
// draws the sphere's section by the plane, the light's projection and, when
// the plane contains C and L, the two tangent lines bounding the shadow.
// Magnitudes: a receiver whose coordinates are not finite doubles (the plane
// or extent reach beyond the double range) is not a query: its cell is drawn
// white and counted as unrepresentable, never passed to the solver.  Lengths
// are computed with an exact power-of-two prescaling (no overflow in |L-C|
// up to DBL_MAX coordinates), and the overlay is computed in coordinates
// scaled by one power of two, so pixel positions are finite for any finite
// input.  A non-finite light, centre or radius (beyond the double range) is
// refused: std::invalid_argument naming it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "datasets/plot.hpp"

namespace alhazen::datasets {

namespace {

using V3 = std::array<double, 3>;

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

constexpr int ramp_buckets = 22;  // 0, 1, 2-3, ..., 2^19..2^20-1, >= 2^20

// Viridis-like ramp sampled at 8 stops, interpolated linearly.
std::string ramp_colour(int bucket) {
    static const int stops[8][3] = {{68, 1, 84},    {70, 50, 127},  {54, 92, 141},  {39, 127, 142},
                                    {31, 161, 135}, {74, 194, 109}, {159, 218, 58}, {253, 231, 37}};
    double t = static_cast<double>(bucket) / (ramp_buckets - 1) * 7.0;
    int k = std::min(6, static_cast<int>(t));
    double f = t - k;
    char buf[16];
    int rgb[3];
    for (int c = 0; c < 3; ++c) rgb[c] = static_cast<int>(std::lround(stops[k][c] + f * (stops[k + 1][c] - stops[k][c])));
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
    return buf;
}

int bucket_of(std::uint64_t ulps) {
    if (ulps == 0) return 0;
    if (ulps == UINT64_MAX) return ramp_buckets - 1;
    int k = 63;
    while (!(ulps >> k)) --k;
    return std::min(ramp_buckets - 1, 1 + k);
}

std::string bucket_label(int b) {
    if (b == 0) return "0 (correctly rounded)";
    if (b == 1) return "1";
    if (b == ramp_buckets - 1) return ">= 2^20 or non-finite";
    return std::to_string(1ULL << (b - 1)) + "-" + std::to_string((1ULL << b) - 1);
}

double max_abs(const V3& a) { return std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])}); }

V3 scaled(const V3& a, int e) { return {std::ldexp(a[0], e), std::ldexp(a[1], e), std::ldexp(a[2], e)}; }

bool finite3(const V3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

// |a|, without overflow or underflow in the squares (exact 2^k prescaling).
double length(const V3& a) {
    const double m = max_abs(a);
    if (!(m > 0) || !std::isfinite(m)) return m;
    const int k = std::ilogb(m);
    const V3 b = scaled(a, -k);
    return std::ldexp(std::sqrt(dot(b, b)), k);
}

// Returns a / |a| (a != 0, finite).
V3 unit(const V3& a) {
    const double m = max_abs(a);
    const V3 b = scaled(a, -std::ilogb(m));
    const double n = std::sqrt(dot(b, b));
    return {b[0] / n, b[1] / n, b[2] / n};
}

// L - C in coordinates scaled by 2^-k (no overflow), with k returned.
V3 offset_scaled(const V3& l, const V3& c, int& k) {
    const double m = std::max(max_abs(l), max_abs(c));
    k = m > 0 ? std::ilogb(m) : 0;
    return sub(scaled(l, -k), scaled(c, -k));
}

void require_finite_base(const DoubleQuery& b) {
    const double* f[7] = {&b.l[0], &b.l[1], &b.l[2], &b.center[0], &b.center[1], &b.center[2], &b.radius};
    for (int i = 0; i < 7; ++i)
        if (!std::isfinite(*f[i]))
            throw std::invalid_argument(std::string("cannot plot: input ") + input_field_names[i + 3] +
                                        " is not a finite double (beyond the double range?)");
}

std::string num(double v) {
    if (!std::isfinite(v)) v = 0;  // unreachable by construction (file comment)
    v = std::max(-1e7, std::min(1e7, v));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

}  // namespace

void default_map_plane(MapOptions& opt) {
    const DoubleQuery& b = opt.base;
    require_finite_base(b);
    int k = 0;
    const V3 ls = offset_scaled(b.l, b.center, k);
    const double d = std::ldexp(length(ls), k);  // may round to inf only above DBL_MAX
    opt.origin = b.center;
    opt.u = max_abs(ls) > 0 ? unit(ls) : V3{1, 0, 0};
    V3 t = std::fabs(opt.u[2]) < 0.9 ? V3{0, 0, 1} : V3{1, 0, 0};
    // v = t x u normalised: orthogonal to u (and to z when u is not vertical).
    V3 v{t[1] * opt.u[2] - t[2] * opt.u[1], t[2] * opt.u[0] - t[0] * opt.u[2], t[0] * opt.u[1] - t[1] * opt.u[0]};
    double nv = std::sqrt(dot(v, v));
    opt.v = {v[0] / nv, v[1] / nv, v[2] / nv};
    double ext = std::min(std::numeric_limits<double>::max(), std::max(1.25 * d, 2.5 * std::fabs(b.radius)));
    if (!(ext > 0)) ext = 1;  // L = C and R = 0
    opt.half_width = ext;
    opt.half_height = ext * 0.75;
}

std::string plot_map_svg(const MapOptions& opt, MapSummary* summary) {
    const int nx = std::max(1, opt.nx), ny = std::max(1, opt.ny), cp = std::max(1, opt.cell_pixels);
    require_finite_base(opt.base);
    for (const V3* a : {&opt.origin, &opt.u, &opt.v})
        if (!finite3(*a)) throw std::invalid_argument("cannot plot: the map plane (origin, u, v) is not finite");
    if (!std::isfinite(opt.half_width) || !std::isfinite(opt.half_height) || !(opt.half_width > 0) ||
        !(opt.half_height > 0))
        throw std::invalid_argument("cannot plot: the map extent must be positive and finite");
    const std::size_t ncells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    // Cells whose receiver is a finite double become queries (index kept).
    std::vector<DatasetRecord> cells;
    std::vector<Query> queries;
    std::vector<std::size_t> cell_of;
    cells.reserve(ncells), queries.reserve(ncells), cell_of.reserve(ncells);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            // x = hw (-1 + (2i+1)/nx): bounded by hw, no 2*hw overflow.
            double x = opt.half_width * (-1.0 + (2.0 * i + 1.0) / nx);
            double y = opt.half_height * (1.0 - (2.0 * j + 1.0) / ny);  // row 0 at the top
            DoubleQuery q = opt.base;
            for (int k = 0; k < 3; ++k) q.s[k] = opt.origin[k] + x * opt.u[k] + y * opt.v[k];
            if (!finite3(q.s)) continue;
            DatasetRecord rec;
            rec.query = q;
            cells.push_back(rec);
            queries.push_back(to_query(q));
            cell_of.push_back(static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i));
        }
    SolveOptions so;
    so.want_enclosure = false;
    std::vector<Result> cert = solve_batch(queries, Path::certified, so, opt.threads);
    std::vector<Answer> impl;
    builtin_answers(opt.implementation, cells, impl, opt.threads);

    MapSummary sum;
    sum.cells = ncells;
    sum.unrepresentable = ncells - cells.size();
    std::vector<std::string> colour(ncells, "#ffffff");
    for (std::size_t q = 0; q < cells.size(); ++q) {
        const std::size_t k = cell_of[q];
        const Status st = cert[q].classification.status;
        const bool said_reflects = impl[q].kind == Answer::Kind::reflects;
        if (!cert[q].error.empty()) {  // this cell's solve failed (batch outcome)
            colour[k] = "#ff8c00", ++sum.failed;
            continue;
        }
        if (st == Status::reflects) {
            ++sum.reflects;
            if (!said_reflects) {
                colour[k] = "#00e5ff", ++sum.misclassified;
                continue;
            }
            std::uint64_t e = 0;
            for (int c = 0; c < 3; ++c) e = std::max(e, ulp_distance(impl[q].n[c], cert[q].n[c]));
            sum.max_ulps = std::max(sum.max_ulps, e);
            sum.exact_cells += e == 0;
            colour[k] = ramp_colour(bucket_of(e));
        } else {
            (st == Status::shadowed ? sum.shadowed : sum.invalid)++;
            bool wrong = said_reflects || (impl[q].kind == Answer::Kind::shadowed && st != Status::shadowed) ||
                         (impl[q].kind == Answer::Kind::invalid && st != Status::invalid);
            if (wrong) ++sum.misclassified;
            colour[k] = said_reflects ? "#ff00ff" : wrong ? "#ff8c00" : st == Status::shadowed ? "#3b3b3b" : "#e0e0e0";
        }
    }
    if (summary) *summary = sum;

    const int mw = nx * cp, mh = ny * cp, legend = 300, top = 40;
    const int W = mw + legend + 20, H = std::max(mh + top + 20, top + 50 + 16 * (ramp_buckets + 9));
    std::string o;
    o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(W) + "\" height=\"" + std::to_string(H) +
         "\" viewBox=\"0 0 " + std::to_string(W) + " " + std::to_string(H) + "\">\n";
    o += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(W) + "\" height=\"" + std::to_string(H) + "\" fill=\"#ffffff\"/>\n";
    const char* impl_name = opt.implementation == Builtin::fast ? "fast path" : opt.implementation == Builtin::seed ? "seed's method (double)"
                          : opt.implementation == Builtin::exact ? "exact path" : "certified path";
    o += "<text id=\"title\" x=\"10\" y=\"26\" font-family=\"sans-serif\" font-size=\"16\">" +
         xml_escape(std::string("ulp error of the ") + impl_name + " over receiver positions S (light L fixed)") + "</text>\n";
    o += "<g id=\"cells\" shape-rendering=\"crispEdges\">\n";
    for (int j = 0; j < ny; ++j) {
        int i = 0;
        while (i < nx) {
            std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
            int run = 1;
            while (i + run < nx && colour[k + static_cast<std::size_t>(run)] == colour[k]) ++run;
            o += "<rect x=\"" + std::to_string(10 + i * cp) + "\" y=\"" + std::to_string(top + j * cp) + "\" width=\"" +
                 std::to_string(run * cp) + "\" height=\"" + std::to_string(cp) + "\" fill=\"" + colour[k] + "\"/>\n";
            i += run;
        }
    }
    o += "</g>\n";
    // Overlay: map coordinates -> pixels, in coordinates scaled by 2^-ks
    // (the largest magnitude involved in [1, 2)): no overflow anywhere.
    const DoubleQuery& b = opt.base;
    const double mo = std::max({max_abs(b.center), max_abs(b.l), max_abs(opt.origin), std::fabs(b.radius),
                                opt.half_width, opt.half_height});
    const int ks = mo > 0 ? std::ilogb(mo) : 0;
    const double hws = std::ldexp(opt.half_width, -ks), hhs = std::ldexp(opt.half_height, -ks);
    auto px = [&](double x, double y) {
        return std::pair<double, double>{10 + (x + hws) / (2 * hws) * mw, top + (hhs - y) / (2 * hhs) * mh};
    };
    const V3 origin_s = scaled(opt.origin, -ks);
    V3 pc = sub(scaled(b.center, -ks), origin_s);
    double cx = dot(pc, opt.u), cy = dot(pc, opt.v);
    V3 off = sub(pc, V3{cx * opt.u[0] + cy * opt.v[0], cx * opt.u[1] + cy * opt.v[1], cx * opt.u[2] + cy * opt.v[2]});
    const double rs = std::ldexp(b.radius, -ks);
    double dist2 = dot(off, off), r2 = rs * rs;
    o += "<g id=\"overlay\" fill=\"none\">\n";
    if (b.radius > 0 && dist2 < r2) {
        auto c = px(cx, cy);
        double rr = std::sqrt(r2 - dist2) / (2 * hws) * mw;
        o += "<circle id=\"sphere\" cx=\"" + num(c.first) + "\" cy=\"" + num(c.second) + "\" r=\"" + num(rr) +
             "\" stroke=\"#ffffff\" stroke-width=\"1.5\"/>\n";
    }
    V3 pl = sub(scaled(b.l, -ks), origin_s);
    double lx = dot(pl, opt.u), ly = dot(pl, opt.v);
    auto lp = px(lx, ly);
    o += "<circle id=\"light\" cx=\"" + num(lp.first) + "\" cy=\"" + num(lp.second) +
         "\" r=\"6\" fill=\"#ffd400\" stroke=\"#000000\" stroke-width=\"1.5\"/>\n";
    o += "<text x=\"" + num(lp.first + 9) + "\" y=\"" + num(lp.second - 8) +
         "\" font-family=\"sans-serif\" font-size=\"16\" font-weight=\"bold\" fill=\"#ffffff\" stroke=\"#000000\" "
         "stroke-width=\"3\" paint-order=\"stroke\">L</text>\n";
    o += "</g>\n";
    // Legend.
    const int lx0 = mw + 30;
    int y = top + 10;
    o += "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"12\">\n";
    o += "<text x=\"" + std::to_string(lx0) + "\" y=\"" + std::to_string(y) + "\" font-weight=\"bold\">ulp error of N (max over x, y, z)</text>\n";
    y += 10;
    for (int bkt = 0; bkt < ramp_buckets; ++bkt, y += 16) {
        o += "<rect x=\"" + std::to_string(lx0) + "\" y=\"" + std::to_string(y) + "\" width=\"22\" height=\"14\" fill=\"" +
             ramp_colour(bkt) + "\"/>";
        o += "<text x=\"" + std::to_string(lx0 + 28) + "\" y=\"" + std::to_string(y + 11) + "\">" +
             xml_escape(bucket_label(bkt)) + "</text>\n";
    }
    y += 8;
    const std::pair<const char*, const char*> keys[] = {{"#3b3b3b", "shadowed (answered correctly)"},
                                                        {"#e0e0e0", "S inside the sphere (invalid)"},
                                                        {"#ff00ff", "reflection reported, none exists"},
                                                        {"#00e5ff", "reflection exists, none reported"},
                                                        {"#ff8c00", "other misclassification"}};
    for (const auto& [c, label] : keys) {
        o += "<rect x=\"" + std::to_string(lx0) + "\" y=\"" + std::to_string(y) + "\" width=\"22\" height=\"14\" fill=\"" +
             c + "\" stroke=\"#999999\"/><text x=\"" + std::to_string(lx0 + 28) + "\" y=\"" + std::to_string(y + 11) + "\">" +
             label + "</text>\n";
        y += 16;
    }
    y += 10;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%llu cells: %llu reflect,", static_cast<unsigned long long>(sum.cells),
                  static_cast<unsigned long long>(sum.reflects));
    o += "<text x=\"" + std::to_string(lx0) + "\" y=\"" + std::to_string(y) + "\">" + buf + "</text>\n";
    std::snprintf(buf, sizeof buf, "%llu shadowed, %llu invalid (certified)", static_cast<unsigned long long>(sum.shadowed),
                  static_cast<unsigned long long>(sum.invalid));
    o += "<text x=\"" + std::to_string(lx0) + "\" y=\"" + std::to_string(y + 16) + "\">" + buf + "</text>\n";
    std::snprintf(buf, sizeof buf, "misclassified: %llu; max error: %s ulps",
                  static_cast<unsigned long long>(sum.misclassified),
                  sum.max_ulps == UINT64_MAX ? "non-finite" : std::to_string(sum.max_ulps).c_str());
    o += "<text id=\"summary\" x=\"" + std::to_string(lx0) + "\" y=\"" + std::to_string(y + 32) + "\">" + buf + "</text>\n";
    if (sum.unrepresentable || sum.failed) {
        std::snprintf(buf, sizeof buf, "%llu cells beyond the double range (white), %llu failed",
                      static_cast<unsigned long long>(sum.unrepresentable), static_cast<unsigned long long>(sum.failed));
        o += "<text id=\"unrepresentable\" x=\"" + std::to_string(lx0) + "\" y=\"" + std::to_string(y + 48) + "\">" + buf +
             "</text>\n";
    }
    o += "</g>\n</svg>\n";
    return o;
}

}  // namespace alhazen::datasets
