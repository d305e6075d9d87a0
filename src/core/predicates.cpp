// alhazen core — exact classification (see predicates.hpp for the
// derivation, the flag definitions, and the method for pole and
// multiple_root: exact selection in a quadratic field, no root isolation).
#include "core/predicates.hpp"

#include <stdexcept>

#include "alhazen/alhazen.hpp"
#include "core/resources.hpp"

namespace alhazen::core {

namespace {

// Collapses Q(sqrt d) to Q when d is a rational square (see exact_number.hpp).
void collapse(mpq_class& d, Quad& x, Quad& y) {
    mpq_class root;
    if (sgn(d) != 0 && rational_sqrt(d, root)) {
        x = Quad(x.p + x.q * root);
        y = Quad(y.p + y.q * root);
        d = 0;
    }
    if (sgn(d) == 0) {
        x.q = 0;
        y.q = 0;
    }
}

// Applies the selection rule of Theorem 2 to the root y of r (den(y) != 0):
// y >= 0, x = xnum/den > 0, N.L - 1 = u/den >= 0, N.S - 1 = w/den >= 0.
// Returns false for den(y) == 0 (the pole, handled separately).
bool select_at(const Invariants& v, const Quad& y, const mpq_class& d, Quad& x_out) {
    const mpq_class &a = v.a, &b = v.b, &c = v.c;
    Quad y2 = quad_mul(y, y, d);
    Quad den = quad_add(Quad(mpq_class(1)), quad_scale(y, 2 * b));
    int sd = quad_sign(den, d);
    if (sd == 0) return false;
    if (quad_sign(y, d) < 0) return false;
    Quad xnum = quad_add(quad_add(Quad(mpq_class(1)), y), quad_scale(y2, -2 * c));
    if (quad_sign(xnum, d) * sd <= 0) return false;
    Quad u = quad_add(Quad(b - 1), quad_scale(y, c - b));
    if (quad_sign(u, d) * sd < 0) return false;
    Quad w = quad_add(quad_add(Quad(a - 1), quad_scale(y, a - b)), quad_scale(y2, -2 * (a * c - b * b)));
    if (quad_sign(w, d) * sd < 0) return false;
    x_out = quad_div(xnum, den, d);
    return true;
}

// The pole family (docs/derivation.md §3.1).  Returns true when the solution
// is at y0 = -1/(2b), with x, y in Q(sqrt d).
bool pole_solution(Invariants& v, mpq_class& d, Quad& x, Quad& y) {
    // c = 2b^2 - b  <=>  K R^2 = 2B^2 - B R^2 (times R^4), with b < 0.
    if (sgn(v.Bz) >= 0 || v.Kz * v.R2z != 2 * v.Bz * v.Bz - v.Bz * v.R2z) return false;
    normalize(v);
    const mpq_class &a = v.a, &b = v.b, &c = v.c;
    mpq_class y0 = -1 / (2 * b);
    mpq_class D = 1 - 4 * a * (c * y0 * y0 - 1);
    if (sgn(D) < 0) return false;
    int found = 0;
    for (int sigma : {1, -1}) {
        mpq_class dd = D;
        Quad xx(1 / (2 * a), mpq_class(sigma) / (2 * a)), yy(y0);
        collapse(dd, xx, yy);
        if (quad_sign(xx, dd) <= 0) continue;
        Quad nl = quad_add(quad_scale(xx, b), Quad(c * y0 - 1));
        if (quad_sign(nl, dd) < 0) continue;
        Quad ns = quad_add(quad_scale(xx, a), Quad(y0 * b - 1));
        if (quad_sign(ns, dd) < 0) continue;
        if (found++) {
            if (quad_sign(quad_sub(xx, x), dd) != 0)
                throw std::logic_error("two pole candidates pass the selection rule");
            continue;  // D = 0: both signs give the same point
        }
        d = dd;
        x = xx;
        y = yy;
    }
    return found > 0;
}

// Primes for the modular square-free certificate.
constexpr unsigned long sqf_primes[] = {2147483647ul, 2147483629ul, 2147483587ul, 2147483579ul};

// Repeated roots of r (docs/derivation.md §3.3).  Sets g = gcd(r, r') and
// returns true when the solution is one of them (not the pole).
bool repeated_solution(Invariants& v, const ZPoly& rz, bool& squarefree, QPoly& g, mpq_class& d, Quad& x, Quad& y) {
    squarefree = true;
    g = {mpq_class(1)};
    for (unsigned long p : sqf_primes)
        if (squarefree_mod(rz, p)) return false;
    normalize(v);
    QPoly r = to_qpoly(rz);
    g = gcd(r, derivative(r));
    if (degree(g) <= 0) {
        g = {mpq_class(1)};
        return false;
    }
    squarefree = false;
    QPoly h = squarefree_part(g);
    if (degree(h) > 2) throw std::logic_error("square-free part of gcd(r, r') has degree > 2");
    int found = 0;
    auto consider = [&](mpq_class dd, Quad yy) {
        Quad xx;
        collapse(dd, xx, yy);
        if (!select_at(v, yy, dd, xx)) return;
        if (found++) throw std::logic_error("two repeated roots pass the selection rule");
        d = dd;
        x = xx;
        y = yy;
    };
    if (degree(h) == 1) {
        consider(mpq_class(0), Quad(-h[0] / h[1]));
    } else {
        mpq_class delta = h[1] * h[1] - 4 * h[2] * h[0];
        if (sgn(delta) >= 0) {
            mpq_class half = 1 / (2 * h[2]);
            consider(delta, Quad(-h[1] * half, half));
            consider(delta, Quad(-h[1] * half, -half));
        }
    }
    return found > 0;
}

}  // namespace

Invariants make_invariants(const Query& q) {
    Invariants v;
    for (int i = 0; i < 3; ++i) {
        v.ctr[i] = to_mpq(q.center[i]);
        v.s[i] = to_mpq(q.s[i]) - v.ctr[i];
        v.l[i] = to_mpq(q.l[i]) - v.ctr[i];
    }
    v.R = to_mpq(q.radius);
    mpz_class D = v.R.get_den();
    for (int i = 0; i < 3; ++i) {
        mpz_lcm(D.get_mpz_t(), D.get_mpz_t(), v.s[i].get_den_mpz_t());
        mpz_lcm(D.get_mpz_t(), D.get_mpz_t(), v.l[i].get_den_mpz_t());
    }
    auto scaled = [&D](const mpq_class& x) {
        mpz_class t;
        mpz_divexact(t.get_mpz_t(), D.get_mpz_t(), x.get_den_mpz_t());
        return mpz_class(t * x.get_num());
    };
    for (int i = 0; i < 3; ++i) {
        v.sz[i] = scaled(v.s[i]);
        v.lz[i] = scaled(v.l[i]);
    }
    v.Rz = scaled(v.R);
    v.R2z = v.Rz * v.Rz;
    v.Az = v.sz[0] * v.sz[0] + v.sz[1] * v.sz[1] + v.sz[2] * v.sz[2];
    v.Bz = v.sz[0] * v.lz[0] + v.sz[1] * v.lz[1] + v.sz[2] * v.lz[2];
    v.Kz = v.lz[0] * v.lz[0] + v.lz[1] * v.lz[1] + v.lz[2] * v.lz[2];
    return v;
}

void normalize(Invariants& v) {
    if (v.normalized || sgn(v.R2z) == 0) return;
    v.a = mpq_class(v.Az, v.R2z);
    v.b = mpq_class(v.Bz, v.R2z);
    v.c = mpq_class(v.Kz, v.R2z);
    v.a.canonicalize();
    v.b.canonicalize();
    v.c.canonicalize();
    v.normalized = true;
}

ZPoly quartic_rz(const Invariants& v) {
    const mpz_class &A = v.Az, &B = v.Bz, &K = v.Kz, &R2 = v.R2z;
    mpz_class g = A * K - B * B, R4 = R2 * R2;
    QPoly r = {mpq_class(R4 * (A - R2)), mpq_class(2 * R4 * (A - B)),
               mpq_class(R2 * (R2 * (A + 2 * B + K) - 4 * A * K)), mpq_class(-4 * R2 * g), mpq_class(4 * K * g)};
    return primitive(r);
}

ExactClassification classify_detail(const Query& q) {
    RecordBudget budget;  // resource limits of one record (resources.hpp); nested in solve's
    ExactClassification e;
    e.inv = make_invariants(q);
    Invariants& v = e.inv;
    Flags& f = e.cls.flags;
    const mpz_class &A = v.Az, &B = v.Bz, &K = v.Kz, &R2 = v.R2z;
    const bool bad = sgn(v.R) <= 0, lno = cmp(K, R2) <= 0, rin = cmp(A, R2) < 0;
    if (lno) f.set(Flag::light_not_outside);
    if (rin) f.set(Flag::receiver_inside);
    if (bad) f.set(Flag::bad_radius);
    if (A == R2) f.set(Flag::receiver_on_sphere);
    if (v.s == v.l) f.set(Flag::receiver_at_light);
    const auto &s = v.sz, &l = v.lz;
    const bool cross0 = s[1] * l[2] == s[2] * l[1] && s[2] * l[0] == s[0] * l[2] && s[0] * l[1] == s[1] * l[0];
    const bool par = cross0 && sgn(B) > 0;
    if (par) f.set(Flag::parallel);
    if (cross0 && sgn(B) < 0) f.set(Flag::antiparallel);
    if (bad || lno || rin) {
        e.cls.status = Status::invalid;
        return e;
    }
    const mpz_class am = A - R2, bm = B - R2, km = K - R2;
    const int G = cmp(am * km, bm * bm);  // sign of G R^4
    const bool b_lt_a = cmp(B, A) < 0, b_lt_c = cmp(B, K) < 0;
    if (b_lt_a && b_lt_c && G < 0) {
        e.cls.status = Status::shadowed;
        return e;
    }
    e.cls.status = Status::reflects;
    const bool grazing = cmp(B, A) <= 0 && b_lt_c && G == 0;
    if (grazing) f.set(Flag::grazing);
    if (par) {
        // N = C + l/sqrt(c) = C + (R/sqrt K) l = C + (Rz/Kz) sqrt(Kz) l (D-scaled).
        e.kind = SolutionKind::parallel;
        e.d = mpq_class(K);
        e.x = Quad();
        e.y = Quad(mpq_class(0), mpq_class(v.Rz, K));
        e.y.q.canonicalize();
        collapse(e.d, e.x, e.y);
        return e;
    }
    e.rz = quartic_rz(v);
    mpq_class dp, dr;
    Quad xp, yp, xr, yr;
    const bool pole = pole_solution(v, dp, xp, yp);
    const bool rep = repeated_solution(v, e.rz, e.squarefree, e.g, dr, xr, yr);
    if (pole) {
        f.set(Flag::pole);
        f.set(Flag::multiple_root);
    }
    if (rep) {
        if (pole) throw std::logic_error("pole and another repeated root both pass the selection rule");
        f.set(Flag::multiple_root);
    }
    if (A == R2) {
        e.kind = SolutionKind::on_sphere;
        e.d = 0;
        e.x = Quad(mpq_class(1));
        e.y = Quad();
    } else if (grazing) {
        mpq_class t(K - B, A - 2 * B + K);
        t.canonicalize();
        e.kind = SolutionKind::grazing;
        e.d = 0;
        e.x = Quad(t);
        e.y = Quad(1 - t);
    } else if (pole) {
        e.kind = SolutionKind::pole;
        e.d = dp;
        e.x = xp;
        e.y = yp;
    } else if (rep) {
        e.kind = SolutionKind::repeated;
        e.d = dr;
        e.x = xr;
        e.y = yr;
    } else {
        e.kind = SolutionKind::simple;
    }
    return e;
}

}  // namespace alhazen::core

namespace alhazen {

Classification classify(const Query& q) { return core::classify_detail(q).cls; }

}  // namespace alhazen
