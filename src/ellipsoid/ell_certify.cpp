// alhazen ellipsoid — Krawczyk's certificate on the KKT system (method and
// proof: ell_certify.hpp and docs/ellipsoid.md §4).
#include "ellipsoid/ell_certify.hpp"

#include <mpfr.h>

#include <algorithm>
#include <array>
#include <climits>

#include "core/interval.hpp"
#include "ellipsoid/ell_approx.hpp"

namespace alhazen::ellipsoid {

namespace {

using core::Ival;
using core::MpfrVar;

struct KFail {};  // a certificate step failed (division by an interval containing 0, ...)

// A point MPFR number with value semantics (round to nearest: approximations only).
class MP {
public:
    explicit MP(mpfr_prec_t p = 64) {
        mpfr_init2(v, p);
        mpfr_set_zero(v, 1);
    }
    MP(const MP& o) {
        mpfr_init2(v, mpfr_get_prec(o.v));
        mpfr_set(v, o.v, MPFR_RNDN);
    }
    MP& operator=(const MP& o) {
        if (this != &o) {
            mpfr_set_prec(v, mpfr_get_prec(o.v));
            mpfr_set(v, o.v, MPFR_RNDN);
        }
        return *this;
    }
    ~MP() { mpfr_clear(v); }
    mpfr_t v;
};

mpfr_prec_t pmax(const Ival& a, const Ival& b) { return std::max(a.prec(), b.prec()); }
Ival add(const Ival& a, const Ival& b) {
    Ival r(pmax(a, b));
    core::iv_add(r, a, b);
    return r;
}
Ival sub(const Ival& a, const Ival& b) {
    Ival r(pmax(a, b));
    core::iv_sub(r, a, b);
    return r;
}
Ival mul(const Ival& a, const Ival& b) {
    Ival r(pmax(a, b));
    core::iv_mul(r, a, b);
    return r;
}
Ival dvd(const Ival& a, const Ival& b) {
    Ival r(pmax(a, b));
    if (!core::iv_div(r, a, b)) throw KFail{};
    return r;
}
Ival sqrt_pos(const Ival& a) {  // requires a > 0 (proved, else the certificate fails)
    if (mpfr_sgn(a.lo) <= 0) throw KFail{};
    Ival r(a.prec());
    core::iv_sqrt(r, a);
    return r;
}
Ival thin(const mpfr_t x, mpfr_prec_t p) {
    Ival r(p);
    mpfr_set(r.lo, x, MPFR_RNDD);
    mpfr_set(r.hi, x, MPFR_RNDU);
    return r;
}
Ival konst(long k, mpfr_prec_t p) {
    Ival r(p);
    mpfr_set_si(r.lo, k, MPFR_RNDD);
    mpfr_set_si(r.hi, k, MPFR_RNDU);
    return r;
}
Ival of_q(const mpq_class& q, mpfr_prec_t p) {
    Ival r(p);
    core::iv_set(r, q);
    return r;
}
// Upper bound of max(|lo|, |hi|), 64 bits.
void mag(const Ival& a, mpfr_t out) {
    MpfrVar t(64);
    mpfr_abs(out, a.lo, MPFR_RNDU);
    mpfr_abs(t, a.hi, MPFR_RNDU);
    mpfr_max(out, out, t, MPFR_RNDU);
}

using Vec4 = std::array<Ival, 4>;
struct Mat4 {
    std::vector<Ival> e;
    explicit Mat4(mpfr_prec_t p) : e(16, Ival(p)) {}
    Ival& operator()(int i, int j) { return e[static_cast<std::size_t>(4 * i + j)]; }
    const Ival& operator()(int i, int j) const { return e[static_cast<std::size_t>(4 * i + j)]; }
};

// dst = src with src's precision (Ival's operator= keeps dst's precision).
void assign(Ival& dst, const Ival& src) {
    mpfr_set_prec(dst.lo, src.prec());
    mpfr_set_prec(dst.hi, src.prec());
    mpfr_set(dst.lo, src.lo, MPFR_RNDD);
    mpfr_set(dst.hi, src.hi, MPFR_RNDU);
}

Vec4 vec4(mpfr_prec_t p) { return {Ival(p), Ival(p), Ival(p), Ival(p)}; }

// F(z) and, when J != nullptr, its Jacobian, in interval arithmetic over the box z.
void evaluate(const ExactSetup& st, const Vec4& z, mpfr_prec_t p, Vec4& F, Mat4* J) {
    std::array<Ival, 3> wl{Ival(p), Ival(p), Ival(p)}, ws = wl, u = wl, v = wl, n = wl, d = wl;
    Ival rl2 = konst(0, p), rs2 = konst(0, p), t = konst(0, p);
    for (int i = 0; i < 3; ++i) {
        // A light at infinity (§8): u = d/|d| is constant (no X-derivative).
        wl[i] = st.at_infinity ? of_q(st.sl[i], p) : sub(of_q(st.sl[i], p), z[i]);
        ws[i] = sub(of_q(st.ss[i], p), z[i]);
        d[i] = of_q(st.sd[i], p);
        n[i] = mul(d[i], z[i]);
        rl2 = add(rl2, mul(wl[i], wl[i]));
        rs2 = add(rs2, mul(ws[i], ws[i]));
        t = add(t, mul(n[i], z[i]));
    }
    const Ival one = konst(1, p);
    const Ival irl = dvd(one, sqrt_pos(rl2)), irs = dvd(one, sqrt_pos(rs2));  // 1/|l - X|, 1/|s - X|
    for (int i = 0; i < 3; ++i) {
        u[i] = mul(wl[i], irl);
        v[i] = mul(ws[i], irs);
        F[i] = sub(add(u[i], v[i]), mul(z[3], n[i]));
    }
    F[3] = sub(t, konst(1, p));
    mpfr_div_2ui(F[3].lo, F[3].lo, 1, MPFR_RNDD);
    mpfr_div_2ui(F[3].hi, F[3].hi, 1, MPFR_RNDU);
    if (!J) return;
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {  // the 3 x 3 block is symmetric
            const Ival del = konst(i == j ? 1 : 0, p);
            Ival a = st.at_infinity ? konst(0, p) : mul(sub(del, mul(u[i], u[j])), irl);
            Ival b = mul(sub(del, mul(v[i], v[j])), irs);
            Ival c = add(a, b);
            if (i == j) c = add(c, mul(z[3], d[i]));
            mpfr_neg(c.lo, c.lo, MPFR_RNDD);
            mpfr_neg(c.hi, c.hi, MPFR_RNDU);
            mpfr_swap(c.lo, c.hi);
            (*J)(i, j) = c;
            if (j != i) (*J)(j, i) = c;
        }
        Ival ni = n[i];
        mpfr_neg(ni.lo, n[i].hi, MPFR_RNDD);
        mpfr_neg(ni.hi, n[i].lo, MPFR_RNDU);
        (*J)(i, 3) = ni;
        (*J)(3, i) = n[i];
    }
    (*J)(3, 3) = konst(0, p);
}

// F(z) and its Jacobian at the point z, round to nearest (Newton's method only: the
// same formulas as evaluate(), without enclosures).  False when |l - X| or |s - X| is 0.
bool evaluate_point(const ExactSetup& st, const std::array<MP, 4>& z, mpfr_prec_t p, std::array<MP, 4>& F,
                    std::array<MP, 16>& J) {
    std::array<MP, 3> wl, ws, u, v, n, d;
    MP rl(p), rs(p), t(p), w(p);
    for (auto* a : {&wl, &ws, &u, &v, &n, &d})
        for (auto& x : *a) mpfr_set_prec(x.v, p);
    for (auto& x : F) mpfr_set_prec(x.v, p);
    for (auto& x : J) mpfr_set_prec(x.v, p);
    for (std::size_t i = 0; i < 3; ++i) {
        mpfr_set_q(w.v, st.sl[i].get_mpq_t(), MPFR_RNDN);
        if (st.at_infinity)
            mpfr_set(wl[i].v, w.v, MPFR_RNDN);
        else
            mpfr_sub(wl[i].v, w.v, z[i].v, MPFR_RNDN);
        mpfr_set_q(w.v, st.ss[i].get_mpq_t(), MPFR_RNDN);
        mpfr_sub(ws[i].v, w.v, z[i].v, MPFR_RNDN);
        mpfr_set_q(d[i].v, st.sd[i].get_mpq_t(), MPFR_RNDN);
        mpfr_mul(n[i].v, d[i].v, z[i].v, MPFR_RNDN);
        mpfr_fma(rl.v, wl[i].v, wl[i].v, rl.v, MPFR_RNDN);
        mpfr_fma(rs.v, ws[i].v, ws[i].v, rs.v, MPFR_RNDN);
        mpfr_fma(t.v, n[i].v, z[i].v, t.v, MPFR_RNDN);
    }
    if (mpfr_sgn(rl.v) <= 0 || mpfr_sgn(rs.v) <= 0) return false;
    mpfr_rec_sqrt(rl.v, rl.v, MPFR_RNDN);  // 1/|l - X|
    mpfr_rec_sqrt(rs.v, rs.v, MPFR_RNDN);
    for (std::size_t i = 0; i < 3; ++i) {
        mpfr_mul(u[i].v, wl[i].v, rl.v, MPFR_RNDN);
        mpfr_mul(v[i].v, ws[i].v, rs.v, MPFR_RNDN);
        mpfr_add(F[i].v, u[i].v, v[i].v, MPFR_RNDN);
        mpfr_mul(w.v, z[3].v, n[i].v, MPFR_RNDN);
        mpfr_sub(F[i].v, F[i].v, w.v, MPFR_RNDN);
    }
    mpfr_sub_ui(F[3].v, t.v, 1, MPFR_RNDN);
    mpfr_div_2ui(F[3].v, F[3].v, 1, MPFR_RNDN);
    MP a(p), b(p);
    for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = i; j < 3; ++j) {
            mpfr_mul(a.v, u[i].v, u[j].v, MPFR_RNDN);
            mpfr_mul(b.v, v[i].v, v[j].v, MPFR_RNDN);
            if (i == j) {
                mpfr_ui_sub(a.v, 1, a.v, MPFR_RNDN);
                mpfr_ui_sub(b.v, 1, b.v, MPFR_RNDN);
            } else {
                mpfr_neg(a.v, a.v, MPFR_RNDN);
                mpfr_neg(b.v, b.v, MPFR_RNDN);
            }
            if (st.at_infinity)
                mpfr_set_zero(a.v, 1);
            else
                mpfr_mul(a.v, a.v, rl.v, MPFR_RNDN);
            mpfr_fma(a.v, b.v, rs.v, a.v, MPFR_RNDN);
            if (i == j) mpfr_fma(a.v, z[3].v, d[i].v, a.v, MPFR_RNDN);
            mpfr_neg(J[4 * i + j].v, a.v, MPFR_RNDN);
            mpfr_set(J[4 * j + i].v, J[4 * i + j].v, MPFR_RNDN);
        }
        mpfr_neg(J[4 * i + 3].v, n[i].v, MPFR_RNDN);
        mpfr_set(J[12 + i].v, n[i].v, MPFR_RNDN);
    }
    mpfr_set_zero(J[15].v, 1);
    return true;
}

