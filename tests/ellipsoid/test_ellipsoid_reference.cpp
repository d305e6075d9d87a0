// The ellipsoid solver against an independent reference that never forms the KKT system, and
// interval checks of its enclosures (docs/ellipsoid.md, "Tests").
//
// Reference: N minimises f(X) = |X - L| + |X - S| over the surface (docs/ellipsoid.md §1).
// Parametrise the surface by X(theta, phi) = (A_i cos phi cos theta, A_j cos phi sin theta,
// A_k sin phi) with the pole axis k chosen away from N (from a coarse grid), locate the global
// minimum on a 96 x 48 grid in double, then minimise by nested golden-section search in MPFR at
// 256 bits (outer over theta of the inner minimum over phi) until both brackets are below 2^-118.
// The argmin of a smooth minimum is determined to about the square root of the evaluation
// precision, ~2^-126 relative, so agreement to 2^-80 relative (far beyond double precision)
// checks the certified enclosures.  This is an independent numerical reference, not a proof.
// Interval checks (this suite's own MPFR intervals): with the enclosure box of N, q(N) - 1, the
// tangential part (u + v) x n of the reflection law and u.n - v.n contain 0, u.n > 0 (the light
// sees N), and every width is <= 2^-bits.
#define BOOST_TEST_MODULE ellipsoid_reference
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "alhazen/ellipsoid.hpp"
#include "support/exact_input.hpp"
#include "support/ellipsoid_enclosure.hpp"
#include "support/mpfr_interval.hpp"

using namespace alhazen;
using alhazen_test::Ival;
using alhazen_test::check_enclosure;
using alhazen_test::num;
using alhazen_test::qv;

