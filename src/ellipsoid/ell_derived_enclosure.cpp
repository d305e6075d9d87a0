// alhazen ellipsoid — certified enclosures of the derived quantities (docs/ellipsoid.md,
// "Certified enclosures of the derived quantities").
//
// From a box B that contains the true reflection point N (the enclosure of a certified or exact
// solve) and the exact inputs, every quantity is evaluated in MPFR interval arithmetic with
// outward rounding (core::Ival: each operation's result contains the exact operation on every
// member of its operands), so each result contains the quantity of every point of B, hence that
// of N.  Formulas (w = L - N, or the direction d of a light at infinity; r = S - N; t = N - C;
// m = D t, the outward normal, D = diag(1/A_i^2)):
//   normal     m / |m|;
//   elevation  atan2(w.m, |w x m|) (scale-free; = asin(u.n) but well conditioned at 90 degrees),
//              exactly 0 for a grazing query (the ray L -> S touches E at N);
//   reflected  2 (u.n) n - u (u = w/|w|, n = m/|m|), intersected with r/|r| when |r| > 0 on B
//              (the reflection law at the true N: v = 2 (u.n) n - u, since u + v = mu n, |v| = 1);
//   delay      |w| + |r| - |L - S|, intersected with the cancellation-free 2 |w x r|^2 /
//              ((|w||r| - w.r)(|w| + |r| + |L - S|)) when its denominator is > 0 on B
//              ((a + b)^2 - c^2 = 2 (ab - p.q) with p = L - N, q = N - S, and ab - p.q =
//              |p x q|^2 / (ab + p.q)); at infinity |r| + d.r/|d|, intersected with
//              |d x r|^2 / (|d| (|d||r| - d.r)); and with [0, inf) (the triangle inequality);
//              exactly 0 when grazing (N on the segment [L, S]) or S = N (receiver on E);
//   lat        atan2(m_z, hypot(m_x, m_y)), lon atan2(t_y, t_x) (A = B; 0 at a pole, t_x = t_y = 0
//              exactly, the convention atan2(0, 0) = 0), h = 0 exactly.
// atan2 of intervals is taken from monotonicity on a half-plane in which the box lies (x > 0:
// increasing in y, decreasing in x for y > 0 and increasing for y < 0; the other half-planes by
// a rotation of 90 or 180 degrees added exactly in degrees), so no branch cut is crossed except
// the antimeridian of lon, reported as an upper end above 180 (lon is modulo 360).
// Degrees: the radian enclosure times [180/pi_hi, 180/pi_lo] (mpfr_const_pi rounded down / up).
// Escalation: N is solved at bits + 16 (or the caller's box is tried first), the quantities are
// evaluated at a working precision of N's bits + the inputs' binary exponent + 32, and N's
// precision grows until every enclosure has width <= 2^-bits and each decides its rounding to
// binary64 (RN is monotone: RN(lo) = RN(hi) gives RN of every member); the rounding is reported
// undecided (rounded_ok false), never guessed, past the cap max(2 bits, 2048) + 64 bits.
#include <gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <initializer_list>
#include <cmath>
#include <stdexcept>
#include <string>

#include "alhazen/ellipsoid.hpp"
#include "alhazen/paths.hpp"
#include "core/exact_number.hpp"
#include "core/interval.hpp"
#include "ellipsoid/ell_derived.hpp"