// Y = inverse of the point matrix J (row-major 4 x 4), Gauss-Jordan with partial pivoting.
bool invert_point(const std::array<MP, 16>& J, mpfr_prec_t p, std::array<MP, 16>& Y) {
    std::array<MP, 32> a;
    for (auto& x : a) mpfr_set_prec(x.v, p);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            mpfr_set(a[8 * i + j].v, J[static_cast<std::size_t>(4 * i + j)].v, MPFR_RNDN);
            mpfr_set_si(a[8 * i + 4 + j].v, i == j, MPFR_RNDN);
        }
    MpfrVar f(p), t(p);
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r)
            if (mpfr_cmpabs(a[8 * r + c].v, a[8 * piv + c].v) > 0) piv = r;
        if (mpfr_zero_p(a[8 * piv + c].v)) return false;
        if (piv != c)
            for (int k = 0; k < 8; ++k) mpfr_swap(a[8 * piv + k].v, a[8 * c + k].v);
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            mpfr_div(f, a[8 * r + c].v, a[8 * c + c].v, MPFR_RNDN);
            for (int k = 0; k < 8; ++k) {
                mpfr_mul(t, f, a[8 * c + k].v, MPFR_RNDN);
                mpfr_sub(a[8 * r + k].v, a[8 * r + k].v, t, MPFR_RNDN);
            }
        }
    }
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            mpfr_set_prec(Y[4 * i + j].v, p);
            mpfr_div(Y[4 * i + j].v, a[8 * i + 4 + j].v, a[8 * i + i].v, MPFR_RNDN);
            if (!mpfr_number_p(Y[4 * i + j].v)) return false;
        }
    return true;
}


}  // namespace

