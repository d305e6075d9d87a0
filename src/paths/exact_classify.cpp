// alhazen paths — exact classification by floating-point expansions (see
// exact_classify.hpp for the predicates and the flag rules, expansion.hpp for
// exactness, docs/paths.md "Exact signs in floating point" for the proofs).
// The decision mirrors core::classify_detail (core/predicates.cpp) line by
// line; tests/paths/test_exact_classify.cpp compares the two on every
// dataset family and on random degenerate constructions.
#include "paths/exact_classify.hpp"

#include <cmath>

#include "paths/degenerate_int.hpp"
#include "paths/expansion.hpp"

namespace alhazen::paths {

namespace {

using E2 = Expansion<64>;    // degree <= 2: A, B, K, R2 at most 24 components, A - B at most 48
using E4 = Expansion<2048>;  // degree 4 (more: capacity fallback)

// The sign of e as -1, 0, +1; clears ok on a capacity overflow.
template <int Cap>
int sgn(const Expansion<Cap>& e, bool& ok) noexcept {
    const USign s = exp_sign(e);
    if (!s.is_certain()) {
        ok = false;
        return 0;
    }
    return sign_value(s.get_certain());
}

int sgn128(i128 v) noexcept { return (v > 0) - (v < 0); }

// The same decision in exact integer arithmetic for small dyadic inputs
// (degenerate_int.hpp: q = V 2^e, |V| < 2^26, so differences < 2^27, degree 2
// < 2^56 and degree 4 < 2^114: every quantity below is exact in int64 /
// int128, and its sign is the sign of the quantity in real units, the unit
// 2^(k e) being positive).  Line by line the expansions' decision below.
Uncertain<FpClassification> classify_int(const DoubleQuery& q, const IntQuery& v) noexcept {
    using U = Uncertain<FpClassification>;
    i128 s[3], l[3], d[3];
    bool all_zero = v.r == 0;
    for (int i = 0; i < 3; ++i) {
        s[i] = v.s[i] - v.c[i];
        l[i] = v.l[i] - v.c[i];
        d[i] = v.s[i] - v.l[i];
        all_zero = all_zero && s[i] == 0 && l[i] == 0 && d[i] == 0;
    }
    if (all_zero) return U::undecided();  // as the expansions: no scale
    auto dot = [](const i128* a, const i128* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    const i128 A = dot(s, s), B = dot(s, l), K = dot(l, l), R2 = static_cast<i128>(v.r) * v.r;
    const int sR = sgn128(v.r), s_amr = sgn128(A - R2), s_kmr = sgn128(K - R2), sB = sgn128(B);
    i128 cross[3];
    bool cross0 = true;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, kk = (i + 2) % 3;
        cross[i] = s[j] * l[kk] - s[kk] * l[j];
        cross0 = cross0 && cross[i] == 0;
    }
    FpClassification out;
    Flags& f = out.cls.flags;
    const bool bad = sR <= 0, lno = s_kmr <= 0, rin = s_amr < 0;
    if (lno) f.set(Flag::light_not_outside);
    if (rin) f.set(Flag::receiver_inside);
    if (bad) f.set(Flag::bad_radius);
    if (s_amr == 0) f.set(Flag::receiver_on_sphere);
    if (q.s[0] == q.l[0] && q.s[1] == q.l[1] && q.s[2] == q.l[2]) f.set(Flag::receiver_at_light);
    const bool par = cross0 && sB > 0;
    if (par) f.set(Flag::parallel);
    if (cross0 && sB < 0) f.set(Flag::antiparallel);
    if (bad || lno || rin) {
        out.cls.status = Status::invalid;
        return U::certain(out);
    }
    const int G = sgn128(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2] - R2 * dot(d, d));
    const int s_amb = sgn128(A - B), s_kmb = sgn128(K - B);
    out.tangent_line = G == 0;
    if (s_amb > 0 && s_kmb > 0 && G < 0) {
        out.cls.status = Status::shadowed;
        return U::certain(out);
    }
    out.cls.status = Status::reflects;
    const bool grazing = s_amb >= 0 && s_kmb > 0 && G == 0;
    if (grazing) f.set(Flag::grazing);
    if (par) {
        out.kind = FpKind::parallel;
        return U::certain(out);
    }
    if (s_amr == 0) {
        if (s_amb == 0) f.set(Flag::multiple_root);
        out.kind = FpKind::on_sphere;
        return U::certain(out);
    }
    bool pole = false;
    if (sB < 0 && B * (2 * B - R2) - K * R2 == 0) {  // P = 0
        if (grazing) return U::undecided();          // grazing at the pole: left to GMP
        pole = R2 * (A - 3 * B) + 2 * A * B <= 0;    // m <= 0
    }
    if (pole) {
        f.set(Flag::pole);
        f.set(Flag::multiple_root);
        out.kind = FpKind::pole;
    } else {
        out.kind = grazing ? FpKind::grazing : FpKind::simple;
    }
    return U::certain(out);
}

}  // namespace

