// The exactly degenerate families, built from integer geometry
// (docs/datasets.md, "Exact constructions"; the classification facts used
// are those of docs/derivation.md, restated in reduced coordinates
// a = |S-C|^2/R^2, b = (S-C).(L-C)/R^2, c = |L-C|^2/R^2).
//
// Every case is an integer configuration (all |coordinates| < 2^40) scaled by
// 2^e, so it is exact in binary64, and its degeneracy holds exactly:
//  - shadow boundary: T = M e1 on the sphere of radius n = |q|^2, d an
//    integer combination of M e2, M e3 (so T.d = 0), L = T + k d and
//    S = T - m d (k, m > 0): in reduced terms a = 1 + m^2 δ, b = 1 - m k δ,
//    c = 1 + k^2 δ with δ = |d|^2/n^2, so G = (a-1)(c-1) - (b-1)^2 = 0,
//    b < a, b < c: grazing, N = T.  S = T + m d with m != k, m > 0 keeps G = 0
//    but puts T outside [L,S] (b > a or b > c): reflects, not grazing.
//  - parallel / antiparallel: S-C = t (L-C) with t a nonzero integer or 2^-j;
//    R an integer with R^2 < min(|S-C|^2, |L-C|^2), or S on the sphere.
//  - on the sphere: S-C = k M e1, R = k n; the status follows from the exact
//    integer comparison of B = (S-C).(L-C) with R^2 (b > 1 lit, b = 1
//    grazing with a double root y = 0, b < 1 shadowed).
//  - pole: integer S, L on the unit sphere's scale with c = 2b^2 - b, b < 0;
//    with beta = -b the pole root y0 = 1/(2 beta) is the solution iff
//    a (2 beta - 1) >= 3 beta (x = (beta + sqrt E)/(2 a beta),
//    E = beta^2 + a beta (2 beta - 1); N.S >= 1 <=> x >= 3/(2a) and
//    N.L >= 1 <=> x <= 1 - 1/(2 beta), both equivalent to that inequality);
//    the table keeps the strict inequality, so N.S > 1 and N.L > 1 (not
//    grazing).  Rotated by M(q), which preserves a, b, c.
//  - repeated root: the tangent-at-S case (a = b = 1: y = 0 is a double root)
//    and the pole cases.
//  - invalid: integer points strictly inside / exactly on / outside, R > 0,
//    R = 0 or R < 0 (the validity flags are then the comparisons of
//    |S-C|^2, |L-C|^2 with R^2 as written, docs/classification.md).
#include <cmath>
#include <vector>

#include "datasets/family_builders.hpp"

namespace alhazen::datasets::detail {

namespace {

// An integer configuration scaled by 2^e.
struct IntConfig {
    IVec s{}, l{}, c{};  // absolute coordinates (centre included)
    std::int64_t r = 1;
    int e = 0;
};

Case finish(const IntConfig& g, Intent intent, const char* construction) {
    Case out;
    out.query.s = to_double_scaled(g.s, g.e);
    out.query.l = to_double_scaled(g.l, g.e);
    out.query.center = to_double_scaled(g.c, g.e);
    out.query.radius = std::ldexp(static_cast<double>(g.r), g.e);
    out.intent = intent;
    out.construction = construction;
    return out;
}

IVec random_ivec(Rng& rng, std::int64_t m) { return {rng.integer(-m, m), rng.integer(-m, m), rng.integer(-m, m)}; }

IVec random_centre(Rng& rng) { return rng.coin() ? IVec{0, 0, 0} : random_ivec(rng, 1000); }

int random_exponent(Rng& rng) { return static_cast<int>(rng.integer(-30, 30)); }

// Largest integer r >= 0 with r^2 < v (v > 0).
std::int64_t isqrt_below(i128 v) {
    auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(v)));
    while (static_cast<i128>(r) * r >= v) --r;
    while (static_cast<i128>(r + 1) * (r + 1) < v) ++r;
    return r;
}

}  // namespace

Frame random_frame(Rng& rng) {
    Frame f;
    f.unit = rng.integer(0, 3) == 0;
    IRot m = f.unit ? random_signed_permutation(rng) : random_rotation(rng, 3);
    std::int64_t alpha = 0, beta = 0;
    while (alpha == 0 && beta == 0) {
        alpha = rng.integer(-3, 3);
        beta = rng.integer(-3, 3);
    }
    f.t = m.col[0];
    f.d = iadd(iscale(alpha, m.col[1]), iscale(beta, m.col[2]));
    f.n = m.n;
    return f;
}