struct Certifier::Impl {
    const ExactSetup& st;
    bool have_approx = false, approx_failed = false;
    std::array<MP, 4> m;   // the approximate zero (X, mu)
    long acc = 0;          // precision of m's last Newton step
    long done = 0;         // precision of the last certificate
    std::array<MP, 16> Ylast;  // inverse Jacobian of the last Newton step
    std::array<Ival, 3> n{Ival(64), Ival(64), Ival(64)};
    Ival mu{64};

    explicit Impl(const ExactSetup& s) : st(s) {}

    // The starting approximation: the double one (ell_approx.hpp); when it fails, damped
    // Newton in MPFR at the working precision (mp_start), retried at every precision rise.
    bool start(long p) {
        if (have_approx) return true;
        const LocalFrame f = make_frame(st);
        if (!approx_failed) {
            V3d dl;
            double muv = 0;
            if (approximate_kkt(f, dl, muv)) {
                for (std::size_t i = 0; i < 3; ++i) {
                    mpfr_set_prec(m[i].v, 128);
                    mpfr_set_d(m[i].v, f.P[i], MPFR_RNDN);
                    mpfr_add_d(m[i].v, m[i].v, dl[i], MPFR_RNDN);
                }
                mpfr_set_prec(m[3].v, 128);
                mpfr_set_d(m[3].v, muv, MPFR_RNDN);
                have_approx = true;
                acc = 40;
                return true;
            }
            approx_failed = true;
        }
        if (mp_start(f, std::max(128L, std::min(p, 8192L)))) {
            have_approx = true;
            acc = 40;  // refine() runs its levels again from here
            return true;
        }
        return false;
    }

