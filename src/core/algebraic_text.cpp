// alhazen core — the algebraic description of a solution as text (the
// --algebraic output): the kind, the integer factor of r (or the minimal
// polynomial of y* in Q(sqrt d)) with an isolating interval of y*, and x
// as a formula in y.
// Degenerate cases: a rational y* is written with its linear factor and
// lo == hi; y* in a quadratic field gets its minimal polynomial and a
// certified interval (quad_interval); parallel input, S on the sphere, the
// pole and grazing get their own formula for x.
#include "core/algebraic_text.hpp"

#include <string>
#include <vector>

#include "core/exact_number.hpp"
#include "core/interval.hpp"

namespace alhazen::core {

namespace {

// The coefficients of f in decimal, constant term first.
std::vector<std::string> coefficient_texts(const ZPoly& f) {
    std::vector<std::string> out;
    for (const auto& c : f) out.push_back(c.get_str(10));
    return out;
}

// Certified isolating interval of y = p + q sqrt(d) (q != 0, d not a
// square) for its minimal polynomial m(y) = (y - p)^2 - q^2 d.
void quad_interval(const Quad& y, const mpq_class& d, ZPoly& m, mpq_class& lo, mpq_class& hi) {
    QPoly mq = {y.p * y.p - y.q * y.q * d, -2 * y.p, mpq_class(1)};
    m = primitive(mq);
    for (mpfr_prec_t p = 64;; p *= 2) {
        Ival s(p), a(p), b(p), r(p);
        iv_set(s, d);
        iv_sqrt(s, s);
        iv_set(b, y.q);
        iv_set(a, y.p);
        iv_mul(r, b, s);
        iv_add(r, r, a);
        mpfr_get_q(lo.get_mpq_t(), r.lo);
        mpfr_get_q(hi.get_mpq_t(), r.hi);
        if (sign_at(m, lo) * sign_at(m, hi) < 0) return;
    }
}

}  // namespace

void fill_algebraic(ExactSolution& sol, AlgebraicDescription& ad) {
    const ExactClassification& ec = sol.ec;
    normalize(sol.ec.inv);
    const Invariants& v = ec.inv;
    const std::string bc = ", b = " + rational_text(v.b) + ", c = " + rational_text(v.c);
    const std::string xform = "x = (1 + y - 2*c*y^2)/(1 + 2*b*y)" + bc;
    auto rational_y = [&](const mpq_class& yv) {
        ZPoly lin = primitive(QPoly{-yv, mpq_class(1)});
        ad.factor = coefficient_texts(lin);
        ad.lo = ad.hi = rational_text(yv);
    };
    auto field_y = [&]() {
        if (sgn(ec.d) == 0 || sgn(ec.y.q) == 0) {
            rational_y(ec.y.p);
            return;
        }
        ZPoly m;
        mpq_class lo, hi;
        quad_interval(ec.y, ec.d, m, lo, hi);
        ad.factor = coefficient_texts(m);
        ad.lo = rational_text(lo);
        ad.hi = rational_text(hi);
    };
    switch (ec.kind) {
        case SolutionKind::parallel:
            ad.kind = "parallel";
            field_y();
            ad.x_expression = "x = 0, y = 1/sqrt(c), c = " + rational_text(v.c);
            break;
        case SolutionKind::on_sphere:
            ad.kind = "receiver_on_sphere";
            rational_y(mpq_class(0));
            ad.x_expression = "x = 1, y = 0 (N = S)";
            break;
        case SolutionKind::pole: {
            ad.kind = "pole";
            rational_y(ec.y.p);
            mpq_class a2 = 2 * v.a;
            ad.x_expression = "x = " + rational_text(ec.x.p) + " + (" + rational_text(ec.x.q) + ")*sqrt(" +
                              rational_text(ec.d) + ") (root of a*x^2 - x + (c*y^2 - 1) = 0, a = " +
                              rational_text(v.a) + bc + ")";
            break;
        }
        case SolutionKind::grazing:
            ad.kind = "quartic_factor";
            field_y();
            ad.x_expression = "x = 1 - y (grazing: N is the tangency point)";
            break;
        default:
            ad.kind = "quartic_factor";
            if (sol.algebraic) {
                ad.factor = coefficient_texts(sol.root.f);
                ad.lo = rational_text(sol.root.lo);
                ad.hi = rational_text(sol.root.hi);
            } else {
                field_y();
            }
            ad.x_expression = xform;
            break;
    }
}

}  // namespace alhazen::core