namespace alhazen::ellipsoid {

namespace {

using core::Ival;

struct Inputs {
    std::array<mpq_class, 3> s, l, c, axis2;  // S, L (or d), C, A_i^2
    bool at_infinity = false, geodetic = false, grazing = false, on_surface = false;
    mpq_class ls2;  // |L - S|^2 (point light)
    long exponent = 0;
};

void set_zero(Ival& x) {
    mpfr_set_zero(x.lo, 1);
    mpfr_set_zero(x.hi, 1);
}

// +0 for a zero endpoint (so that atan2 never sees -0 as a second argument, and texts are "0x0p+0").
void plus_zero(Ival& x) {
    if (mpfr_zero_p(x.lo)) mpfr_set_zero(x.lo, 1);
    if (mpfr_zero_p(x.hi)) mpfr_set_zero(x.hi, 1);
}

void iv_neg(Ival& r, const Ival& a) {
    Ival t(a);
    mpfr_neg(r.lo, t.hi, MPFR_RNDD);
    mpfr_neg(r.hi, t.lo, MPFR_RNDU);
}

void iv_sqr(Ival& r, const Ival& a) {
    Ival t(a);
    if (mpfr_sgn(t.lo) >= 0) {
        mpfr_sqr(r.lo, t.lo, MPFR_RNDD);
        mpfr_sqr(r.hi, t.hi, MPFR_RNDU);
    } else if (mpfr_sgn(t.hi) <= 0) {
        mpfr_sqr(r.lo, t.hi, MPFR_RNDD);
        mpfr_sqr(r.hi, t.lo, MPFR_RNDU);
    } else {
        core::MpfrVar u(r.prec());
        mpfr_sqr(u, t.lo, MPFR_RNDU);
        mpfr_sqr(r.hi, t.hi, MPFR_RNDU);
        mpfr_max(r.hi, r.hi, u, MPFR_RNDU);
        mpfr_set_zero(r.lo, 1);
    }
}

// sqrt of an interval whose exact value is >= 0 (a negative lower end is clamped to +0).
void iv_sqrt0(Ival& r, const Ival& a) {
    core::iv_sqrt(r, a);
    plus_zero(r);
}

using V3 = std::array<Ival, 3>;

V3 vec(mpfr_prec_t p) { return {Ival(p), Ival(p), Ival(p)}; }

void dot(Ival& r, const V3& a, const V3& b) {
    Ival t(r.prec()), acc(r.prec());
    core::iv_mul(acc, a[0], b[0]);
    for (int i = 1; i < 3; ++i) {
        core::iv_mul(t, a[i], b[i]);
        core::iv_add(acc, acc, t);
    }
    r = acc;
}

void norm2(Ival& r, const V3& a) {
    Ival t(r.prec()), acc(r.prec());
    iv_sqr(acc, a[0]);
    for (int i = 1; i < 3; ++i) {
        iv_sqr(t, a[i]);
        core::iv_add(acc, acc, t);
    }
    r = acc;
}

void norm(Ival& r, const V3& a) {
    Ival t(r.prec());
    norm2(t, a);
    iv_sqrt0(r, t);
}

void cross(V3& r, const V3& a, const V3& b) {
    const mpfr_prec_t p = r[0].prec();
    Ival x(p), y(p);
    V3 out = vec(p);
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        core::iv_mul(x, a[j], b[k]);
        core::iv_mul(y, a[k], b[j]);
        core::iv_sub(out[i], x, y);
    }
    r = out;
}

bool positive(const Ival& x) { return mpfr_sgn(x.lo) > 0; }

// r = a intersected with b (both contain the same exact value); an empty intersection would
// contradict the inclusion property: a bug, never an answer.
void meet(Ival& r, const Ival& b) {
    core::iv_intersect(r, r, b);
    if (mpfr_cmp(r.lo, r.hi) > 0) throw std::logic_error("derived enclosures: disjoint enclosures of one quantity");
}

// atan2(y, x) in radians when every x of the box is > 0 (x.lo > 0): monotone (header).
void atan2_right(Ival& r, const Ival& y, const Ival& x) {
    Ival out(r.prec());
    mpfr_atan2(out.lo, y.lo, mpfr_sgn(y.lo) >= 0 ? x.hi : x.lo, MPFR_RNDD);
    mpfr_atan2(out.hi, y.hi, mpfr_sgn(y.hi) >= 0 ? x.lo : x.hi, MPFR_RNDU);
    r = out;
}

struct Deg {
    Ival k;  // 180/pi
    explicit Deg(mpfr_prec_t p) : k(p) {
        core::MpfrVar pi(p);
        mpfr_const_pi(pi, MPFR_RNDU);
        mpfr_ui_div(k.lo, 180, pi, MPFR_RNDD);
        mpfr_const_pi(pi, MPFR_RNDD);
        mpfr_ui_div(k.hi, 180, pi, MPFR_RNDU);
    }
    // r = rad * 180/pi + offset degrees (offset exact).
    void operator()(Ival& r, const Ival& rad, long offset) const {
        core::iv_mul(r, rad, k);
        mpfr_add_si(r.lo, r.lo, offset, MPFR_RNDD);
        mpfr_add_si(r.hi, r.hi, offset, MPFR_RNDU);
    }
};

// The angle of (x, y), in degrees, when x >= 0 on the box (elevation, latitude): in [-90, 90].
bool angle_half(Ival& r, const Ival& y, const Ival& x, const Deg& deg) {
    Ival t(r.prec()), n(r.prec());
    if (positive(x)) {
        atan2_right(t, y, x);
        deg(r, t, 0);
    } else if (positive(y)) {  // 90 - atan2(x, y)
        iv_neg(n, x);
        atan2_right(t, n, y);
        deg(r, t, 90);
    } else if (mpfr_sgn(y.hi) < 0) {  // atan2(x, -y) - 90
        iv_neg(n, y);
        atan2_right(t, x, n);
        deg(r, t, -90);
    } else {
        return false;
    }
    return true;
}

// The angle of (x, y) in degrees in (-180, 180], or past 180 across the antimeridian (header).
bool angle_full(Ival& r, const Ival& y, const Ival& x, const Deg& deg) {
    if (angle_half(r, y, x, deg)) return true;  // x > 0, y > 0 or y < 0 on the box: as there
    Ival t(r.prec()), n(r.prec()), m(r.prec());
    if (mpfr_sgn(x.hi) < 0) {  // atan2(-y, -x) + 180
        iv_neg(n, y);
        iv_neg(m, x);
        atan2_right(t, n, m);
        deg(r, t, 180);
        if (mpfr_cmp_si(r.lo, 180) > 0) {
            mpfr_sub_si(r.lo, r.lo, 360, MPFR_RNDD);
            mpfr_sub_si(r.hi, r.hi, 360, MPFR_RNDU);
        }
    } else {
        return false;
    }
    return true;
}

struct Quantities {
    explicit Quantities(mpfr_prec_t p)
        : elev(p), delay(p), normal(vec(p)), refl(vec(p)), lat(p), lon(p) {}
    Ival elev, delay;
    V3 normal, refl;
    Ival lat, lon;
};

void point(Ival& x, const mpq_class& q) { core::iv_set(x, q); }

// Evaluates every quantity over the box nb at precision p; false when some denominator or angle
// is not decided on the box (a wider precision of N is needed).
bool evaluate(const Inputs& in, const V3& nb, mpfr_prec_t p, Quantities& out) {
    V3 t = vec(p), m = vec(p), w = vec(p), r = vec(p), u = vec(p), n = vec(p), x = vec(p);
    Ival k(p), a(p), b(p), c(p), e(p), f(p), g(p), un(p);
    for (int i = 0; i < 3; ++i) {
        point(k, in.c[i]);
        core::iv_sub(t[i], nb[i], k);
        point(k, in.axis2[i]);
        if (!core::iv_div(m[i], t[i], k)) return false;
        point(k, in.l[i]);
        if (in.at_infinity)
            w[i] = k;
        else
            core::iv_sub(w[i], k, nb[i]);
        point(k, in.s[i]);
        core::iv_sub(r[i], k, nb[i]);
    }
    const Deg deg(p);
    Ival mn(p), wn(p), rn(p);
    norm(mn, m);
    norm(wn, w);
    norm(rn, r);
    if (!positive(mn) || !positive(wn)) return false;
    for (int i = 0; i < 3; ++i) {
        if (!core::iv_div(out.normal[i], m[i], mn) || !core::iv_div(u[i], w[i], wn)) return false;
        n[i] = out.normal[i];
    }
    // elevation
    if (in.grazing) {
        set_zero(out.elev);
        set_zero(un);
    } else {
        dot(a, w, m);
        cross(x, w, m);
        norm(b, x);
        if (!angle_half(out.elev, a, b, deg)) return false;
        dot(un, u, n);
    }
    // reflected
    for (int i = 0; i < 3; ++i) {
        core::iv_mul(a, un, n[i]);
        mpfr_mul_2ui(a.lo, a.lo, 1, MPFR_RNDD);
        mpfr_mul_2ui(a.hi, a.hi, 1, MPFR_RNDU);
        core::iv_sub(out.refl[i], a, u[i]);
        if (positive(rn) && core::iv_div(b, r[i], rn)) meet(out.refl[i], b);
        plus_zero(out.refl[i]);
    }
    // excess delay
    if (in.grazing || in.on_surface) {
        set_zero(out.delay);
    } else {
        dot(e, w, r);        // w.r
        cross(x, w, r);
        norm2(f, x);         // |w x r|^2
        if (in.at_infinity) {
            if (!core::iv_div(a, e, wn)) return false;
            core::iv_add(out.delay, rn, a);  // |r| + d.r/|d|
            core::iv_mul(a, wn, rn);
            core::iv_sub(a, a, e);
            core::iv_mul(a, a, wn);          // |d| (|d||r| - d.r)
            if (positive(a) && core::iv_div(g, f, a)) meet(out.delay, g);
        } else {
            core::iv_set(c, in.ls2);
            iv_sqrt0(c, c);                  // |L - S|
            core::iv_add(a, wn, rn);
            core::iv_sub(out.delay, a, c);   // |w| + |r| - |L - S|
            core::iv_add(a, a, c);           // |w| + |r| + |L - S|
            core::iv_mul(b, wn, rn);
            core::iv_sub(b, b, e);           // |w||r| - w.r
            core::iv_mul(b, b, a);
            if (positive(b) && core::iv_div(g, f, b)) {
                mpfr_mul_2ui(g.lo, g.lo, 1, MPFR_RNDD);
                mpfr_mul_2ui(g.hi, g.hi, 1, MPFR_RNDU);
                meet(out.delay, g);
            }
        }
        set_zero(a);
        mpfr_set_inf(a.hi, 1);
        meet(out.delay, a);
    }
    plus_zero(out.delay);
    for (int i = 0; i < 3; ++i) plus_zero(out.normal[i]);
    if (in.geodetic) {
        Ival h(p), s2(p);
        iv_sqr(h, m[0]);
        iv_sqr(s2, m[1]);
        core::iv_add(h, h, s2);
        iv_sqrt0(h, h);
        if (!angle_half(out.lat, m[2], h, deg)) return false;
        auto zero = [](const Ival& v) { return mpfr_zero_p(v.lo) && mpfr_zero_p(v.hi); };
        if (zero(t[0]) && zero(t[1]))
            set_zero(out.lon);  // the pole: atan2(0, 0) = 0, the convention of "derived"
        else if (!angle_full(out.lon, t[1], t[0], deg))
            return false;
        plus_zero(out.lat);
        plus_zero(out.lon);
    }
    return true;
}

// Endpoint text of a box coordinate -> the interval [lo, hi] at x's precision, rounded outward.
void set_endpoint(mpfr_ptr x, const Endpoint& ep, mpfr_rnd_t rnd) {
    const std::string s = ep.text();
    if (s.find("0x") != std::string::npos || s.find("0X") != std::string::npos) {
        char* end = nullptr;
        mpfr_strtofr(x, s.c_str(), &end, 0, rnd);
        if (!end || *end != '\0') throw std::logic_error("derived enclosures: unreadable endpoint '" + s + "'");
        return;
    }
    mpq_class q;
    if (q.set_str(s, 10) != 0) throw std::logic_error("derived enclosures: unreadable endpoint '" + s + "'");
    q.canonicalize();
    mpfr_set_q(x, q.get_mpq_t(), rnd);
}

long exponent_of(const mpq_class& q) {
    if (sgn(q) == 0) return 0;
    const long en = static_cast<long>(mpz_sizeinbase(q.get_num_mpz_t(), 2));
    const long ed = static_cast<long>(mpz_sizeinbase(q.get_den_mpz_t(), 2));
    return en - ed + 1;
}

// The final enclosure: endpoints rounded outward to about bits + 16 significant bits past the
// binary point, their texts, the width check and the rounding decision.  False when too wide.
bool finish(const Ival& x, int bits, CertifiedValue& out, bool& decided) {
    long ex = 0;
    for (mpfr_srcptr v : {x.lo, x.hi})
        if (!mpfr_zero_p(v)) ex = std::max(ex, static_cast<long>(mpfr_get_exp(v)));
    // The rounding is decided on x; the shortened endpoints keep at least the bits that decide it
    // (a value near a midpoint between doubles needs more than bits + 16).
    const bool x_decided = mpfr_get_d(x.lo, MPFR_RNDN) == mpfr_get_d(x.hi, MPFR_RNDN);
    mpfr_prec_t q = std::min<mpfr_prec_t>(static_cast<mpfr_prec_t>(std::max(64L, ex + bits + 16)), x.prec());
    Ival y(q);
    for (;;) {
        mpfr_set_prec(y.lo, q);
        mpfr_set_prec(y.hi, q);
        mpfr_set(y.lo, x.lo, MPFR_RNDD);
        mpfr_set(y.hi, x.hi, MPFR_RNDU);
        if (!x_decided || q >= x.prec() || mpfr_get_d(y.lo, MPFR_RNDN) == mpfr_get_d(y.hi, MPFR_RNDN)) break;
        q = std::min<mpfr_prec_t>(2 * q, x.prec());
    }
    plus_zero(y);
    core::MpfrVar wd(y.prec() + 8);
    mpfr_sub(wd, y.hi, y.lo, MPFR_RNDU);
    if (!mpfr_number_p(wd) || mpfr_cmp_si_2exp(wd, 1, -bits) > 0) return false;
    out.enclosure.lo = Endpoint(core::hex_text(y.lo));
    out.enclosure.hi = Endpoint(core::hex_text(y.hi));
    const double a = mpfr_get_d(y.lo, MPFR_RNDN), b = mpfr_get_d(y.hi, MPFR_RNDN);
    out.rounded_ok = a == b;
    if (out.rounded_ok) {
        out.rounded = (mpfr_zero_p(y.lo) && mpfr_zero_p(y.hi)) ? 0.0 : b;
    } else {
        mpfr_add(wd, y.lo, y.hi, MPFR_RNDN);
        mpfr_div_2ui(wd, wd, 1, MPFR_RNDN);
        out.rounded = mpfr_get_d(wd, MPFR_RNDN);
    }
    decided = decided && out.rounded_ok;
    return true;
}

Inputs make_inputs(const EllipsoidQuery& q, const Classification& cls) {
    Inputs in;
    in.at_infinity = q.l_is_direction;
    for (int i = 0; i < 3; ++i) {
        in.s[i] = core::to_mpq(q.s[i]);
        in.l[i] = core::to_mpq(q.l[i]);
        in.c[i] = core::to_mpq(q.center[i]);
        const mpq_class ax = core::to_mpq(q.axes[i]);
        in.axis2[i] = ax * ax;
        for (const mpq_class* v : std::initializer_list<const mpq_class*>{&in.s[i], &in.l[i], &in.c[i], &ax}) in.exponent = std::max(in.exponent, exponent_of(*v));
    }
    in.geodetic = in.axis2[0] == in.axis2[1];
    in.grazing = cls.flags.has(Flag::grazing);
    in.on_surface = cls.flags.has(Flag::receiver_on_sphere);
    in.ls2 = 0;
    if (!in.at_infinity)
        for (int i = 0; i < 3; ++i) in.ls2 += (in.l[i] - in.s[i]) * (in.l[i] - in.s[i]);
    return in;
}

}  // namespace