    // Projects X (m[0..2]) radially onto the surface and sets mu (m[3]) to its least-squares
    // value; returns the tangential residual |u + v - mu n| in res.  False when undefined.
    bool project_ls(mpfr_prec_t p, MP& res) {
        MP qx(p), t(p), d(p);
        for (std::size_t i = 0; i < 3; ++i) {
            mpfr_set_q(d.v, st.sd[i].get_mpq_t(), MPFR_RNDN);
            mpfr_mul(t.v, m[i].v, m[i].v, MPFR_RNDN);
            mpfr_fma(qx.v, d.v, t.v, qx.v, MPFR_RNDN);
        }
        if (mpfr_sgn(qx.v) <= 0) return false;
        mpfr_rec_sqrt(qx.v, qx.v, MPFR_RNDN);
        for (std::size_t i = 0; i < 3; ++i) mpfr_mul(m[i].v, m[i].v, qx.v, MPFR_RNDN);
        std::array<MP, 4> z = m, F;
        std::array<MP, 16> J;
        mpfr_set_zero(z[3].v, 1);  // F at mu = 0 is u + v
        if (!evaluate_point(st, z, p, F, J)) return false;
        MP fn(p), nn(p);
        for (std::size_t i = 0; i < 3; ++i) {  // J[4i+3] = -n_i
            mpfr_fms(fn.v, F[i].v, J[4 * i + 3].v, fn.v, MPFR_RNDN);
            mpfr_neg(fn.v, fn.v, MPFR_RNDN);
            mpfr_fma(nn.v, J[4 * i + 3].v, J[4 * i + 3].v, nn.v, MPFR_RNDN);
        }
        mpfr_div(m[3].v, fn.v, nn.v, MPFR_RNDN);
        mpfr_set_zero(res.v, 1);
        for (std::size_t i = 0; i < 3; ++i) {
            mpfr_fma(t.v, m[3].v, J[4 * i + 3].v, F[i].v, MPFR_RNDN);  // u + v - mu n
            mpfr_fma(res.v, t.v, t.v, res.v, MPFR_RNDN);
        }
        return mpfr_number_p(res.v) != 0;
    }

