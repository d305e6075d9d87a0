// Exact classification and the closed-form solutions (src/core/predicates.*,
// closed_forms.*), checked directly against definitions computed here with
// exact mpq arithmetic:
//   * status from the definitions: invalid (R <= 0, L not outside, S inside);
//     shadowed iff the caps of the sphere seen from S and from L are
//     disjoint, i.e. the angle between s = S-C and l = L-C exceeds
//     alpha_S + alpha_L (cos alpha = R/|s|), which squares out to
//     s.l < R^2 and (|s|^2-R^2)(|l|^2-R^2) < (R^2 - s.l)^2; grazing iff the
//     caps touch (equality); parallel/antiparallel from the cross product;
//   * every closed-form solution (parallel, S on the sphere, grazing, pole,
//     repeated root) satisfies, in Q(sqrt d) arithmetic written here:
//     |N-C|^2 = R^2, N visible from S and L ((N-C).s >= R^2, (N-C).l >= R^2),
//     and the law of reflection ((u.n)^2 |v|^2 = (v.n)^2 |u|^2 with
//     u = s - n, v = l - n, n = N-C, and u.n, v.n of the same sign).
// Inputs: small integer grids (exact degeneracies occur by chance) and the
// exactly degenerate dataset families (constructions independent of the
// classifier).
#define BOOST_TEST_MODULE core_predicates
#include <boost/test/unit_test.hpp>

#include <array>
#include <random>

#include "core/exact_test_util.hpp"
#include "core/predicates.hpp"
#include "datasets/families.hpp"
#include "support/random.hpp"

namespace core = alhazen::core;
using alhazen::Flag;
using alhazen::Query;
using alhazen::Status;