namespace {

constexpr mpfr_prec_t P = 256;

struct RefProblem {
    std::array<mpq_class, 3> ax, s, l;  // semi-axes, S - C, L - C (or the unit direction d when inf)
    bool inf = false;                   // light at infinity: f(X) = -d.X + |X - S| (docs/ellipsoid.md §8)
};

class M {  // a point MPFR number at precision P (round to nearest)
public:
    M() { mpfr_init2(v, P); mpfr_set_zero(v, 1); }
    M(const M& o) { mpfr_init2(v, P); mpfr_set(v, o.v, MPFR_RNDN); }
    M& operator=(const M& o) { mpfr_set(v, o.v, MPFR_RNDN); return *this; }
    ~M() { mpfr_clear(v); }
    mpfr_t v;
};

struct Param {
    int i, j, k;
    std::array<M, 3> A, s, l;
    bool inf = false;
};

// f at (theta, phi) given cos/sin of theta.
void f_at(const Param& p, const M& ct, const M& st, const M& phi, M& out) {
    M cp, sp, x[3], t, acc1, acc2;
    mpfr_sin_cos(sp.v, cp.v, phi.v, MPFR_RNDN);
    mpfr_mul(t.v, cp.v, ct.v, MPFR_RNDN);
    mpfr_mul(x[p.i].v, p.A[p.i].v, t.v, MPFR_RNDN);
    mpfr_mul(t.v, cp.v, st.v, MPFR_RNDN);
    mpfr_mul(x[p.j].v, p.A[p.j].v, t.v, MPFR_RNDN);
    mpfr_mul(x[p.k].v, p.A[p.k].v, sp.v, MPFR_RNDN);
    for (int c = 0; c < 3; ++c) {
        if (p.inf) {
            mpfr_mul(t.v, x[c].v, p.l[c].v, MPFR_RNDN);
            mpfr_sub(acc1.v, acc1.v, t.v, MPFR_RNDN);
        } else {
            mpfr_sub(t.v, x[c].v, p.l[c].v, MPFR_RNDN);
            mpfr_fma(acc1.v, t.v, t.v, acc1.v, MPFR_RNDN);
        }
        mpfr_sub(t.v, x[c].v, p.s[c].v, MPFR_RNDN);
        mpfr_fma(acc2.v, t.v, t.v, acc2.v, MPFR_RNDN);
    }
    if (!p.inf) mpfr_sqrt(acc1.v, acc1.v, MPFR_RNDN);
    mpfr_sqrt(acc2.v, acc2.v, MPFR_RNDN);
    mpfr_add(out.v, acc1.v, acc2.v, MPFR_RNDN);
}

double f_double(const RefProblem& r, int i, int j, int k, double th, double ph, std::array<double, 3>& x) {
    x[i] = r.ax[i].get_d() * std::cos(ph) * std::cos(th);
    x[j] = r.ax[j].get_d() * std::cos(ph) * std::sin(th);
    x[k] = r.ax[k].get_d() * std::sin(ph);
    double a = 0, b = 0;
    for (int c = 0; c < 3; ++c) {
        a += r.inf ? -x[c] * r.l[c].get_d() : (x[c] - r.l[c].get_d()) * (x[c] - r.l[c].get_d());
        b += (x[c] - r.s[c].get_d()) * (x[c] - r.s[c].get_d());
    }
    return (r.inf ? a : std::sqrt(a)) + std::sqrt(b);
}

// Golden-section minimisation of g over [lo, hi] to width < 2^-118; returns the argmin.
template <class G>
void golden(G&& g, M lo, M hi, M& arg, M& val) {
    M invphi, a, b, fa, fb, w, eps;
    mpfr_sqrt_ui(invphi.v, 5, MPFR_RNDN);
    mpfr_sub_ui(invphi.v, invphi.v, 1, MPFR_RNDN);
    mpfr_div_2ui(invphi.v, invphi.v, 1, MPFR_RNDN);  // (sqrt 5 - 1)/2
    auto interior = [&](M& pnt, bool left) {
        mpfr_sub(w.v, hi.v, lo.v, MPFR_RNDN);
        mpfr_mul(w.v, w.v, invphi.v, MPFR_RNDN);
        if (left)
            mpfr_sub(pnt.v, hi.v, w.v, MPFR_RNDN);
        else
            mpfr_add(pnt.v, lo.v, w.v, MPFR_RNDN);
    };
    interior(a, true);
    interior(b, false);
    g(a, fa);
    g(b, fb);
    for (int it = 0; it < 400; ++it) {
        mpfr_sub(w.v, hi.v, lo.v, MPFR_RNDN);
        if (mpfr_cmp_si_2exp(w.v, 1, -118) < 0) break;
        if (mpfr_cmp(fa.v, fb.v) < 0) {
            hi = b;
            b = a;
            fb = fa;
            interior(a, true);
            g(a, fa);
        } else {
            lo = a;
            a = b;
            fa = fb;
            interior(b, false);
            g(b, fb);
        }
    }
    arg = mpfr_cmp(fa.v, fb.v) < 0 ? a : b;
    val = mpfr_cmp(fa.v, fb.v) < 0 ? fa : fb;
}

// The reference minimiser, relative to the centre.
std::array<M, 3> reference(const RefProblem& r) {
    // Coarse grid: pole axis z first, then the axis where |X_k|/A_k is smallest at the best point.
    int k = 2;
    double bt = 0, bp = 0;
    for (int pass = 0; pass < 2; ++pass) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        double best = INFINITY;
        std::array<double, 3> x{};
        for (int a = 0; a < 96; ++a)
            for (int b = 1; b < 48; ++b) {
                const double th = -M_PI + 2 * M_PI * a / 96, ph = -M_PI / 2 + M_PI * b / 48;
                const double v = f_double(r, i, j, k, th, ph, x);
                if (v < best) {
                    best = v;
                    bt = th;
                    bp = ph;
                }
            }
        if (pass == 1) break;
        f_double(r, i, j, k, bt, bp, x);
        int kk = 0;
        double m = INFINITY;
        for (int c = 0; c < 3; ++c)
            if (std::fabs(x[c] / r.ax[c].get_d()) < m) {
                m = std::fabs(x[c] / r.ax[c].get_d());
                kk = c;
            }
        k = kk;
    }
    Param p;
    p.inf = r.inf;
    p.k = k;
    p.i = (k + 1) % 3;
    p.j = (k + 2) % 3;
    for (int c = 0; c < 3; ++c) {
        mpfr_set_q(p.A[c].v, r.ax[c].get_mpq_t(), MPFR_RNDN);
        mpfr_set_q(p.s[c].v, r.s[c].get_mpq_t(), MPFR_RNDN);
        mpfr_set_q(p.l[c].v, r.l[c].get_mpq_t(), MPFR_RNDN);
    }
    const double dt = 2 * 2 * M_PI / 96, dp = 2 * M_PI / 48;
    M tlo, thi, plo, phi_hi;
    mpfr_set_d(tlo.v, bt - dt, MPFR_RNDN);
    mpfr_set_d(thi.v, bt + dt, MPFR_RNDN);
    mpfr_set_d(plo.v, bp - dp, MPFR_RNDN);
    mpfr_set_d(phi_hi.v, bp + dp, MPFR_RNDN);
    M best_phi;
    auto outer = [&](const M& th, M& val) {
        M ct, st, arg;
        mpfr_sin_cos(st.v, ct.v, th.v, MPFR_RNDN);
        golden([&](const M& ph, M& v) { f_at(p, ct, st, ph, v); }, plo, phi_hi, arg, val);
        best_phi = arg;
    };
    M th, val;
    golden(outer, tlo, thi, th, val);
    M dummy;
    outer(th, dummy);  // best_phi for the final theta
    M ct, st, cp, sp, t;
    mpfr_sin_cos(st.v, ct.v, th.v, MPFR_RNDN);
    mpfr_sin_cos(sp.v, cp.v, best_phi.v, MPFR_RNDN);
    std::array<M, 3> x;
    mpfr_mul(t.v, cp.v, ct.v, MPFR_RNDN);
    mpfr_mul(x[p.i].v, p.A[p.i].v, t.v, MPFR_RNDN);
    mpfr_mul(t.v, cp.v, st.v, MPFR_RNDN);
    mpfr_mul(x[p.j].v, p.A[p.j].v, t.v, MPFR_RNDN);
    mpfr_mul(x[p.k].v, p.A[p.k].v, sp.v, MPFR_RNDN);
    return x;
}