namespace {

// Places a configuration relative to a centre and picks the scale; unit
// configurations stay on the unit sphere at the origin (e = 0, C = 0).
IntConfig place(Rng& rng, const IVec& s_rel, const IVec& l_rel, std::int64_t r, bool unit) {
    IntConfig g;
    g.c = unit ? IVec{0, 0, 0} : random_centre(rng);
    g.s = iadd(g.c, s_rel);
    g.l = iadd(g.c, l_rel);
    g.r = r;
    g.e = unit ? 0 : random_exponent(rng);
    return g;
}

struct PoleEntry {
    IVec s, l;
};

// Deterministic bounded search for integer pole configurations on the unit
// sphere: |L|^2 = 2 beta^2 + beta, S.L = -beta, a (2 beta - 1) > 3 beta,
// S not parallel to L.  Lexicographic order, so the table is the same on
// every run.
const std::vector<PoleEntry>& pole_table() {
    static const std::vector<PoleEntry> table = [] {
        std::vector<PoleEntry> t;
        for (std::int64_t beta = 1; beta <= 4; ++beta) {
            const std::int64_t c = 2 * beta * beta + beta;
            for (std::int64_t lx = -6; lx <= 6; ++lx)
                for (std::int64_t ly = -6; ly <= 6; ++ly)
                    for (std::int64_t lz = -6; lz <= 6; ++lz) {
                        IVec l{lx, ly, lz};
                        if (idot(l, l) != c) continue;
                        for (std::int64_t sx = -4; sx <= 4; ++sx)
                            for (std::int64_t sy = -4; sy <= 4; ++sy)
                                for (std::int64_t sz = -4; sz <= 4; ++sz) {
                                    IVec s{sx, sy, sz};
                                    if (idot(s, l) != -beta) continue;
                                    if (idot(s, s) * (2 * beta - 1) <= 3 * beta) continue;
                                    if (icross_zero(s, l)) continue;
                                    t.push_back({s, l});
                                }
                    }
        }
        return t;
    }();
    return table;
}

}  // namespace

void nudge_case(Case& c, Rng& rng, bool light) {
    auto& p = light ? c.query.l : c.query.s;
    int j = static_cast<int>(rng.integer(0, 2));
    for (int tries = 0; tries < 3 && p[j] == 0.0; ++tries) j = (j + 1) % 3;
    int k = static_cast<int>(rng.integer(1, 8));
    nudge(p, j, rng.coin() ? k : -k);
    c.intent = Intent{};
}

Case build_shadow_boundary(Rng& rng) {
    Frame f = random_frame(rng);
    std::int64_t k = rng.integer(1, 1000);
    std::int64_t kind = rng.integer(0, 3);
    const std::uint16_t mask = all_flag_bits & static_cast<std::uint16_t>(~root_flag_bits);
    if (kind <= 1) {  // T strictly inside [L, S]: grazing
        std::int64_t m = rng.integer(1, 1000);
        IntConfig g = place(rng, isub(f.t, iscale(m, f.d)), iadd(f.t, iscale(k, f.d)), f.n, f.unit);
        return finish(g, make_intent(Status::reflects, mask, {Flag::grazing}), "tangent_crossing");
    }
    if (k < 2) k = 2;
    // S on the tangent line on L's side of T: between T and L, or beyond L.
    std::int64_t m = kind == 2 ? rng.integer(1, k - 1) : rng.integer(k + 1, k + 1000);
    IntConfig g = place(rng, iadd(f.t, iscale(m, f.d)), iadd(f.t, iscale(k, f.d)), f.n, f.unit);
    return finish(g, make_intent(Status::reflects, mask, {}), kind == 2 ? "tangent_between" : "tangent_beyond");
}

Case build_parallel(Rng& rng, bool anti) {
    const std::int64_t kind = rng.integer(0, 3);
    const bool unit = kind != 3 && rng.integer(0, 3) == 0;
    if (kind == 3) {  // S on the sphere, L on the same (or opposite) ray
        IRot m = random_rotation(rng, 4);
        std::int64_t t = rng.integer(2, 64) * (anti ? -1 : 1);
        IntConfig g = place(rng, m.col[0], iscale(t, m.col[0]), m.n, false);
        Intent in = anti ? make_intent(Status::shadowed, all_flag_bits, {Flag::receiver_on_sphere, Flag::antiparallel})
                         : make_intent(Status::reflects, all_flag_bits, {Flag::receiver_on_sphere, Flag::parallel});
        return finish(g, in, "ray_from_sphere");
    }
    for (;;) {
        IVec d = random_ivec(rng, 1000);
        IVec s_rel, l_rel;
        const char* name;
        if (kind == 0) {  // t integer
            std::int64_t t = rng.integer(2, 64) * (anti ? -1 : 1);
            s_rel = iscale(t, d), l_rel = d, name = "integer_ratio";
        } else if (kind == 1) {  // t = +-2^-j: L-C = 2^j D, S-C = +-D
            std::int64_t j = rng.integer(1, 10);
            s_rel = anti ? iscale(-1, d) : d, l_rel = iscale(std::int64_t{1} << j, d), name = "dyadic_ratio";
        } else {  // t = 1 (S = L), or t = -1
            s_rel = anti ? iscale(-1, d) : d, l_rel = d, name = anti ? "opposite" : "at_light";
        }
        i128 lim = std::min(idot(s_rel, s_rel), idot(l_rel, l_rel));
        std::int64_t rmax = lim > 0 ? isqrt_below(lim) : 0;
        if (rmax < 1) continue;
        std::int64_t r = unit ? 1 : rng.integer(1, rmax);
        IntConfig g = place(rng, s_rel, l_rel, r, unit);
        Intent in = anti ? make_intent(Status::shadowed, all_flag_bits, {Flag::antiparallel})
                  : kind == 2 ? make_intent(Status::reflects, all_flag_bits, {Flag::parallel, Flag::receiver_at_light})
                              : make_intent(Status::reflects, all_flag_bits, {Flag::parallel});
        return finish(g, in, name);
    }
}