    // Damped Newton in MPFR at precision p from the foot P of the frame: each step must
    // decrease the tangential residual; converged when the correction is below 2^-(p/2).
    bool mp_start(const LocalFrame& f, long pl) {
        const mpfr_prec_t p = static_cast<mpfr_prec_t>(pl);
        for (int which = 0; which < 2; ++which) {
            for (std::size_t i = 0; i < 4; ++i) mpfr_set_prec(m[i].v, p);
            if (which == 0) {
                for (std::size_t i = 0; i < 3; ++i) mpfr_set_d(m[i].v, f.P[i], MPFR_RNDN);
            } else {
                if (st.at_infinity) return false;
                // the point of [L, S] where q is least: t* = (c - b)/(a - 2b + c), clamped to [0, 1]
                mpq_class t = (st.cc - st.b) / (st.a - 2 * st.b + st.cc);
                if (sgn(t) < 0) t = 0;
                if (t > 1) t = 1;
                for (std::size_t i = 0; i < 3; ++i) {
                    const mpq_class x = st.sl[i] + t * (st.ss[i] - st.sl[i]);
                    mpfr_set_q(m[i].v, x.get_mpq_t(), MPFR_RNDN);
                }
            }
            if (mp_damped(pl)) return true;
        }
        return false;
    }

    bool mp_damped(long pl) {
        const mpfr_prec_t p = static_cast<mpfr_prec_t>(pl);
        MP res(p), rn(p);
        if (!project_ls(p, res)) return false;
        for (int iter = 0; iter < 400; ++iter) {
            std::array<MP, 4> F;
            std::array<MP, 16> J, Y;
            if (!evaluate_point(st, m, p, F, J) || !invert_point(J, p, Y)) return false;
            std::array<MP, 4> dz;
            long dexp = LONG_MIN / 2;
            for (std::size_t i = 0; i < 4; ++i) {
                mpfr_set_prec(dz[i].v, p);
                mpfr_set_zero(dz[i].v, 1);
                for (std::size_t k = 0; k < 4; ++k) mpfr_fms(dz[i].v, Y[4 * i + k].v, F[k].v, dz[i].v, MPFR_RNDN);
                mpfr_neg(dz[i].v, dz[i].v, MPFR_RNDN);  // -(Y F)_i
                if (i < 3 && !mpfr_zero_p(dz[i].v)) dexp = std::max(dexp, static_cast<long>(mpfr_get_exp(dz[i].v)));
            }
            if (dexp <= -pl / 2) return mpfr_sgn(m[3].v) > 0;
            const std::array<MP, 4> m0 = m;
            bool ok = false;
            for (int h = 0; h < 60 && !ok; ++h) {
                for (std::size_t i = 0; i < 3; ++i) {
                    mpfr_mul_2si(rn.v, dz[i].v, -h, MPFR_RNDN);
                    mpfr_add(m[i].v, m0[i].v, rn.v, MPFR_RNDN);
                }
                ok = project_ls(p, rn) && mpfr_less_p(rn.v, res.v);
                if (!ok) m = m0;
            }
            if (!ok) return false;
            res = rn;
        }
        return false;
    }

