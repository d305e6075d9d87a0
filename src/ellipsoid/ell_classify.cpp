// alhazen ellipsoid — exact classification (docs/ellipsoid.md §2 and §5).
//
// Every predicate is the sign of a rational expression in the exact inputs,
// evaluated in GMP rationals; no tolerance.  With d_i = 1/A_i^2 and the
// quadratic form q(v) = sum d_i v_i^2 (bilinear form <v, w> = sum d_i v_i w_i):
//   validity: the light outside E (q(l) > 1), the receiver not in int E
//     (q(s) >= 1), all semi-axes nonzero; a zero semi-axis makes E the
//     flattened set {v : v_i = 0 for zero axes, sum over the others <= 1}
//     (empty interior), so the flags keep the sphere's meaning for R = 0;
//   shadowed  <=>  b < a, b < c, G < 0  (§2, Corollary E1: the affine map
//     v -> D^(1/2) v takes E to the unit ball and segments to segments);
//   grazing   <=>  b <= a, b < c, G = 0  (§2, Corollary E2);
//   parallel / antiparallel / receiver_at_light: the sphere's literal
//     definitions (S - C = t (L - C), t > 0 / t < 0; S = L);
//   pole / multiple_root: flags of the sphere's quartic r(y); defined only
//     when A = B = C3 (a sphere), where they are read from the sphere's exact
//     classifier (docs/ellipsoid.md §5: they describe that polynomial, not
//     the geometry; never set for a non-spherical ellipsoid).
#include <cmath>
#include <stdexcept>
#include <string>

#include "alhazen/alhazen.hpp"
#include "core/exact_number.hpp"
#include "core/resources.hpp"
#include "ellipsoid/ell_internal.hpp"

namespace alhazen::ellipsoid {

void require_finite_fields(const EllipsoidQuery& q) {
    const Number* v[12] = {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2],
                           &q.center[0], &q.center[1], &q.center[2], &q.axes[0], &q.axes[1], &q.axes[2]};
    for (int i = 0; i < 12; ++i)
        if (!v[i]->is_finite()) {
            const double x = v[i]->as_double();
            throw std::invalid_argument(std::string("input ") + ellipsoid_field_names[i] + " is " +
                                        (x != x ? "NaN" : x > 0 ? "+infinity" : "-infinity") +
                                        " (every input must be finite)");
        }
}

namespace {

// Exponent e with 2^(e-1) < m <= 2^e for a positive rational m.
long ceil_log2(const mpq_class& m) {
    long e = static_cast<long>(mpz_sizeinbase(m.get_num_mpz_t(), 2)) -
             static_cast<long>(mpz_sizeinbase(m.get_den_mpz_t(), 2));
    auto pow2 = [](long k) {
        mpq_class p(1);
        if (k >= 0)
            mpz_mul_2exp(p.get_num_mpz_t(), p.get_num_mpz_t(), static_cast<mp_bitcnt_t>(k));
        else
            mpz_mul_2exp(p.get_den_mpz_t(), p.get_den_mpz_t(), static_cast<mp_bitcnt_t>(-k));
        return p;
    };
    while (pow2(e) < m) ++e;
    while (pow2(e - 1) >= m) --e;
    return e;
}

mpq_class scale2(const mpq_class& v, long k) {  // v 2^k, exact
    mpq_class r(v);
    if (k >= 0)
        mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(k));
    else
        mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-k));
    return r;
}

}  // namespace

bool is_double_ellipsoid_query(const EllipsoidQuery& q) noexcept {
    for (int i = 0; i < 3; ++i)
        if (!q.s[i].is_double() || !q.l[i].is_double() || !q.center[i].is_double() || !q.axes[i].is_double())
            return false;
    return true;
}

ExactSetup make_setup(const EllipsoidQuery& q, bool invariants) {
    require_finite_fields(q);
    ExactSetup st;
    mpq_class amax(0);
    for (int i = 0; i < 3; ++i) {
        st.c[i] = core::to_mpq(q.center[i]);
        st.s[i] = core::to_mpq(q.s[i]) - st.c[i];
        st.l[i] = q.l_is_direction ? core::to_mpq(q.l[i]) : mpq_class(core::to_mpq(q.l[i]) - st.c[i]);
        const mpq_class ax = abs(core::to_mpq(q.axes[i]));
        st.axis2[i] = ax * ax;
        if (sgn(ax) == 0) st.degenerate = true;
        if (ax > amax) amax = ax;
    }
    st.at_infinity = q.l_is_direction;
    if (st.degenerate) return st;
    if (invariants) {
        mpq_class a(0), b(0), c(0);
        for (int i = 0; i < 3; ++i) {
            a += st.s[i] * st.s[i] / st.axis2[i];
            b += st.s[i] * st.l[i] / st.axis2[i];
            c += st.l[i] * st.l[i] / st.axis2[i];
        }
        st.a = a;
        st.b = b;
        st.cc = c;
        st.G = st.at_infinity ? mpq_class((a - 1) * c - b * b) : mpq_class((a - 1) * (c - 1) - (b - 1) * (b - 1));
    }
    st.e = ceil_log2(amax);
    for (int i = 0; i < 3; ++i) {
        st.ss[i] = scale2(st.s[i], -st.e);
        st.sl[i] = st.at_infinity ? st.l[i] : scale2(st.l[i], -st.e);  // a direction is not scaled
        st.sd[i] = scale2(1 / st.axis2[i], 2 * st.e);
    }
    return st;
}

