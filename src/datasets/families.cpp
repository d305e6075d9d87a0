// The family registry and the floating-point families (docs/datasets.md,
// "Families").  The exactly degenerate families are in family_exact.cpp.
//
// Floating-point families draw directions uniformly on the sphere and
// distances spread evenly over octaves (Rng::log_uniform); the resulting
// doubles are the exact inputs, whatever rounding produced them.  Margins are
// wide enough that rounding cannot change the intended validity:
//  - generic distances start at 1.01 R, far above the relative rounding
//    error (< 2^-50) of C + R d u;
//  - shadowed: L = dl u, S = -ds u + w with |w| <= 1/2 and w orthogonal to u
//    up to rounding, so [L,S] meets the plane u.X = 0 at t w (0 < t < 1),
//    inside the open ball by a margin of 1/2, and |S| >= ds >= 1.01.
// Determinism: see family_rng.hpp.
#include <algorithm>
#include <cmath>

#include "datasets/family_builders.hpp"

namespace alhazen::datasets {

namespace {

using detail::Rng;
using V3 = std::array<double, 3>;

struct FamilyEntry {
    Family family;
    const char* name;
    bool constructed;
    const char* description;
};

constexpr std::size_t entry_count = family_count + ellipsoid_family_count;

constexpr FamilyEntry entries[entry_count] = {
    {Family::generic_near, "generic_near", false, "random S, L at 1.01R..2R from the centre of the unit sphere"},
    {Family::generic_mid, "generic_mid", false, "random S, L at 2R..100R (unit sphere)"},
    {Family::generic_far, "generic_far", false, "random S, L at 100R..1e6R (unit sphere)"},
    {Family::generic_offcenter, "generic_offcenter", false,
     "random centre in [-1e3,1e3]^3, radius 2^-10..2^10, S, L at 1.01R..1e3R"},
    {Family::gnss_leo, "gnss_leo", false, "Earth radius (6371000 or 6378137 m), GPS-altitude light, LEO receivers (400-600 km)"},
    {Family::gnss_aircraft, "gnss_aircraft", false, "Earth radius, GPS-altitude light, aircraft receivers (1-12 km)"},
    {Family::gnss_surface, "gnss_surface", false, "Earth radius, GPS-altitude light, near-surface receivers (2-100 m)"},
    {Family::gnss_offcenter, "gnss_offcenter", false,
     "Earth-sized sphere centred up to 50 km from the origin, mixed receiver heights"},
    {Family::shadow_boundary, "shadow_boundary", true, "line LS exactly tangent to the sphere (G = 0), integer geometry"},
    {Family::shadow_boundary_near, "shadow_boundary_near", false, "shadow_boundary with S moved 1..8 ulps in one coordinate"},
    {Family::parallel, "parallel", true, "S-C = t(L-C) exactly, t > 0 (integer or dyadic), incl. S = L and S on the sphere"},
    {Family::parallel_near, "parallel_near", false, "parallel with S moved 1..8 ulps"},
    {Family::antiparallel, "antiparallel", true, "S-C = t(L-C) exactly, t < 0: always shadowed"},
    {Family::antiparallel_near, "antiparallel_near", false, "antiparallel with S moved 1..8 ulps"},
    {Family::on_sphere, "on_sphere", true, "S exactly on the sphere (Pythagorean quadruples), random integer L"},
    {Family::on_sphere_near, "on_sphere_near", false, "on_sphere with S moved 1..8 ulps (inside or outside)"},
    {Family::pole, "pole", true, "c = 2b^2 - b, b < 0 with the pole root as the solution (seed eq. (11) is 0/0)"},
    {Family::pole_near, "pole_near", false, "pole with S or L moved 1..8 ulps"},
    {Family::repeated_root, "repeated_root", true, "the solution is a double root: tangent at S on the sphere, or pole"},
    {Family::repeated_root_near, "repeated_root_near", false, "repeated_root with S or L moved 1..8 ulps"},
    {Family::extreme_large, "extreme_large", false, "generic geometry scaled to coordinates 1e150..1e300"},
    {Family::extreme_small, "extreme_small", false, "generic geometry scaled to coordinates 1e-300..1e-150"},
    {Family::extreme_ratio, "extreme_ratio", false, "|S-C|, |L-C| from 1e8R to 1e15R, random centre and radius"},
    {Family::extreme_offset, "extreme_offset", false, "|C| from 1e6R to 1e12R with S, L within 4R of the sphere"},
    {Family::shadowed, "shadowed", true, "segment [L,S] crosses the ball with margin R/2: must be shadowed"},
    {Family::invalid, "invalid", true, "light inside/on the sphere, receiver inside, R = 0 or R < 0"},
    {Family::wgs84_leo, "wgs84_leo", false, "WGS84, GPS-altitude light, LEO receivers 400-600 km above the ellipsoid"},
    {Family::wgs84_aircraft, "wgs84_aircraft", false, "WGS84, GPS-altitude light, aircraft receivers 1-12 km above the ellipsoid"},
    {Family::wgs84_surface, "wgs84_surface", false, "WGS84, GPS-altitude light, near-surface receivers 2-100 m above the ellipsoid"},
    {Family::wgs84_grazing, "wgs84_grazing", true,
     "WGS84, S and L above the tangent plane at a surface point, elevation 0.006-1.7 deg: reflects by construction"},
    {Family::ellipsoid_tangent, "ellipsoid_tangent", true,
     "integer ellipsoid, line LS exactly tangent (integer geometry): grazing with N known, or tangent outside [L,S]"},
    {Family::ellipsoid_offcenter, "ellipsoid_offcenter", false,
     "triaxial ellipsoid (semi-axes 2^-10..2^10) centred 1e6..1e12 semi-axes away, S, L within 4 semi-axes"},
};

const FamilyEntry& entry(Family f) { return entries[static_cast<std::size_t>(f)]; }

V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 scale(double k, const V3& a) { return {k * a[0], k * a[1], k * a[2]}; }

// S, L at distances in [lo, hi] (times R) from C in random directions.
Case generic(Rng& rng, double lo, double hi, const V3& c, double r, const char* name) {
    Case out;
    out.query.center = c;
    out.query.radius = r;
    out.query.s = add(c, scale(r * rng.log_uniform(lo, hi), rng.unit_vector()));
    out.query.l = add(c, scale(r * rng.log_uniform(lo, hi), rng.unit_vector()));
    out.construction = name;
    return out;
}

// GNSS geometry: light at GPS altitude; receiver at height [hlo, hhi] in a
// direction spread around the light's (u + lambda v, lambda in [0, 2.5]).
Case gnss(Rng& rng, double hlo, double hhi, const V3& c, double r, const char* name) {
    V3 u = rng.unit_vector();
    double lambda = rng.uniform(0.0, 2.5);
    V3 w = add(u, scale(lambda, rng.unit_vector()));
    double nw = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (!(nw > 0.25)) w = u, nw = 1.0;
    Case out;
    out.query.center = c;
    out.query.radius = r;
    out.query.l = add(c, scale(r + 20200000.0 + rng.uniform(-50000.0, 50000.0), u));
    out.query.s = add(c, scale((r + rng.log_uniform(hlo, hhi)) / nw, w));
    out.construction = name;
    return out;
}

double earth_radius(Rng& rng) { return rng.coin() ? 6371000.0 : 6378137.0; }

Case scaled_generic(Rng& rng, int elo, int ehi, const char* name) {
    Case c = generic(rng, 1.01, 1e3, scale(rng.uniform(-10, 10), rng.unit_vector()), 1.0, name);
    int e = static_cast<int>(rng.integer(elo, ehi));
    for (int i = 0; i < 3; ++i) {
        c.query.s[i] = std::ldexp(c.query.s[i], e);
        c.query.l[i] = std::ldexp(c.query.l[i], e);
        c.query.center[i] = std::ldexp(c.query.center[i], e);
    }
    c.query.radius = std::ldexp(1.0, e);
    return c;
}

Case shadowed_case(Rng& rng) {
    V3 u = rng.unit_vector(), v = rng.unit_vector();
    double vu = v[0] * u[0] + v[1] * u[1] + v[2] * u[2];
    V3 w = scale(rng.uniform(0.0, 0.5), add(v, scale(-vu, u)));  // |w| <= 1/2, w.u ~ 0
    V3 c{0, 0, 0};
    double r = 1.0;
    if (rng.coin()) c = scale(rng.uniform(-1000, 1000), rng.unit_vector()), r = rng.log_uniform(0x1p-10, 0x1p10);
    V3 l0 = scale(rng.log_uniform(1.01, 1e3), u);
    V3 s0 = add(scale(-rng.log_uniform(1.01, 1e3), u), w);
    Case out;
    out.query.center = c;
    out.query.radius = r;
    out.query.s = add(c, scale(r, s0));
    out.query.l = add(c, scale(r, l0));
    // Not asserted: antiparallel (w may vanish); every other flag is absent.
    out.intent = detail::make_intent(Status::shadowed,
                                     detail::all_flag_bits & static_cast<std::uint16_t>(~static_cast<std::uint16_t>(Flag::antiparallel)),
                                     {});
    out.construction = "through_ball";
    return out;
}

Case build(Family f, Rng& rng) {
    using namespace detail;
    const V3 origin{0, 0, 0};
    switch (f) {
        case Family::generic_near: return generic(rng, 1.01, 2.0, origin, 1.0, "uniform_directions");
        case Family::generic_mid: return generic(rng, 2.0, 100.0, origin, 1.0, "uniform_directions");
        case Family::generic_far: return generic(rng, 100.0, 1e6, origin, 1.0, "uniform_directions");
        case Family::generic_offcenter: {
            V3 c{rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)};
            return generic(rng, 1.01, 1e3, c, rng.log_uniform(0x1p-10, 0x1p10), "random_sphere");
        }
        case Family::gnss_leo: return gnss(rng, 4e5, 6e5, origin, earth_radius(rng), "leo");
        case Family::gnss_aircraft: return gnss(rng, 1e3, 1.2e4, origin, earth_radius(rng), "aircraft");
        case Family::gnss_surface: return gnss(rng, 2.0, 100.0, origin, earth_radius(rng), "surface");
        case Family::gnss_offcenter: {
            V3 c{rng.uniform(-5e4, 5e4), rng.uniform(-5e4, 5e4), rng.uniform(-5e4, 5e4)};
            static constexpr double hlo[3] = {2.0, 1e3, 4e5}, hhi[3] = {100.0, 1.2e4, 6e5};
            auto k = static_cast<std::size_t>(rng.integer(0, 2));
            return gnss(rng, hlo[k], hhi[k], c, rng.uniform(6.35e6, 6.40e6), "offset_centre");
        }
        case Family::shadow_boundary: return build_shadow_boundary(rng);
        case Family::parallel: return build_parallel(rng, false);
        case Family::antiparallel: return build_parallel(rng, true);
        case Family::on_sphere: return build_on_sphere(rng);
        case Family::pole: return build_pole(rng);
        case Family::repeated_root: return build_repeated_root(rng);
        case Family::shadow_boundary_near: {
            Case c = build_shadow_boundary(rng);
            nudge_case(c, rng, false);
            return c;
        }
        case Family::parallel_near:
        case Family::antiparallel_near: {
            Case c = build_parallel(rng, f == Family::antiparallel_near);
            nudge_case(c, rng, false);
            return c;
        }
        case Family::on_sphere_near: {
            Case c = build_on_sphere(rng);
            nudge_case(c, rng, false);
            return c;
        }
        case Family::pole_near:
        case Family::repeated_root_near: {
            Case c = f == Family::pole_near ? build_pole(rng) : build_repeated_root(rng);
            nudge_case(c, rng, rng.coin());
            return c;
        }
        case Family::extreme_large: return scaled_generic(rng, 498, 990, "scaled_up");
        case Family::extreme_small: return scaled_generic(rng, -997, -498, "scaled_down");
        case Family::extreme_ratio: {
            V3 c{rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)};
            return generic(rng, 1e8, 1e15, c, rng.log_uniform(0x1p-20, 0x1p20), "far_from_small_sphere");
        }
        case Family::extreme_offset: {
            double r = rng.log_uniform(0x1p-10, 0x1p10);
            V3 c = scale(r * rng.log_uniform(1e6, 1e12), rng.unit_vector());
            return generic(rng, 1.01, 4.0, c, r, "distant_centre");
        }
        case Family::shadowed: return shadowed_case(rng);
        case Family::invalid: return build_invalid(rng);
        case Family::wgs84_leo:
        case Family::wgs84_aircraft:
        case Family::wgs84_surface:
        case Family::wgs84_grazing:
        case Family::ellipsoid_tangent:
        case Family::ellipsoid_offcenter: return build_ellipsoid_case(f, rng);
    }
    return generic(rng, 1.01, 2.0, origin, 1.0, "uniform_directions");
}

}  // namespace