    // One Newton step at precision p; sets dexp to the exponent of max |correction|
    // (LONG_MIN / 2 for a zero correction).
    bool newton_step(mpfr_prec_t p, long& dexp) {
        for (std::size_t i = 0; i < 4; ++i) mpfr_prec_round(m[i].v, p, MPFR_RNDN);
        std::array<MP, 4> F;
        std::array<MP, 16> J, Y;
        if (!evaluate_point(st, m, p, F, J) || !invert_point(J, p, Y)) return false;
        Ylast = Y;  // an approximate inverse of J near m: Krawczyk's Y
        MpfrVar t(p), dl(p);
        std::array<MP, 4> mn = m;
        dexp = LONG_MIN / 2;
        for (std::size_t i = 0; i < 4; ++i) {
            mpfr_set_zero(dl, 1);
            for (std::size_t k = 0; k < 4; ++k) {
                mpfr_mul(t, Y[4 * i + k].v, F[k].v, MPFR_RNDN);
                mpfr_add(dl, dl, t, MPFR_RNDN);
            }
            mpfr_sub(mn[i].v, mn[i].v, dl, MPFR_RNDN);
            if (!mpfr_number_p(mn[i].v)) return false;
            if (!mpfr_zero_p(dl)) dexp = std::max(dexp, static_cast<long>(mpfr_get_exp(dl)));
        }
        m = mn;
        return true;
    }

    // Newton's method at precisions 128, 256, ..., p: at each precision, steps until the
    // correction is at the precision's floor or has not shrunk for 3 steps (at most 300 steps in all
    // levels together: near grazing the Jacobian is nearly singular, Newton's method converges
    // linearly until the iterate reaches the small quadratic basin).
    bool refine(long p) {
        int budget = 300;
        auto level = [&](long pk) {
            long best = LONG_MAX / 2, dexp = 0;
            int stalled = 0;
            bool quadratic = false;
            for (;;) {
                if (--budget < 0 || !newton_step(static_cast<mpfr_prec_t>(pk + 16), dexp)) return false;
                // One step after a correction below 2^-(pk/2) reaches the floor (quadratic regime).
                if (dexp <= -pk + 8 || quadratic) return true;
                if (dexp <= -pk / 2) quadratic = true;
                if (dexp < best) {
                    best = dexp;
                    stalled = 0;
                } else if (++stalled >= 3) {
                    return true;  // at this precision's floor
                }
            }
        };
        if (acc < 128) {  // from the double start: straight to p when p is small
            const long p0 = p <= 256 ? p : 128;
            if (!level(p0)) return false;
            acc = p0;
        }
        while (acc < p) {
            const long pk = std::min(p, 2 * acc);
            if (!level(pk)) return false;
            acc = pk;
        }
        return level(p);
    }