LocalFrame make_frame(const ExactSetup& st) {
    LocalFrame f;
    const bool use_s = st.at_infinity || st.a <= st.cc;
    const std::array<mpq_class, 3>& base = use_s ? st.ss : st.sl;
    const double qb = (use_s ? st.a : st.cc).get_d(), k = 1.0 / std::sqrt(qb);
    std::array<mpq_class, 3> P;
    mpq_class qp(0);
    for (int i = 0; i < 3; ++i) {
        f.P[i] = base[i].get_d() * k;
        P[i] = f.P[i];  // exact
        f.sp[i] = mpq_class(st.ss[i] - P[i]).get_d();
        f.lp[i] = st.at_infinity ? st.sl[i].get_d() : mpq_class(st.sl[i] - P[i]).get_d();
        f.d[i] = st.sd[i].get_d();
        qp += st.sd[i] * P[i] * P[i];
    }
    f.qP1 = mpq_class(qp - 1).get_d();
    if (st.at_infinity) {
        f.inf = true;
        const double nd = std::sqrt(f.lp[0] * f.lp[0] + f.lp[1] * f.lp[1] + f.lp[2] * f.lp[2]);
        for (int i = 0; i < 3; ++i) f.dir[i] = f.lp[i] / nd;
    }
    return f;
}

Classification classify_setup(const ExactSetup& st, const EllipsoidQuery& q) {
    Classification out;
    Flags& f = out.flags;
    bool any_negative = false;
    for (int i = 0; i < 3; ++i)
        if (sgn(core::to_mpq(q.axes[i])) <= 0) any_negative = true;
    if (any_negative) f.set(Flag::bad_radius);
    // Membership in E (flattened when a semi-axis is 0).
    auto in_E = [&st](const std::array<mpq_class, 3>& v, int& cmp) {  // cmp: sign of q(v) - 1 over the nonzero axes
        mpq_class sum(0);
        for (int i = 0; i < 3; ++i) {
            if (sgn(st.axis2[i]) == 0) {
                if (sgn(v[i]) != 0) {
                    cmp = 1;
                    return false;
                }
            } else {
                sum += v[i] * v[i] / st.axis2[i];
            }
        }
        cmp = ::cmp(sum, 1) < 0 ? -1 : ::cmp(sum, 1) > 0 ? 1 : 0;
        return cmp <= 0;
    };
    int cl = 0, cs = 0;
    bool l_in = false;
    if (st.at_infinity) {  // no light: the zero direction (§8)
        l_in = sgn(st.l[0]) == 0 && sgn(st.l[1]) == 0 && sgn(st.l[2]) == 0;
    } else {
        l_in = in_E(st.l, cl);
    }
    const bool s_in = in_E(st.s, cs);
    if (l_in) f.set(Flag::light_not_outside);
    if (s_in) {
        if (!st.degenerate && cs < 0)
            f.set(Flag::receiver_inside);
        else
            f.set(Flag::receiver_on_sphere);  // on the boundary (all of E when flattened)
    }
    bool same = !st.at_infinity;
    for (int i = 0; i < 3; ++i)
        if (st.s[i] != st.l[i]) same = false;
    if (same) f.set(Flag::receiver_at_light);
    // Collinear with the centre: s x l = 0; the sign of t from s.l.
    const mpq_class cx = st.s[1] * st.l[2] - st.s[2] * st.l[1], cy = st.s[2] * st.l[0] - st.s[0] * st.l[2],
                    cz = st.s[0] * st.l[1] - st.s[1] * st.l[0];
    const bool collinear = sgn(cx) == 0 && sgn(cy) == 0 && sgn(cz) == 0;
    if (collinear) {
        const mpq_class dot = st.s[0] * st.l[0] + st.s[1] * st.l[1] + st.s[2] * st.l[2];
        if (sgn(dot) > 0) f.set(Flag::parallel);
        if (sgn(dot) < 0) f.set(Flag::antiparallel);
    }
    if (f.has(Flag::bad_radius) || f.has(Flag::light_not_outside) || f.has(Flag::receiver_inside)) {
        out.status = Status::invalid;
        return out;
    }
    if (st.at_infinity) {
        // §8: the ray s + t d, t >= 0, enters int E iff b = <s, d> < 0 and (a - 1) q(d) < b^2.
        const bool shadow_inf = sgn(st.b) < 0 && sgn(st.G) < 0;
        out.status = shadow_inf ? Status::shadowed : Status::reflects;
        if (!shadow_inf && sgn(st.b) <= 0 && sgn(st.G) == 0) f.set(Flag::grazing);
        return out;  // no quartic flags: the sphere solver has no light at infinity
    }
    const bool shadow = st.b < st.a && st.b < st.cc && sgn(st.G) < 0;
    out.status = shadow ? Status::shadowed : Status::reflects;
    if (!shadow && st.b <= st.a && st.b < st.cc && sgn(st.G) == 0) f.set(Flag::grazing);
    // The sphere's quartic flags, for a sphere only (see the file comment).
    if (out.status == Status::reflects && q.axes[0].exact_text() == q.axes[1].exact_text() &&
        q.axes[1].exact_text() == q.axes[2].exact_text()) {
        Query sq;
        sq.s = q.s;
        sq.l = q.l;
        sq.center = q.center;
        sq.radius = q.axes[0];
        const Classification sc = alhazen::classify(sq);
        if (sc.flags.has(Flag::pole)) f.set(Flag::pole);
        if (sc.flags.has(Flag::multiple_root)) f.set(Flag::multiple_root);
    }
    return out;
}

}  // namespace alhazen::ellipsoid

namespace alhazen {

Classification classify_ellipsoid(const EllipsoidQuery& q) {
    core::RecordBudget budget;
    const ellipsoid::ExactSetup st = ellipsoid::make_setup(q);
    return ellipsoid::classify_setup(st, q);
}

}  // namespace alhazen