DerivedEnclosures derived_enclosures_from(const EllipsoidQuery& q, const Query* sphere, Path path, int bits,
                                          const Result* first) {
    if (bits < 1 || bits > max_bits)
        throw std::invalid_argument("bits must be from 1 to " + std::to_string(max_bits) + ", got " +
                                    std::to_string(bits));
    if (path == Path::fast)
        throw std::invalid_argument("the derived enclosures need N's enclosure: Path::certified or Path::exact");
    auto solve_at = [&](int nbits) {
        SolveOptions o;
        o.bits = nbits;
        o.want_enclosure = true;
        return sphere ? solve(*sphere, path, o) : solve_ellipsoid(q, path, o);
    };
    const long cap = std::min<long>(std::max(2L * bits, 2048L) + 64, max_bits);
    long nbits = std::min<long>(static_cast<long>(bits) + 16, max_bits);
    Result r = first ? *first : solve_at(static_cast<int>(nbits));
    if (first) nbits = 0;  // unknown: the caller's bits
    if (r.classification.status != Status::reflects)
        throw std::invalid_argument("the derived quantities need a reflecting query (status " +
                                    std::string(to_string(r.classification.status)) + ")");
    const Inputs in = make_inputs(q, r.classification);
    for (;;) {
        if (r.classification.flags.has(Flag::undecided))
            throw std::runtime_error("N is undecided (docs/ellipsoid.md, \"Undecided\"): no derived enclosures");
        long bx = 0;  // the box's binary exponent
        // Working precision: the box's own bits (from its width) are not needed exactly; N's
        // requested bits + the inputs' and the box's exponent + 32.
        Ival probe(64);
        for (int i = 0; i < 3; ++i) {
            set_endpoint(probe.hi, r.enclosure[i].hi, MPFR_RNDU);
            if (!mpfr_zero_p(probe.hi)) bx = std::max(bx, static_cast<long>(mpfr_get_exp(probe.hi)));
            set_endpoint(probe.lo, r.enclosure[i].lo, MPFR_RNDD);
            if (!mpfr_zero_p(probe.lo)) bx = std::max(bx, static_cast<long>(mpfr_get_exp(probe.lo)));
        }
        const long nb_eff = nbits > 0 ? nbits : bits;
        const mpfr_prec_t p = static_cast<mpfr_prec_t>(nb_eff + std::max({0L, in.exponent, bx}) + 32);
        V3 box = vec(p);
        for (int i = 0; i < 3; ++i) {
            set_endpoint(box[i].lo, r.enclosure[i].lo, MPFR_RNDD);
            set_endpoint(box[i].hi, r.enclosure[i].hi, MPFR_RNDU);
        }
        Quantities qs(p);
        DerivedEnclosures d;
        d.bits = bits;
        d.geodetic = in.geodetic;
        bool ok = evaluate(in, box, p, qs), decided = true;
        if (ok) {
            ok = finish(qs.elev, bits, d.elevation_deg, decided) && finish(qs.delay, bits, d.excess_delay, decided);
            for (int i = 0; ok && i < 3; ++i)
                ok = finish(qs.normal[i], bits, d.normal[i], decided) && finish(qs.refl[i], bits, d.reflected[i], decided);
            if (ok && in.geodetic) {
                Ival zero(64);
                ok = finish(qs.lat, bits, d.lat_deg, decided) && finish(qs.lon, bits, d.lon_deg, decided) &&
                     finish(zero, bits, d.h, decided);
                // A longitude enclosure past 180 does not decide its rounding (the value may be
                // 180 or just above -180).
                if (ok && mpfr_cmp_si(qs.lon.hi, 180) > 0 && d.lon_deg.rounded_ok) {
                    d.lon_deg.rounded_ok = false;
                    decided = false;
                }
            }
        }
        if (ok && (decided || nb_eff >= cap)) return d;
        if (nb_eff >= cap) throw std::runtime_error("the derived enclosures did not reach width 2^-" + std::to_string(bits) +
                                                    " within the precision cap");
        // Escalate N's precision: the first escalation to bits + 48, then by half.
        nbits = std::min(cap, std::max(nb_eff + 32, nb_eff + nb_eff / 2));
        r = solve_at(static_cast<int>(nbits));
    }
}

}  // namespace alhazen::ellipsoid

namespace alhazen {

DerivedEnclosures ellipsoid_derived_enclosures(const EllipsoidQuery& q, Path path, int bits) {
    return ellipsoid::derived_enclosures_from(q, nullptr, path, bits, nullptr);
}

DerivedEnclosures sphere_derived_enclosures(const Query& q, Path path, int bits) {
    EllipsoidQuery e;
    e.s = q.s, e.l = q.l, e.center = q.center;
    e.axes = {q.radius, q.radius, q.radius};
    return ellipsoid::derived_enclosures_from(e, &q, path, bits, nullptr);
}

}  // namespace alhazen