    bool krawczyk(long pl) {
        const mpfr_prec_t p = static_cast<mpfr_prec_t>(pl), pj = std::min<mpfr_prec_t>(p, 160);
        Vec4 zm = vec4(p), F = vec4(p);
        for (int i = 0; i < 4; ++i) zm[static_cast<std::size_t>(i)] = thin(m[static_cast<std::size_t>(i)].v, p);
        evaluate(st, zm, p, F, nullptr);
        // Y: the inverse Jacobian of the last Newton step (at m's predecessor; any real matrix
        // is valid in Krawczyk's test, a good one makes it succeed), rounded to pj.
        std::array<MP, 16> Y;
        for (std::size_t k = 0; k < 16; ++k) {
            mpfr_set_prec(Y[k].v, pj);
            mpfr_set(Y[k].v, Ylast[k].v, MPFR_RNDN);
        }
        // YF = Y F(m), intervals at p.
        Vec4 YF = vec4(p);
        for (int i = 0; i < 4; ++i) {
            Ival acc_i = konst(0, p);
            for (int k = 0; k < 4; ++k)
                acc_i = add(acc_i, mul(thin(Y[static_cast<std::size_t>(4 * i + k)].v, p), F[static_cast<std::size_t>(k)]));
            YF[static_cast<std::size_t>(i)] = acc_i;
        }
        std::array<MP, 4> r;
        MpfrVar t(64);
        for (int i = 0; i < 4; ++i) {
            auto& ri = r[static_cast<std::size_t>(i)];
            mpfr_set_prec(ri.v, 64);
            mag(YF[static_cast<std::size_t>(i)], ri.v);
            mpfr_mul_2ui(ri.v, ri.v, 2, MPFR_RNDU);
            long ex = mpfr_zero_p(m[static_cast<std::size_t>(i)].v) ? -4 : std::max(-4L, static_cast<long>(mpfr_get_exp(m[static_cast<std::size_t>(i)].v)));
            mpfr_set_si_2exp(t, 1, ex - pl + 12, MPFR_RNDU);
            mpfr_add(ri.v, ri.v, t, MPFR_RNDU);
        }
        for (int attempt = 0; attempt < 4; ++attempt) {
            if (attempt > 0)
                for (auto& ri : r) mpfr_mul_2ui(ri.v, ri.v, 8, MPFR_RNDU);
            // The box Z = m + [-r, r], at pj (rounded outward: a superset, still valid).
            Vec4 Z = vec4(pj);
            for (int i = 0; i < 4; ++i) {
                auto& zi = Z[static_cast<std::size_t>(i)];
                mpfr_sub(zi.lo, m[static_cast<std::size_t>(i)].v, r[static_cast<std::size_t>(i)].v, MPFR_RNDD);
                mpfr_add(zi.hi, m[static_cast<std::size_t>(i)].v, r[static_cast<std::size_t>(i)].v, MPFR_RNDU);
            }
            Vec4 FZ = vec4(pj);
            Mat4 JZ(pj);
            evaluate(st, Z, pj, FZ, &JZ);
            bool inside = true;
            std::array<Ival, 4> K{Ival(p), Ival(p), Ival(p), Ival(p)};
            for (int i = 0; i < 4 && inside; ++i) {
                // R_i = sum_j mag(I - Y J(Z))_ij r_j, rounded up.
                MpfrVar R(64), mg(64);
                mpfr_set_zero(R, 1);
                for (int j = 0; j < 4; ++j) {
                    Ival s = konst(i == j ? 1 : 0, pj);
                    for (int k = 0; k < 4; ++k)
                        s = sub(s, mul(thin(Y[static_cast<std::size_t>(4 * i + k)].v, pj), JZ(k, j)));
                    mag(s, mg);
                    mpfr_mul(mg, mg, r[static_cast<std::size_t>(j)].v, MPFR_RNDU);
                    mpfr_add(R, R, mg, MPFR_RNDU);
                }
                auto& Ki = K[static_cast<std::size_t>(i)];
                const auto& yf = YF[static_cast<std::size_t>(i)];
                // offsets: [-YF.hi - R, -YF.lo + R]
                MpfrVar olo(p), ohi(p), nr(64);
                mpfr_neg(olo, yf.hi, MPFR_RNDD);
                mpfr_sub(olo, olo, R, MPFR_RNDD);
                mpfr_neg(ohi, yf.lo, MPFR_RNDU);
                mpfr_add(ohi, ohi, R, MPFR_RNDU);
                mpfr_neg(nr, r[static_cast<std::size_t>(i)].v, MPFR_RNDN);  // exact
                if (!(mpfr_cmp(olo, nr) > 0 && mpfr_cmp(ohi, r[static_cast<std::size_t>(i)].v) < 0)) {
                    inside = false;
                    break;
                }
                mpfr_add(Ki.lo, m[static_cast<std::size_t>(i)].v, olo, MPFR_RNDD);
                mpfr_add(Ki.hi, m[static_cast<std::size_t>(i)].v, ohi, MPFR_RNDU);
            }
            if (!inside) continue;
            if (mpfr_sgn(K[3].lo) <= 0) return false;  // the multiplier must be proved positive
            for (int i = 0; i < 3; ++i) {
                Ival ni(p);
                mpfr_mul_2si(ni.lo, K[static_cast<std::size_t>(i)].lo, st.e, MPFR_RNDD);  // exact
                mpfr_mul_2si(ni.hi, K[static_cast<std::size_t>(i)].hi, st.e, MPFR_RNDU);
                assign(n[static_cast<std::size_t>(i)], add(of_q(st.c[static_cast<std::size_t>(i)], p), ni));
            }
            assign(mu, K[3]);
            done = pl;
            return true;
        }
        return false;
    }
};

