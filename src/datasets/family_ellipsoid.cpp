// The ellipsoid families (docs/datasets.md, "Ellipsoid families"; the classification facts are
// docs/ellipsoid.md §2).  As in families.cpp only correctly rounded operations are used
// (+ - * / sqrt ldexp), so the records are the same on every conforming machine, and the doubles
// produced are the exact inputs whatever rounding produced them.
//
// Surface points (wgs84_*, ellipsoid_offcenter): for a unit direction u, P(u) = u / sqrt(q(u)),
// q(u) = sum_i u_i^2 / A_i^2 (A_i the nearest doubles of the semi-axes), lies on E up to a
// relative rounding error below 2^-49 (< 2e-8 m on WGS84), and the outward normal there is
// n(P) = normalize(P_i / A_i^2).  A point at height h is P + h n.  With h >= 2 m (and the
// datum's b replaced by its nearest double, 4e-10 m away) S and L are outside E by far more than
// the construction's error.  Statuses of these families are the certified solver's.
//
// wgs84_grazing (reflects by construction): P, n as above, t a unit tangent (t.n = 0 up to
// rounding), e in [1e-4, 3e-2] (the tangent of the elevation), L = P + D_L (t + e n),
// S = P + D_S (-t + e n), D_L in [2.55e7, 2.6e7] m (GPS altitude), D_S in [1e6, 2.5e6] m (LEO).
// E lies in the half-space {X : n*.(X - P*) <= 0} of its tangent plane at any surface point P*
// (E is convex), and n.(S - P) = D_S e >= 100 m, n.(L - P) = D_L e >= 2550 m, while replacing the
// computed P, n by the exact surface point and normal near them, and rounding S and L, changes
// these by less than 1e-6 m (|X - P| < 2.7e7 m times a direction error below 2^-48, plus the
// position errors).  So the closed segment [L, S] lies strictly outside E: S and L are valid, the
// segment misses int E (not shadowed, Corollary E1) and does not touch E (not grazing,
// Corollary E2, nor S on E): status reflects (Theorem E1).
//
// ellipsoid_tangent (grazing by construction): the sphere's integer tangent frame
// (family_exact.cpp, random_frame): T on the sphere of radius n, d with T.d = 0; L_Y = T + k d,
// S_Y = T - m d (k, m > 0).  The map Y -> C + diag(alpha) Y (alpha_i positive integers, not all
// equal) takes the ball of radius n onto the ellipsoid of semi-axes alpha_i n and segments onto
// segments, preserving "meets the interior" and "touches the boundary at one point" (the map T
// of docs/ellipsoid.md §2, up to the factor n).  So [L, S] touches E at exactly one point,
// tangentially: grazing, N = C + alpha T = (m L + k S) / (k + m), a rational point (the tests
// compute it from the record).  With S_Y = T + m d (m != k) the tangency point is outside [L, S]
// (b > a or b > c in §2's notation, G = 0): reflects, not grazing.  S - C = t (L - C) is
// impossible (T and d are independent, k, m > 0), S is outside (|S_Y| > n), and no root flag is
// set (not a sphere, docs/ellipsoid.md §5): every flag is known.  Everything is scaled by 2^e,
// e in [-30, 30], and offset by an integer centre (or the origin): |coordinates| < 2^20 before
// scaling, so every number is exact in binary64.
//
// ellipsoid_offcenter: semi-axes R (1 + w_i), w_i in [-1/4, 1/4], R in 2^-10..2^10; centre at
// 1e6..1e12 R from the origin; S, L = C + rho P(u), rho in [1.01, 4] (the rounding of the sum,
// < 2^-52 |C| <= 2.3e-4 R, stays below the margin 0.01 R: both outside).
#include <cmath>

#include "alhazen/ellipsoid.hpp"
#include "datasets/family_builders.hpp"