Case build_on_sphere(Rng& rng) {
    const bool unit = rng.integer(0, 3) == 0;
    IRot m = unit ? random_signed_permutation(rng) : random_rotation(rng, 4);
    std::int64_t k = unit ? 1 : rng.integer(1, 2000);
    IVec s_rel = iscale(k, m.col[0]);
    std::int64_t r = k * m.n;
    const i128 r2 = static_cast<i128>(r) * r;
    IVec l_rel;
    do l_rel = random_ivec(rng, 4 * r);
    while (idot(l_rel, l_rel) <= r2);
    const i128 b = idot(s_rel, l_rel);
    const bool line = icross_zero(s_rel, l_rel);
    Intent in;
    if (b > r2)
        in = line ? make_intent(Status::reflects, all_flag_bits, {Flag::receiver_on_sphere, Flag::parallel})
                  : make_intent(Status::reflects, all_flag_bits, {Flag::receiver_on_sphere});
    else if (b == r2)
        in = make_intent(Status::reflects, all_flag_bits, {Flag::receiver_on_sphere, Flag::grazing, Flag::multiple_root});
    else
        in = line && b < 0 ? make_intent(Status::shadowed, all_flag_bits, {Flag::receiver_on_sphere, Flag::antiparallel})
                           : make_intent(Status::shadowed, all_flag_bits, {Flag::receiver_on_sphere});
    return finish(place(rng, s_rel, l_rel, r, unit), in, "pythagorean");
}

Case build_pole(Rng& rng) {
    const auto& table = pole_table();
    const PoleEntry& p = table[static_cast<std::size_t>(rng.integer(0, static_cast<std::int64_t>(table.size()) - 1))];
    const bool unit = rng.integer(0, 3) == 0;
    IRot m = unit ? random_signed_permutation(rng) : random_rotation(rng, 3);
    IntConfig g = place(rng, m.apply(p.s), m.apply(p.l), m.n, unit);
    return finish(g, make_intent(Status::reflects, all_flag_bits, {Flag::pole, Flag::multiple_root}), "pole_table");
}

Case build_repeated_root(Rng& rng) {
    if (rng.coin()) return build_pole(rng);
    Frame f = random_frame(rng);
    std::int64_t k = rng.integer(1, 1000);
    IntConfig g = place(rng, f.t, iadd(f.t, iscale(k, f.d)), f.n, f.unit);
    return finish(g,
                  make_intent(Status::reflects, all_flag_bits,
                              {Flag::receiver_on_sphere, Flag::grazing, Flag::multiple_root}),
                  "tangent_at_receiver");
}

Case build_invalid(Rng& rng) {
    const std::uint16_t mask = static_cast<std::uint16_t>(Flag::light_not_outside) |
                               static_cast<std::uint16_t>(Flag::receiver_inside) |
                               static_cast<std::uint16_t>(Flag::bad_radius);
    const std::int64_t kind = rng.integer(0, 5);
    std::int64_t r = rng.integer(2, 1000);
    const i128 r2 = static_cast<i128>(r) * r;
    auto inside = [&] {
        IVec v;
        do v = random_ivec(rng, r);
        while (idot(v, v) >= r2);
        return v;
    };
    auto outside = [&] {
        IVec v;
        do v = random_ivec(rng, 4 * r);
        while (idot(v, v) <= r2);
        return v;
    };
    IVec s_rel = outside(), l_rel = outside();
    std::int64_t radius = r;
    const char* name = "";
    if (kind == 0) l_rel = inside(), name = "light_inside";
    if (kind == 1) {  // light exactly on the sphere: |M e1| = n, radius n
        IRot m = random_rotation(rng, 4);
        l_rel = m.col[0], radius = m.n, name = "light_on_sphere";
        while (idot(s_rel, s_rel) <= static_cast<i128>(radius) * radius) s_rel = iscale(2, s_rel);
    }
    if (kind == 2) s_rel = inside(), name = "receiver_inside";
    if (kind == 3) s_rel = inside(), l_rel = inside(), name = "both_inside";
    if (kind == 4) radius = 0, name = "zero_radius";
    if (kind == 5) radius = -r, name = "negative_radius";
    const i128 rr = static_cast<i128>(radius) * radius;
    Intent in;
    in.known = true;
    in.status = Status::invalid;
    in.flag_mask = mask;
    if (idot(l_rel, l_rel) <= rr) in.flags.set(Flag::light_not_outside);
    if (idot(s_rel, s_rel) < rr) in.flags.set(Flag::receiver_inside);
    if (radius <= 0) in.flags.set(Flag::bad_radius);
    return finish(place(rng, s_rel, l_rel, radius, false), in, name);
}

}  // namespace alhazen::datasets::detail