EllipsoidQuery make(const std::array<std::string, 12>& f) {
    EllipsoidQuery q;
    for (int i = 0; i < 3; ++i) {
        q.s[i] = num(f[i]);
        q.l[i] = num(f[3 + i]);
        q.center[i] = num(f[6 + i]);
        q.axes[i] = num(f[9 + i]);
    }
    return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(reference_and_enclosures) {
    // GNSS geometry on WGS84 (the datum's exact b), and triaxial bodies off the origin.
    Point w;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", w));
    const std::string b = w[2].exact_text();
    const std::vector<std::array<std::string, 12>> cases = {
        // LEO receiver ~500 km above (40N, 10E); GPS transmitter ~20200 km up at (55N, 20W).
        {"5.18881e6", "9.14927e5", "4.42109e6", "1.43214e7", "-5.21256e6", "2.17657e7", "0", "0", "0", "6378137", "6378137", b},
        // aircraft ~13 km up and a receiver ~1.2 km up, same place and transmitter.
        {"4.81462e6", "8.48948e5", "4.10227e6", "1.43214e7", "-5.21256e6", "2.17657e7", "0", "0", "0", "6378137", "6378137", b},
        {"4.80595e6", "8.47418e5", "4.09488e6", "1.43214e7", "-5.21256e6", "2.17657e7", "0", "0", "0", "6378137", "6378137", b},
        // southern hemisphere (30S, 100E), ~20 km up; transmitter at (10S, 120E).
        {"-9.60953e5", "5.44983e6", "-3.195e6", "-1.30837e7", "2.26616e7", "-4.61401e6", "0", "0", "0", "6378137", "6378137", b},
        // triaxial, off-centre.
        {"4", "1", "2", "-1", "5", "3", "1/2", "-1/4", "1/8", "3", "2", "1"},
        {"0.3", "-4", "7", "2.5", "1", "-6", "0", "0", "0", "1", "2", "5"},
        // near grazing (the hand case of test_ellipsoid.cpp with S lifted by 1/100), and far away.
        {"19/5", "0.61", "0.01", "-1/5", "13/5", "0", "0", "0", "0", "3", "2", "1"},
        {"1e4", "2e4", "-3e3", "-5e3", "7e3", "9e3", "0", "0", "0", "3", "2", "1"},
    };
    int agreed = 0;
    for (std::size_t c = 0; c < cases.size(); ++c) {
        BOOST_TEST_CONTEXT("case " << c) {
            const EllipsoidQuery q = make(cases[c]);
            SolveOptions o;
            o.bits = 100;
            const Result r = solve_ellipsoid(q, Path::certified, o);
            BOOST_REQUIRE(int(r.classification.status) == int(Status::reflects));
            check_enclosure(q, r, o.bits);
            RefProblem rp;
            mpq_class scale(0);
            for (int i = 0; i < 3; ++i) {
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                rp.ax[i] = alhazen_test::to_q(q.axes[i]);
                rp.s[i] = alhazen_test::to_q(q.s[i]) - ctr;
                rp.l[i] = alhazen_test::to_q(q.l[i]) - ctr;
                if (rp.ax[i] > scale) scale = rp.ax[i];
            }
            const std::array<M, 3> x = reference(rp);
            bool ok = true;
            for (int i = 0; i < 3; ++i) {
                // |ref - enclosure| <= 2^-80 scale.
                M lo, hi, d, tol;
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                const mpq_class elo = qv(r.enclosure[i].lo) - ctr, ehi = qv(r.enclosure[i].hi) - ctr;
                mpfr_set_q(lo.v, elo.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(hi.v, ehi.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(tol.v, scale.get_mpq_t(), MPFR_RNDN);
                mpfr_div_2ui(tol.v, tol.v, 80, MPFR_RNDN);
                mpfr_sub(d.v, lo.v, x[i].v, MPFR_RNDN);
                const bool below = mpfr_cmp(d.v, tol.v) > 0;
                mpfr_sub(d.v, x[i].v, hi.v, MPFR_RNDN);
                const bool above = mpfr_cmp(d.v, tol.v) > 0;
                BOOST_TEST(!(below || above), "N_" << i << " disagrees with the reference");
                ok = ok && !below && !above;
                // The fast path agrees to about double precision.
            }
            // The fast path: about double precision on the GNSS and generic cases; near grazing
            // (case 6) the problem is ill-conditioned and only 1e-9 relative is asserted.
            const FastResult f = solve_ellipsoid_fast(q);
            const double ftol = (c == 6 ? 1e-9 : 4e-15) * scale.get_d();
            for (int i = 0; i < 3; ++i) BOOST_TEST(std::fabs(f.n[i] - r.n[i]) <= ftol, "fast N_" << i);
            agreed += ok;
        }
    }
    std::printf("reference (nested golden section, 256 bits): %d of %zu cases agree to 2^-80 relative\n", agreed,
                cases.size());
}

BOOST_AUTO_TEST_CASE(widths_up_to_10000_bits) {
    const EllipsoidQuery q = make({"4", "1", "2", "-1", "5", "3", "1/2", "-1/4", "1/8", "3", "2", "1"});
    SolveOptions o;
    Result prev;
    for (int bits : {1, 53, 300, 10000}) {
        o.bits = bits;
        const Result r = solve_ellipsoid(q, Path::certified, o);
        check_enclosure(q, r, bits);
        if (bits > 1)
            for (int i = 0; i < 3; ++i) BOOST_TEST(r.n[i] == prev.n[i]);  // the rounded N does not depend on bits
        prev = r;
    }
}

// A light at infinity (docs/ellipsoid.md §8): the certified N against the reference minimising
// -d.X + |X - S|, and against the closed form on the unit sphere: S = (2, 0, 0), light from +y:
// N = (c, sqrt(1 - c^2), 0) with c = (1 + sqrt 33)/8 (the reflection law reduces to
// cos t = 2 cos 2t, i.e. 4c^2 - c - 2 = 0).
BOOST_AUTO_TEST_CASE(light_at_infinity) {
    {
        EllipsoidQuery q = make({"2", "0", "0", "0", "1", "0", "0", "0", "0", "1", "1", "1"});
        q.l_is_direction = true;
        const Result r = solve_ellipsoid(q);
        BOOST_REQUIRE(int(r.classification.status) == int(Status::reflects));
        mpfr_t c, s;
        mpfr_inits2(200, c, s, static_cast<mpfr_ptr>(nullptr));
        mpfr_sqrt_ui(c, 33, MPFR_RNDN);
        mpfr_add_ui(c, c, 1, MPFR_RNDN);
        mpfr_div_ui(c, c, 8, MPFR_RNDN);
        mpfr_sqr(s, c, MPFR_RNDN);
        mpfr_ui_sub(s, 1, s, MPFR_RNDN);
        mpfr_sqrt(s, s, MPFR_RNDN);
        BOOST_TEST(r.n[0] == mpfr_get_d(c, MPFR_RNDN));
        BOOST_TEST(r.n[1] == mpfr_get_d(s, MPFR_RNDN));
        BOOST_TEST(r.n[2] == 0.0);
        mpfr_clears(c, s, static_cast<mpfr_ptr>(nullptr));
        // The limit: a light at 10^12 along +y moves N by about 10^-12.
        const Result far = solve_ellipsoid(make({"2", "0", "0", "0", "1e12", "0", "0", "0", "0", "1", "1", "1"}));
        BOOST_TEST(std::fabs(far.n[0] - r.n[0]) < 1e-10);
    }
    // WGS84 glint: a receiver ~500 km up, the sun from (1, 0.3, 0.8); and a triaxial body.
    Point w;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", w));
    const std::vector<std::array<std::string, 12>> cases = {
        {"5.18881e6", "9.14927e5", "4.42109e6", "1", "0.3", "0.8", "0", "0", "0", "6378137", "6378137", w[2].exact_text()},
        {"4", "1", "2", "-1", "2", "0.5", "1/2", "-1/4", "1/8", "3", "2", "1"},
    };
    for (std::size_t c = 0; c < cases.size(); ++c) {
        BOOST_TEST_CONTEXT("infinity case " << c) {
            EllipsoidQuery q = make(cases[c]);
            q.l_is_direction = true;
            SolveOptions o;
            o.bits = 100;
            const Result r = solve_ellipsoid(q, Path::certified, o);
            BOOST_REQUIRE(int(r.classification.status) == int(Status::reflects));
            RefProblem rp;
            rp.inf = true;
            mpq_class scale(0), dn(0);
            for (int i = 0; i < 3; ++i) {
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                rp.ax[i] = alhazen_test::to_q(q.axes[i]);
                rp.s[i] = alhazen_test::to_q(q.s[i]) - ctr;
                if (rp.ax[i] > scale) scale = rp.ax[i];
            }
            double d2 = 0;
            for (int i = 0; i < 3; ++i) d2 += alhazen_test::to_q(q.l[i]).get_d() * alhazen_test::to_q(q.l[i]).get_d();
            // The unit direction to 256 bits (the reference only needs it to its own precision).
            for (int i = 0; i < 3; ++i) {
                mpfr_t t;
                mpfr_init2(t, 256);
                mpfr_set_q(t, alhazen_test::to_q(q.l[i]).get_mpq_t(), MPFR_RNDN);
                mpfr_t n2;
                mpfr_init2(n2, 256);
                mpfr_set_zero(n2, 1);
                for (int k = 0; k < 3; ++k) {
                    mpfr_t lk;
                    mpfr_init2(lk, 256);
                    mpfr_set_q(lk, alhazen_test::to_q(q.l[k]).get_mpq_t(), MPFR_RNDN);
                    mpfr_fma(n2, lk, lk, n2, MPFR_RNDN);
                    mpfr_clear(lk);
                }
                mpfr_sqrt(n2, n2, MPFR_RNDN);
                mpfr_div(t, t, n2, MPFR_RNDN);
                mpfr_get_q(rp.l[static_cast<std::size_t>(i)].get_mpq_t(), t);
                mpfr_clear(t);
                mpfr_clear(n2);
            }
            (void)d2;
            const std::array<M, 3> x = reference(rp);
            for (int i = 0; i < 3; ++i) {
                M lo, hi, d, tol;
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                const mpq_class elo = qv(r.enclosure[i].lo) - ctr, ehi = qv(r.enclosure[i].hi) - ctr;
                mpfr_set_q(lo.v, elo.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(hi.v, ehi.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(tol.v, scale.get_mpq_t(), MPFR_RNDN);
                mpfr_div_2ui(tol.v, tol.v, 80, MPFR_RNDN);
                mpfr_sub(d.v, lo.v, x[i].v, MPFR_RNDN);
                const bool below = mpfr_cmp(d.v, tol.v) > 0;
                mpfr_sub(d.v, x[i].v, hi.v, MPFR_RNDN);
                const bool above = mpfr_cmp(d.v, tol.v) > 0;
                BOOST_TEST(!(below || above), "N_" << i << " disagrees with the reference");
            }
        }
    }
    // Classification at infinity: shadowed behind the body, grazing exactly (N = (0, 1, 0)), no
    // light for the zero direction.
    {
        EllipsoidQuery q = make({"2", "0", "0", "-1", "0", "0", "0", "0", "0", "1", "1", "1"});
        q.l_is_direction = true;
        BOOST_TEST(int(classify_ellipsoid(q).status) == int(Status::shadowed));
        q = make({"2", "1", "0", "-1", "0", "0", "0", "0", "0", "1", "1", "1"});
        q.l_is_direction = true;
        const Result g = solve_ellipsoid(q);
        BOOST_TEST(g.classification.flags.has(Flag::grazing));
        BOOST_TEST(g.n_exact);
        BOOST_TEST(g.n[1] == 1.0);
        q.l = {Number(0.0), Number(0.0), Number(0.0)};
        BOOST_TEST(classify_ellipsoid(q).flags.has(Flag::light_not_outside));
    }
}