namespace alhazen::datasets::detail {

namespace {

using V3 = std::array<double, 3>;

V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 scale(double k, const V3& a) { return {k * a[0], k * a[1], k * a[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 normalize(const V3& a) { return scale(1.0 / std::sqrt(dot(a, a)), a); }

const Point& wgs84_axes() {
    static const Point axes = [] {
        Point p;
        ellipsoid_datum("wgs84", p);
        return p;
    }();
    return axes;
}

V3 nearest(const Point& axes) { return {axes[0].as_double(), axes[1].as_double(), axes[2].as_double()}; }

// P(u) on E (relative to the centre) and the outward unit normal there.
V3 surface_point(const V3& u, const V3& ax) {
    double q = 0;
    for (int i = 0; i < 3; ++i) q += u[i] * u[i] / (ax[i] * ax[i]);
    return scale(1.0 / std::sqrt(q), u);
}
V3 surface_normal(const V3& p, const V3& ax) {
    return normalize({p[0] / (ax[0] * ax[0]), p[1] / (ax[1] * ax[1]), p[2] / (ax[2] * ax[2])});
}
V3 above(const V3& u, double h, const V3& ax) {
    const V3 p = surface_point(u, ax);
    return add(p, scale(h, surface_normal(p, ax)));
}

Case wgs84_case(const char* name) {
    Case out;
    out.ellipsoid = true;
    out.axes = wgs84_axes();
    out.query.radius = 0;  // unused for an ellipsoid
    out.construction = name;
    return out;
}

// GNSS geometry on WGS84: the transmitter 20,150-20,250 km above E, the receiver at height
// [hlo, hhi] in a direction spread around the transmitter's (as families.cpp's gnss()).
Case wgs84_gnss(Rng& rng, double hlo, double hhi, const char* name) {
    Case out = wgs84_case(name);
    const V3 ax = nearest(out.axes);
    const V3 u = rng.unit_vector();
    V3 w = add(u, scale(rng.uniform(0.0, 2.5), rng.unit_vector()));
    const double nw = std::sqrt(dot(w, w));
    w = nw > 0.25 ? scale(1.0 / nw, w) : u;
    out.query.l = above(u, 20200000.0 + rng.uniform(-50000.0, 50000.0), ax);
    out.query.s = above(w, rng.log_uniform(hlo, hhi), ax);
    return out;
}

Case wgs84_grazing(Rng& rng) {
    Case out = wgs84_case("above_tangent_plane");
    const V3 ax = nearest(out.axes);
    const V3 p = surface_point(rng.unit_vector(), ax);
    const V3 n = surface_normal(p, ax);
    V3 t{};
    do {
        const V3 v = rng.unit_vector();
        t = add(v, scale(-dot(v, n), n));
    } while (!(dot(t, t) > 0.25));
    t = normalize(t);
    const double e = rng.log_uniform(1e-4, 3e-2);
    out.query.l = add(p, scale(rng.uniform(2.55e7, 2.6e7), add(t, scale(e, n))));
    out.query.s = add(p, scale(rng.uniform(1e6, 2.5e6), add(scale(-1.0, t), scale(e, n))));
    constexpr auto bit = [](Flag f) { return static_cast<std::uint16_t>(f); };
    const std::uint16_t mask = bit(Flag::grazing) | bit(Flag::receiver_on_sphere) | bit(Flag::receiver_inside) |
                               bit(Flag::light_not_outside) | bit(Flag::bad_radius) | bit(Flag::antiparallel) |
                               bit(Flag::receiver_at_light) | root_flag_bits;
    out.intent = make_intent(Status::reflects, mask, {});
    return out;
}

Case ellipsoid_tangent(Rng& rng) {
    const Frame f = random_frame(rng);
    IVec alpha{};
    do {
        alpha = {rng.integer(1, 7), rng.integer(1, 7), rng.integer(1, 7)};
    } while (alpha[0] == alpha[1] && alpha[1] == alpha[2]);
    const std::int64_t k = rng.integer(1, 64);
    std::int64_t m = rng.integer(1, 64);
    const bool grazing = rng.integer(0, 3) != 0;  // three quarters grazing
    if (!grazing && m == k) ++m;
    const IVec l_y = iadd(f.t, iscale(k, f.d));
    const IVec s_y = grazing ? isub(f.t, iscale(m, f.d)) : iadd(f.t, iscale(m, f.d));
    const IVec c = rng.coin() ? IVec{0, 0, 0} : IVec{rng.integer(-1000, 1000), rng.integer(-1000, 1000), rng.integer(-1000, 1000)};
    const int e = static_cast<int>(rng.integer(-30, 30));
    IVec s{}, l{};
    for (int i = 0; i < 3; ++i) {
        s[i] = c[i] + alpha[i] * s_y[i];
        l[i] = c[i] + alpha[i] * l_y[i];
    }
    Case out;
    out.ellipsoid = true;
    out.query.s = to_double_scaled(s, e);
    out.query.l = to_double_scaled(l, e);
    out.query.center = to_double_scaled(c, e);
    out.query.radius = 0;
    for (int i = 0; i < 3; ++i) out.axes[i] = Number(std::ldexp(static_cast<double>(alpha[i] * f.n), e));
    out.intent = make_intent(Status::reflects, all_flag_bits, grazing ? std::initializer_list<Flag>{Flag::grazing}
                                                                      : std::initializer_list<Flag>{});
    out.construction = grazing ? "tangent_between" : "tangent_outside";
    return out;
}

Case ellipsoid_offcenter(Rng& rng) {
    const double r = rng.log_uniform(0x1p-10, 0x1p10);
    const V3 ax{r * (1 + rng.uniform(-0.25, 0.25)), r * (1 + rng.uniform(-0.25, 0.25)), r * (1 + rng.uniform(-0.25, 0.25))};
    Case out;
    out.ellipsoid = true;
    out.query.center = scale(r * rng.log_uniform(1e6, 1e12), rng.unit_vector());
    out.query.radius = 0;
    for (int i = 0; i < 3; ++i) out.axes[i] = Number(ax[i]);
    out.query.s = add(out.query.center, scale(rng.log_uniform(1.01, 4.0), surface_point(rng.unit_vector(), ax)));
    out.query.l = add(out.query.center, scale(rng.log_uniform(1.01, 4.0), surface_point(rng.unit_vector(), ax)));
    out.construction = "distant_centre";
    return out;
}

}  // namespace

Case build_ellipsoid_case(Family f, Rng& rng) {
    switch (f) {
        case Family::wgs84_leo: return wgs84_gnss(rng, 4e5, 6e5, "leo");
        case Family::wgs84_aircraft: return wgs84_gnss(rng, 1e3, 1.2e4, "aircraft");
        case Family::wgs84_surface: return wgs84_gnss(rng, 2.0, 100.0, "surface");
        case Family::wgs84_grazing: return wgs84_grazing(rng);
        case Family::ellipsoid_tangent: return ellipsoid_tangent(rng);
        default: return ellipsoid_offcenter(rng);
    }
}

}  // namespace alhazen::datasets::detail