Uncertain<FpClassification> classify_expansions(const DoubleQuery& q, bool use_integers) noexcept {
    using U = Uncertain<FpClassification>;
    if (IntQuery v; use_integers && int_query(q, v)) return classify_int(q, v);
    // Exact differences as pairs, then one power-of-two scaling.
    double sh[3], sl[3], lh[3], ll[3], dh[3], dl[3];
    double m = std::fabs(q.radius);
    for (int i = 0; i < 3; ++i) {
        sh[i] = two_sum(q.s[i], -q.center[i], sl[i]);
        lh[i] = two_sum(q.l[i], -q.center[i], ll[i]);
        dh[i] = two_sum(q.s[i], -q.l[i], dl[i]);
        if (!std::isfinite(sh[i]) || !std::isfinite(lh[i]) || !std::isfinite(dh[i]) || !std::isfinite(sl[i]) ||
            !std::isfinite(ll[i]) || !std::isfinite(dl[i]))
            return U::undecided();
        m = std::fmax(m, std::fmax(std::fabs(sh[i]), std::fmax(std::fabs(lh[i]), std::fabs(dh[i]))));
    }
    if (!(m > 0.0) || !std::isfinite(q.radius)) return U::undecided();
    const int k = std::ilogb(m) + 1;  // m 2^-k in [1/2, 1)
    bool in_range = true;
    const bool mul = k >= -1022 && k <= 1022;  // 2^-k a normal double: scale by one product
    const double down = mul ? pow2(-k) : 0.0;
    auto sc = [&](double x) {
        const double y = mul ? x * down : std::ldexp(x, -k);  // exact when the result is normal (checked next)
        in_range = in_range && (x == 0.0 || std::fabs(y) >= 0x1p-200);  // a nonzero x may not underflow
        return y;
    };
    E2 s[3], l[3], d[3];
    for (int i = 0; i < 3; ++i) {
        s[i] = exp_of_pair<64>(sc(sh[i]), sc(sl[i]));
        l[i] = exp_of_pair<64>(sc(lh[i]), sc(ll[i]));
        d[i] = exp_of_pair<64>(sc(dh[i]), sc(dl[i]));
    }
    const E2 r = exp_of<64>(sc(q.radius));
    if (!in_range) return U::undecided();

    auto dot = [](const E2* a, const E2* b) {
        E2 t = exp_add<64>(exp_mul<64>(a[0], b[0]), exp_mul<64>(a[1], b[1]));
        return exp_add<64>(t, exp_mul<64>(a[2], b[2]));
    };
    bool ok = true;
    const E2 A = dot(s, s), B = dot(s, l), K = dot(l, l), R2 = exp_mul<64>(r, r);
    const int sR = sgn(r, ok);
    const int s_amr = sgn(exp_sub<64>(A, R2), ok), s_kmr = sgn(exp_sub<64>(K, R2), ok);
    const int sB = sgn(B, ok);
    E2 cross[3];
    bool cross0 = true;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, kk = (i + 2) % 3;
        cross[i] = exp_sub<64>(exp_mul<64>(s[j], l[kk]), exp_mul<64>(s[kk], l[j]));
        cross0 = cross0 && sgn(cross[i], ok) == 0;
    }
    if (!ok) return U::undecided();

    FpClassification out;
    Flags& f = out.cls.flags;
    const bool bad = sR <= 0, lno = s_kmr <= 0, rin = s_amr < 0;
    if (lno) f.set(Flag::light_not_outside);
    if (rin) f.set(Flag::receiver_inside);
    if (bad) f.set(Flag::bad_radius);
    if (s_amr == 0) f.set(Flag::receiver_on_sphere);
    if (q.s[0] == q.l[0] && q.s[1] == q.l[1] && q.s[2] == q.l[2]) f.set(Flag::receiver_at_light);
    const bool par = cross0 && sB > 0;
    if (par) f.set(Flag::parallel);
    if (cross0 && sB < 0) f.set(Flag::antiparallel);
    if (bad || lno || rin) {
        out.cls.status = Status::invalid;
        return U::certain(out);
    }
    // G R^4 = |s x l|^2 - R^2 |d|^2.
    E4 g = exp_mul<2048>(cross[0], cross[0]);
    g = exp_add<2048>(g, exp_mul<2048>(cross[1], cross[1]));
    g = exp_add<2048>(g, exp_mul<2048>(cross[2], cross[2]));
    g = exp_sub<2048>(g, exp_mul<2048>(R2, dot(d, d)));
    const int G = sgn(g, ok);
    const int s_amb = sgn(exp_sub<64>(A, B), ok);  // A - B: B < A iff > 0
    const int s_kmb = sgn(exp_sub<64>(K, B), ok);  // K - B: B < K iff > 0
    if (!ok) return U::undecided();
    out.tangent_line = G == 0;
    if (s_amb > 0 && s_kmb > 0 && G < 0) {
        out.cls.status = Status::shadowed;
        return U::certain(out);
    }
    out.cls.status = Status::reflects;
    const bool grazing = s_amb >= 0 && s_kmb > 0 && G == 0;
    if (grazing) f.set(Flag::grazing);
    if (par) {
        out.kind = FpKind::parallel;
        return U::certain(out);
    }
    if (s_amr == 0) {
        // On the sphere: B >= R^2 > 0 (no pole); y = 0 is a double root iff A = B.
        if (s_amb == 0) f.set(Flag::multiple_root);
        out.kind = FpKind::on_sphere;
        return U::certain(out);
    }
    bool pole = false;
    if (sB < 0) {
        // P = B (2B - R^2) - K R^2 = 0: y0 = -1/(2b) is a root of r.
        const E4 p = exp_sub<2048>(exp_mul<2048>(B, exp_sub<64>(exp_scale<64>(B, 2.0), R2)), exp_mul<2048>(K, R2));
        const int P = sgn(p, ok);
        if (!ok) return U::undecided();
        if (P == 0) {
            if (grazing) return U::undecided();  // grazing at the pole: left to GMP
            // m = R^2 (A - 3B) + 2AB <= 0  <=>  D >= 4: the pole is the solution.
            const E4 mm = exp_add<2048>(exp_mul<2048>(R2, exp_sub<128>(A, exp_scale<64>(B, 3.0))),  // A - 3B: <= 72
                                        exp_scale<2048>(exp_mul<2048>(A, B), 2.0));
            const int M = sgn(mm, ok);
            if (!ok) return U::undecided();
            pole = M <= 0;
        }
    }
    if (pole) {
        f.set(Flag::pole);
        f.set(Flag::multiple_root);
        out.kind = FpKind::pole;
    } else {
        out.kind = grazing ? FpKind::grazing : FpKind::simple;
    }
    return U::certain(out);
}

}  // namespace alhazen::paths