namespace {

using V3 = std::array<mpq_class, 3>;

mpq_class dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

struct Exact {  // the input as exact rationals, relative to the centre
    V3 s, l;
    mpq_class R;
};

Exact exact_of(const Query& q) {
    Exact e;
    auto val = [](const alhazen::Number& n) { return core::to_mpq(n); };
    for (int i = 0; i < 3; ++i) {
        e.s[i] = val(q.s[i]) - val(q.center[i]);
        e.l[i] = val(q.l[i]) - val(q.center[i]);
    }
    e.R = val(q.radius);
    return e;
}

// Status and the boundary flags from the definitions above.
struct Expected {
    Status status;
    bool grazing, parallel, antiparallel;
};

Expected expected_of(const Exact& e) {
    const mpq_class R2 = e.R * e.R, A = dot(e.s, e.s), B = dot(e.s, e.l), K = dot(e.l, e.l);
    const bool cross0 = e.s[1] * e.l[2] == e.s[2] * e.l[1] && e.s[2] * e.l[0] == e.s[0] * e.l[2] &&
                        e.s[0] * e.l[1] == e.s[1] * e.l[0];
    Expected x{Status::reflects, false, cross0 && sgn(B) > 0, cross0 && sgn(B) < 0};
    if (sgn(e.R) <= 0 || K <= R2 || A < R2) {
        x.status = Status::invalid;
        return x;
    }
    const mpq_class lhs = (A - R2) * (K - R2), rhs = (R2 - B) * (R2 - B);
    if (B < R2 && lhs < rhs) x.status = Status::shadowed;
    x.grazing = B <= R2 && lhs == rhs;
    return x;
}

// p + q sqrt(d), written here.
struct Qd {
    mpq_class p, q;
};
Qd operator+(const Qd& a, const Qd& b) { return {a.p + b.p, a.q + b.q}; }
Qd operator-(const Qd& a, const Qd& b) { return {a.p - b.p, a.q - b.q}; }
struct Field {
    mpq_class d;
    Qd mul(const Qd& a, const Qd& b) const { return {a.p * b.p + a.q * b.q * d, a.p * b.q + a.q * b.p}; }
    Qd dot(const std::array<Qd, 3>& a, const std::array<Qd, 3>& b) const {
        return mul(a[0], b[0]) + mul(a[1], b[1]) + mul(a[2], b[2]);
    }
    int sign(const Qd& a) const { return exact_test::sign_sqrt(a.p, a.q, d); }
};

// Checks the closed-form solution of a reflecting query (kind != simple).
void check_closed_form(const core::ExactClassification& ec, const Exact& e) {
    const Field F{ec.d};
    const Qd x{ec.x.p, ec.x.q}, y{ec.y.p, ec.y.q};
    std::array<Qd, 3> n, s, l, u, v;
    for (int i = 0; i < 3; ++i) {
        s[i] = {e.s[i], mpq_class(0)};
        l[i] = {e.l[i], mpq_class(0)};
        n[i] = F.mul(x, s[i]) + F.mul(y, l[i]);
        u[i] = s[i] - n[i];
        v[i] = l[i] - n[i];
    }
    const Qd nn = F.dot(n, n), r2{e.R * e.R, mpq_class(0)};
    BOOST_TEST(F.sign(nn - r2) == 0);                // on the sphere
    BOOST_TEST(F.sign(F.dot(n, s) - r2) >= 0);       // visible from S
    BOOST_TEST(F.sign(F.dot(n, l) - r2) >= 0);       // visible from L
    const Qd un = F.dot(u, n), vn = F.dot(v, n);
    BOOST_TEST(F.sign(un) * F.sign(vn) >= 0);
    BOOST_TEST(F.sign(F.mul(F.mul(un, un), F.dot(v, v)) - F.mul(F.mul(vn, vn), F.dot(u, u))) == 0);
}

void check_query(const Query& q, long& closed_forms) {
    const Exact e = exact_of(q);
    const Expected x = expected_of(e);
    const core::ExactClassification ec = core::classify_detail(q);
    BOOST_TEST(static_cast<int>(ec.cls.status) == static_cast<int>(x.status));
    BOOST_TEST(ec.cls.flags.has(Flag::parallel) == x.parallel);
    BOOST_TEST(ec.cls.flags.has(Flag::antiparallel) == x.antiparallel);
    if (x.status == Status::reflects) {
        BOOST_TEST(ec.cls.flags.has(Flag::grazing) == x.grazing);
        if (ec.kind != core::SolutionKind::simple) {
            check_closed_form(ec, e);
            ++closed_forms;
        }
    }
    const alhazen::Classification pub = alhazen::classify(q);
    BOOST_TEST((pub.status == ec.cls.status && pub.flags == ec.cls.flags));
}

Query grid_query(std::mt19937_64& rng, long range) {
    Query q;
    auto g = [&] { return exact_test::num(mpq_class(static_cast<long>(rng() % static_cast<unsigned long>(2 * range + 1)) - range)); };
    for (int i = 0; i < 3; ++i) {
        q.s[i] = g();
        q.l[i] = g();
        q.center[i] = exact_test::num(mpq_class(0));
    }
    q.radius = exact_test::num(mpq_class(1 + static_cast<long>(rng() % 3)));
    return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(integer_grids_against_the_definitions) {
    std::mt19937_64 rng(alhazen_test::test_seed("predicates_grid", 23));
    const long n = alhazen_test::iterations(3000);
    long closed = 0;
    for (long i = 0; i < n; ++i) check_query(grid_query(rng, 4), closed);
    BOOST_TEST(closed > 0);
}

BOOST_AUTO_TEST_CASE(hand_pole_case) {
    // S = (-2,1,0), L = (1,1,1), unit sphere: c = 2b^2 - b (b = -1); the pole family.
    Query q;
    q.s = {exact_test::num("-2"), exact_test::num("1"), exact_test::num("0")};
    q.l = {exact_test::num("1"), exact_test::num("1"), exact_test::num("1")};
    q.radius = exact_test::num("1");
    const core::ExactClassification ec = core::classify_detail(q);
    BOOST_TEST(ec.cls.flags.has(Flag::pole));
    BOOST_TEST((ec.kind == core::SolutionKind::pole));
    BOOST_TEST(ec.y.p == mpq_class(1, 2));  // y0 = -1/(2b)
    check_closed_form(ec, exact_of(q));
}

BOOST_AUTO_TEST_CASE(degenerate_families_against_the_definitions) {
    using alhazen::datasets::Family;
    long closed = 0;
    for (Family f : {Family::shadow_boundary, Family::parallel, Family::antiparallel, Family::on_sphere, Family::pole,
                     Family::repeated_root}) {
        for (std::uint64_t i = 0; i < 40; ++i) {
            BOOST_TEST_INFO(alhazen::datasets::family_name(f) << " #" << i);
            const alhazen::DoubleQuery d = alhazen::datasets::make_case(f, 77, i);
            check_query(alhazen::to_query(d), closed);
        }
    }
    BOOST_TEST(closed >= 120);
}