const std::vector<Family>& all_families() {
    static const std::vector<Family> all = [] {
        std::vector<Family> v;
        for (std::size_t i = 0; i < family_count; ++i) v.push_back(entries[i].family);
        return v;
    }();
    return all;
}

const std::vector<Family>& ellipsoid_families() {
    static const std::vector<Family> all = [] {
        std::vector<Family> v;
        for (std::size_t i = family_count; i < entry_count; ++i) v.push_back(entries[i].family);
        return v;
    }();
    return all;
}

bool is_ellipsoid_family(Family f) noexcept { return static_cast<std::size_t>(f) >= family_count; }

const char* family_name(Family f) noexcept { return entry(f).name; }
const char* family_description(Family f) noexcept { return entry(f).description; }
bool family_is_constructed(Family f) noexcept { return entry(f).constructed; }

bool parse_family(std::string_view name, Family& out) noexcept {
    for (const auto& e : entries)
        if (name == e.name) {
            out = e.family;
            return true;
        }
    return false;
}

bool parse_family_list(std::string_view list, std::vector<Family>& out, std::string& error) {
    std::vector<bool> chosen(entry_count, false);
    bool any = false;
    while (true) {
        std::size_t comma = list.find(',');
        std::string_view item = list.substr(0, comma);
        while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
        while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
        if (!item.empty()) {
            Family f;
            bool group = false;
            for (const auto& e : entries) {
                std::string_view n = e.name;
                const bool sphere = !is_ellipsoid_family(e.family);
                // "all", "exact" and "near" are the sphere families' groups (as before the
                // ellipsoid families existed); "ellipsoid" and "wgs84" the others'.
                bool hit = (item == "all" && sphere) || (item == "exact" && e.constructed && sphere) ||
                           (item == "ellipsoid" && !sphere) ||
                           (item == "near" && n.size() > 5 && n.substr(n.size() - 5) == "_near") ||
                           ((item == "generic" || item == "gnss" || item == "extreme" || item == "wgs84") &&
                            n.substr(0, item.size() + 1) == std::string(item) + "_");
                if (hit) chosen[static_cast<std::size_t>(e.family)] = group = true;
            }
            if (!group) {
                if (!parse_family(item, f)) {
                    error = "unknown family '" + std::string(item) + "' (see 'alhazen generate --list-families')";
                    return false;
                }
                chosen[static_cast<std::size_t>(f)] = true;
            }
            any = true;
        }
        if (comma == std::string_view::npos) break;
        list.remove_prefix(comma + 1);
    }
    if (!any) {
        error = "empty family list";
        return false;
    }
    out.clear();
    for (std::size_t i = 0; i < entry_count; ++i)
        if (chosen[i]) out.push_back(entries[i].family);
    return true;
}

Case make_case_with_intent(Family f, std::uint64_t seed, std::uint64_t index) {
    Rng rng(seed, family_name(f), index);
    return build(f, rng);
}

DoubleQuery make_case(Family f, std::uint64_t seed, std::uint64_t index) {
    return make_case_with_intent(f, seed, index).query;
}

EllipsoidQuery to_ellipsoid_query(const DoubleQuery& q, const Point& axes) {
    EllipsoidQuery e;
    for (int i = 0; i < 3; ++i) {
        e.s[i] = Number(q.s[i]);
        e.l[i] = Number(q.l[i]);
        e.center[i] = Number(q.center[i]);
    }
    e.axes = axes;
    return e;
}

bool is_unit_sphere(const DoubleQuery& q) noexcept {
    return q.center[0] == 0.0 && q.center[1] == 0.0 && q.center[2] == 0.0 && q.radius == 1.0;
}

}  // namespace alhazen::datasets