Certifier::Certifier(const ExactSetup& st) : p_(new Impl(st)) {}
Certifier::~Certifier() = default;

namespace {

// Working precision rounded up to a multiple of 64 bits (at least 192), so that the
// rounding stage's first requests are served by one certificate.
long working_prec(long prec, long e) {
    const long p = std::max(192L, prec + std::max(0L, e) + 24);
    return (p + 63) / 64 * 64;
}

}  // namespace

bool Certifier::certify_from(const double hi[3], const double lo[3], double mu, long shift, long prec) {
    const long p = working_prec(prec, p_->st.e);
    if (p_->done >= p) return true;
    Impl& c = *p_;
    for (std::size_t i = 0; i < 4; ++i) mpfr_set_prec(c.m[i].v, static_cast<mpfr_prec_t>(p));
    for (std::size_t i = 0; i < 3; ++i) {
        mpfr_set_d(c.m[i].v, hi[i], MPFR_RNDN);  // exact
        mpfr_add_d(c.m[i].v, c.m[i].v, lo[i], MPFR_RNDN);
        mpfr_mul_2si(c.m[i].v, c.m[i].v, shift, MPFR_RNDN);
    }
    mpfr_set_d(c.m[3].v, mu, MPFR_RNDN);
    mpfr_mul_2si(c.m[3].v, c.m[3].v, shift, MPFR_RNDN);
    c.have_approx = true;
    c.acc = 96;  // about the double-double point's accuracy: certify() refines from here
    try {
        long dexp = 0;
        if (c.newton_step(static_cast<mpfr_prec_t>(p + 16), dexp) && c.krawczyk(p)) {
            c.acc = p;
            return true;
        }
    } catch (const KFail&) {
    }
    return certify(prec);
}

bool Certifier::certify(long prec) {
    const long p = working_prec(prec, p_->st.e);
    if (p_->done >= p) return true;
    try {
        if (!p_->start(p) || !p_->refine(p)) return false;
        return p_->krawczyk(p);
    } catch (const KFail&) {
        return false;
    }
}

void Certifier::get(int i, mpfr_t lo, mpfr_t hi) const {
    mpfr_set(lo, p_->n[static_cast<std::size_t>(i)].lo, MPFR_RNDD);
    mpfr_set(hi, p_->n[static_cast<std::size_t>(i)].hi, MPFR_RNDU);
}

void Certifier::multiplier(mpfr_t lo, mpfr_t hi) const {
    mpfr_set(lo, p_->mu.lo, MPFR_RNDD);
    mpfr_set(hi, p_->mu.hi, MPFR_RNDU);
}

long Certifier::certified_prec() const noexcept { return p_->done; }

}  // namespace alhazen::ellipsoid
