// Tests of the semi-static filters (src/paths/filters.hpp, filter_bounds.hpp):
//  1. the decision constants derived at compile time equal a recomputation of
//     the same error-bound recurrences in exact rational arithmetic (GMP), up
//     to their documented safety factor, and are upper bounds of it;
//  2. |computed - exact| <= bound (exact value in GMP from the exact input
//     differences) for every predicate on random inputs of every dataset
//     family, on integer/dyadic grids, and on inputs found by an adversarial
//     hill-climbing search that maximises error/bound;
//  3. both stages run on every input (the semi-static one also where the
//     static one decides) and, whenever a stage decides, its classification
//     equals alhazen::classify (exact), on every dataset family and on random
//     inputs; classify_filtered (the one call site) always returns the exact
//     classification and names who answered; a coverage floor on the random
//     inputs (each stage decides at least a documented fraction);
//  4. Uncertain<T> cannot be taken for an answer (no implicit conversions).
#define BOOST_TEST_MODULE paths_filters
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <type_traits>

#include "alhazen/alhazen.hpp"
#include "datasets/families.hpp"
#include "paths/filters.hpp"
#include "support/random.hpp"

using namespace alhazen;
using namespace alhazen::paths;

namespace {

// ---- 1. exact recomputation of the calculus --------------------------------
const mpq_class U = mpq_class(1, 1) / mpq_class(mpz_class(1) << 53);

struct QB {
    mpq_class alpha{0}, beta{1}, G{0}, M{1}, Pm{1}, gamma{1}, H{0};
};
mpq_class qmax(const mpq_class& a, const mpq_class& b) { return a > b ? a : b; }
QB operator+(const QB& a, const QB& b) {
    QB c;
    c.alpha = qmax(a.alpha + U * a.beta, b.alpha + U * b.beta);
    c.beta = (1 + U) * qmax(a.beta, b.beta);
    c.G = (1 + U) * (a.G + b.G);
    c.M = (1 + U) * (a.M + b.M);
    c.Pm = a.Pm + b.Pm;
    c.gamma = (1 + U) * qmax(a.gamma, b.gamma);
    c.H = a.H + b.H;
    return c;
}
QB operator-(const QB& a, const QB& b) { return a + b; }
QB operator*(const QB& a, const QB& b) {
    QB c;
    c.alpha = a.alpha * b.beta + a.beta * b.alpha + U * a.beta * b.beta;
    c.beta = (1 + U) * a.beta * b.beta;
    c.G = (1 + U) * a.G * b.M + (a.alpha + (1 + U) * a.beta) * a.Pm * b.G + 1;
    c.M = (1 + 2 * U) * a.M * b.M;
    c.Pm = a.Pm * b.Pm;
    c.gamma = (1 + U) * a.gamma * b.gamma;
    c.H = a.gamma * b.gamma + 2 * a.gamma * a.Pm * b.H + 2 * a.H * b.gamma * b.Pm;
    return c;
}

Leaves<QB> qb_leaves() {
    Leaves<QB> v;
    QB rounded;
    rounded.alpha = U;
    rounded.beta = 1 + U;
    rounded.M = 1 + U;
    for (int i = 0; i < 3; ++i) v.s[i] = v.l[i] = v.d[i] = rounded;
    v.r = QB{};
    return v;
}

void check_constants(const char* name, const QB& b, FilterConstants c) {
    const mpq_class rel = b.alpha * b.gamma;
    const mpq_class eta = mpq_class(1) / mpq_class(mpz_class(1) << 1075);
    const mpq_class abs_needed = 2 * (b.alpha * b.H + b.G) * eta + mpq_class(1) / mpq_class(mpz_class(1) << 1070);
    const mpq_class crel(c.rel), cabs(c.abs);
    std::printf("  %-6s rel = %.17g u (exact %.17g u), abs = %g\n", name, c.rel / 0x1p-53,
                mpq_class(rel / U).get_d(), c.abs);
    BOOST_TEST_CONTEXT(name) {
        // (1 + 2^-40) covers the run-time roundings: at least (1 + 2^-42) must remain.
        BOOST_TEST(crel >= rel * (1 + mpq_class(1) / mpq_class(mpz_class(1) << 42)));
        BOOST_TEST(crel <= rel * (1 + mpq_class(1) / mpq_class(mpz_class(1) << 38)));
        BOOST_TEST(cabs >= abs_needed);
        BOOST_TEST(c.abs < 0x1p-1000);
        // Sanity of the derivation's size: a degree-2 dot product of three
        // terms minus a square cannot need more than ~10u.
        BOOST_TEST(c.rel < 1e-12);
    }
}

// ---- 2. the bound holds against exact values -------------------------------
struct Pred {
    const char* name;
    std::function<double(const Leaves<double>&)> value;
    std::function<double(const Leaves<Perm>&)> perm;
    std::function<mpq_class(const Leaves<mpq_class>&)> exact;
    FilterConstants c;
};

std::vector<Pred> predicates() {
    const AllConstants& K = filter_constants;
    std::vector<Pred> ps;
#define ALHAZEN_PRED(nm, expr, cst)                                                   \
    ps.push_back(Pred{nm, [](const Leaves<double>& v) { return expr(v); },           \
                      [](const Leaves<Perm>& v) { return expr(v).v; },               \
                      [](const Leaves<mpq_class>& v) { return mpq_class(expr(v)); }, cst})
    ALHAZEN_PRED("A-R2", pred_a_r2, K.a_r2);
    ALHAZEN_PRED("K-R2", pred_k_r2, K.k_r2);
    ALHAZEN_PRED("A-B", pred_a_b, K.a_b);
    ALHAZEN_PRED("B-K", pred_b_k, K.b_k);
    ALHAZEN_PRED("G", pred_g, K.g);
    ALHAZEN_PRED("B", pred_b, K.b);
    ALHAZEN_PRED("P", pred_pole, K.pole);
#undef ALHAZEN_PRED
    for (int i = 0; i < 3; ++i)
        ps.push_back(Pred{"cross", [i](const Leaves<double>& v) { return pred_cross(v, i); },
                          [i](const Leaves<Perm>& v) { return pred_cross(v, i).v; },
                          [i](const Leaves<mpq_class>& v) { return mpq_class(pred_cross(v, i)); }, K.cross});
    return ps;
}

// Returns max over predicates of |computed - exact| / bound for q (0 when the
// filter declines to scale q); checks the bound.
double check_bounds(const DoubleQuery& q, const std::vector<Pred>& ps, long& checked) {
    Leaves<double> v;
    if (!(q.radius > 0) || !make_leaves(q, v)) return 0.0;
    const mpq_class scale = mpq_class(v.r) / mpq_class(q.radius);  // 2^-k, exact
    Leaves<Perm> p;
    Leaves<mpq_class> e;
    for (int i = 0; i < 3; ++i) {
        p.s[i] = Perm{std::fabs(v.s[i])};
        p.l[i] = Perm{std::fabs(v.l[i])};
        p.d[i] = Perm{std::fabs(v.d[i])};
        e.s[i] = (mpq_class(q.s[i]) - mpq_class(q.center[i])) * scale;
        e.l[i] = (mpq_class(q.l[i]) - mpq_class(q.center[i])) * scale;
        e.d[i] = (mpq_class(q.s[i]) - mpq_class(q.l[i])) * scale;
    }
    p.r = Perm{std::fabs(v.r)};
    e.r = mpq_class(v.r);
    double worst = 0.0;
    for (const Pred& pr : ps) {
        const double val = pr.value(v), perm = pr.perm(p);
        const double bound = pr.c.rel * perm + pr.c.abs;
        const mpq_class err = abs(mpq_class(val) - pr.exact(e));
        ++checked;
        if (!(err <= mpq_class(bound))) {
            BOOST_ERROR("bound violated for " << pr.name << ": error " << err.get_d() << " > bound " << bound);
            return 1e300;
        }
        worst = std::max(worst, mpq_class(err / mpq_class(bound)).get_d());
    }
    return worst;
}

DoubleQuery random_query(std::mt19937_64& g) {
    std::uniform_real_distribution<double> U1(-1.0, 1.0);
    std::uniform_int_distribution<int> E(-30, 30);
    DoubleQuery q;
    const int kind = static_cast<int>(g() % 4);
    for (int i = 0; i < 3; ++i) {
        if (kind == 0) {  // generic scales
            q.s[i] = std::ldexp(U1(g), E(g));
            q.l[i] = std::ldexp(U1(g), E(g));
            q.center[i] = std::ldexp(U1(g), E(g));
        } else if (kind == 1) {  // small integer grid: exact degeneracies happen
            q.s[i] = static_cast<double>(static_cast<int>(g() % 7) - 3);
            q.l[i] = static_cast<double>(static_cast<int>(g() % 7) - 3);
            q.center[i] = 0.0;
        } else if (kind == 2) {  // all-ones mantissas: maximal rounding errors
            const double ones = 0x1.fffffffffffffp0;
            q.s[i] = std::ldexp(ones, static_cast<int>(g() % 8)) * ((g() & 1) ? 1 : -1);
            q.l[i] = std::ldexp(ones, static_cast<int>(g() % 8)) * ((g() & 1) ? 1 : -1);
            q.center[i] = std::ldexp(ones, static_cast<int>(g() % 3) - 1) * ((g() & 1) ? 1 : -1);
        } else {  // large centre, nearby points: cancelling differences
            const double c0 = std::ldexp(1.0 + U1(g) * 0.5, 30);
            q.center[i] = c0;
            q.s[i] = c0 + U1(g) * 4;
            q.l[i] = c0 + U1(g) * 4;
        }
    }
    q.radius = kind == 1 ? static_cast<double>(1 + g() % 3) : std::ldexp(1.0 + std::fabs(U1(g)), E(g) / 3);
    return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(constants_match_exact_recomputation) {
    const Leaves<QB> v = qb_leaves();
    const AllConstants& K = filter_constants;
    check_constants("A-R2", pred_a_r2(v), K.a_r2);
    check_constants("K-R2", pred_k_r2(v), K.k_r2);
    check_constants("A-B", pred_a_b(v), K.a_b);
    check_constants("B-K", pred_b_k(v), K.b_k);
    check_constants("cross", pred_cross(v, 0), K.cross);
    check_constants("G", pred_g(v), K.g);
    check_constants("B", pred_b(v), K.b);
    check_constants("P", pred_pole(v), K.pole);
    // The three cross components share one tree shape, hence one constant.
    BOOST_TEST(pred_cross(v, 1).alpha == pred_cross(v, 0).alpha);
    BOOST_TEST(pred_cross(v, 2).gamma == pred_cross(v, 0).gamma);
}

BOOST_AUTO_TEST_CASE(bounds_hold_against_exact_values) {
    const auto ps = predicates();
    const std::uint64_t seed = alhazen_test::test_seed("bounds_hold_against_exact_values", 0x5eed0f17);
    long checked = 0;
    double worst = 0.0;
    const long per_family = alhazen_test::iterations(150);
    for (datasets::Family f : datasets::all_families())
        for (long i = 0; i < per_family; ++i)
            worst = std::max(worst, check_bounds(datasets::make_case(f, seed, static_cast<std::uint64_t>(i)), ps, checked));
    std::mt19937_64 g(seed);
    const long n = alhazen_test::iterations(4000);
    for (long i = 0; i < n; ++i) worst = std::max(worst, check_bounds(random_query(g), ps, checked));
    std::printf("bounds: %ld predicate evaluations checked, worst error/bound = %.3g\n", checked, worst);
    BOOST_TEST(checked > alhazen_test::iterations(50000));  // the volume scales with ALHAZEN_TEST_MULTIPLIER
    BOOST_TEST(worst <= 1.0);
}

BOOST_AUTO_TEST_CASE(adversarial_search_stays_within_bounds) {
    // Hill climbing on error/bound: perturb one coordinate by a random number
    // of ulps or a random low-bit pattern and keep the change when it raises
    // the worst ratio over all predicates.
    const auto ps = predicates();
    const std::uint64_t seed = alhazen_test::test_seed("adversarial_search_stays_within_bounds", 0xadd5eed);
    std::mt19937_64 g(seed);
    long checked = 0;
    double worst = 0.0;
    const long starts = alhazen_test::iterations(12);
    for (long st = 0; st < starts; ++st) {
        DoubleQuery q = random_query(g);
        double cur = check_bounds(q, ps, checked);
        for (int step = 0; step < 300; ++step) {
            DoubleQuery t = q;
            double* coords[] = {&t.s[0], &t.s[1], &t.s[2], &t.l[0], &t.l[1], &t.l[2],
                                &t.center[0], &t.center[1], &t.center[2]};
            double& x = *coords[g() % 9];
            const int k = static_cast<int>(g() % 64) - 32;
            for (int j = 0; j < std::abs(k); ++j) x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
            const double r = check_bounds(t, ps, checked);
            if (r >= cur) {
                q = t;
                cur = r;
            }
        }
        worst = std::max(worst, cur);
    }
    std::printf("adversarial: %ld evaluations, worst error/bound = %.3g\n", checked, worst);
    BOOST_TEST(worst <= 1.0);
}

namespace {

bool same(const Classification& a, const Classification& b) {
    return a.status == b.status && a.flags.bits == b.flags.bits;
}

// Decisions of both stages on one input, each checked against the exact
// classification: filter_semistatic runs on every input (not only where
// filter_static declines), must decide whatever filter_static decides, with
// the same answer; classify_filtered (the one call site) always returns the
// exact classification and names who answered.
struct StageCounts {
    long inputs = 0, by_static = 0, by_semistatic = 0;
    FilterStats reasons;
};

void check_stages(const DoubleQuery& q, StageCounts& c) {
    const Classification ex = classify(to_query(q));
    FilterValues fv;
    const Uncertain<Classification> st = filter_static(q, fv);
    const Uncertain<Classification> ss = filter_semistatic(q, fv);
    ++c.inputs;
    if (st.is_certain()) {
        ++c.by_static;
        BOOST_TEST(same(st.get_certain(), ex));
        BOOST_TEST(ss.is_certain(), "the semi-static stage declined an input the static stage decided");
        if (ss.is_certain()) BOOST_TEST(same(ss.get_certain(), st.get_certain()));
    }
    if (ss.is_certain()) {
        ++c.by_semistatic;
        BOOST_TEST(same(ss.get_certain(), ex));
    }
    const Uncertain<Classification> both = filter_classify(q);
    BOOST_TEST(both.is_certain() == ss.is_certain());
    FilterValues fv2;
    FilterReason why = FilterReason::uncertain_sign;
    bool exact_called = false;
    const Classification fc = classify_filtered(q, fv2, [&] { exact_called = true; return ex; }, &why);
    BOOST_TEST(same(fc, ex));
    BOOST_TEST(exact_called == is_fallback(why));
    BOOST_TEST((why == FilterReason::static_bound) == st.is_certain());
    BOOST_TEST((why == FilterReason::semistatic_bound) == (!st.is_certain() && ss.is_certain()));
    c.reasons.add(why);
}

}  // namespace

BOOST_AUTO_TEST_CASE(both_stages_agree_with_exact_on_every_input) {
    const std::uint64_t seed = alhazen_test::test_seed("decided_classification_equals_exact", 0xc1a55);
    const long per_family = alhazen_test::iterations(200);
    StageCounts fam;
    for (datasets::Family f : datasets::all_families()) {
        StageCounts one;
        for (long i = 0; i < per_family; ++i) {
            BOOST_TEST_CONTEXT(datasets::family_name(f) << " #" << i) {
                check_stages(datasets::make_case(f, seed, static_cast<std::uint64_t>(i)), one);
            }
        }
        std::printf("  %-22s static decided %4ld, semi-static %4ld / %ld\n", datasets::family_name(f),
                    one.by_static, one.by_semistatic, one.inputs);
        fam.inputs += one.inputs;
        fam.by_static += one.by_static;
        fam.by_semistatic += one.by_semistatic;
    }
    std::mt19937_64 g(seed);
    const long n = alhazen_test::iterations(3000);
    StageCounts rnd;
    for (long i = 0; i < n; ++i) check_stages(random_query(g), rnd);
    std::printf("families: static %ld, semi-static %ld of %ld; random: static %ld, semi-static %ld of %ld\n",
                fam.by_static, fam.by_semistatic, fam.inputs, rnd.by_static, rnd.by_semistatic, rnd.inputs);
    std::printf("random fallbacks by reason: unscalable %llu, bad_radius %llu, receiver_at_light %llu, "
                "uncertain_sign %llu\n",
                static_cast<unsigned long long>(rnd.reasons.count(FilterReason::unscalable)),
                static_cast<unsigned long long>(rnd.reasons.count(FilterReason::bad_radius)),
                static_cast<unsigned long long>(rnd.reasons.count(FilterReason::receiver_at_light)),
                static_cast<unsigned long long>(rnd.reasons.count(FilterReason::uncertain_sign)));
    BOOST_TEST(fam.by_semistatic > fam.inputs / 3);
    // Coverage floor on the random inputs (docs/paths.md, "Filtered
    // classification"): a quarter of them are on a small integer grid, where
    // exact degeneracies (on the sphere, parallel, grazing, S = L) are common
    // and must fall back; the other three kinds are generic.  Measured (3000
    // inputs, default seed and seeds 1-3): static 2837-2871 (95%), semi-static
    // 2915-2933 (97%).  Floors: the static stage decides at least 85% and the
    // semi-static stage at least 92% of the random inputs, and the
    // semi-static stage decides strictly more than the static one (it exists
    // for the cancelling kind).
    BOOST_TEST(rnd.by_static >= rnd.inputs * 85 / 100);
    BOOST_TEST(rnd.by_semistatic >= rnd.inputs * 92 / 100);
    BOOST_TEST(rnd.by_semistatic > rnd.by_static);
    // Every input the two bound stages declined went to the expansions (FilterReason::expansion)
    // or, when they declined too, to the exact classifier.
    BOOST_TEST(rnd.reasons.fallbacks() + rnd.reasons.count(FilterReason::expansion) ==
               static_cast<std::uint64_t>(rnd.inputs - rnd.by_semistatic));
}

BOOST_AUTO_TEST_CASE(uncertain_is_never_an_answer) {
    // No implicit conversion from an undecided-or-certain value to the value.
    static_assert(!std::is_convertible<Uncertain<Classification>, Classification>::value, "");
    static_assert(!std::is_convertible<USign, Sign>::value, "");
    static_assert(!std::is_convertible<USign, int>::value, "");
    static_assert(!std::is_convertible<USign, bool>::value, "");
    static_assert(!std::is_convertible<Sign, USign>::value, "construction is explicit (USign::certain)");
    constexpr USign u = USign::undecided();
    static_assert(!u.is_certain() && !u.is(Sign::zero) && !u.is(Sign::positive) && !u.is(Sign::negative), "");
    constexpr USign z = USign::certain(Sign::zero);
    static_assert(z.is_certain() && z.get_certain() == Sign::zero && z.is(Sign::zero) && !certainly_nonzero(z), "");
    // sign_beyond: strict, and a NaN is undecided.
    BOOST_TEST(sign_beyond(1.0, 0.5).is(Sign::positive));
    BOOST_TEST(sign_beyond(-1.0, 0.5).is(Sign::negative));
    BOOST_TEST(!sign_beyond(0.5, 0.5).is_certain());
    BOOST_TEST(!sign_beyond(-0.5, 0.5).is_certain());
    BOOST_TEST(!sign_beyond(std::nan(""), 0.0).is_certain());
    // filtered(): the exact callable runs only when undecided.
    int calls = 0;
    BOOST_TEST(filtered(Uncertain<int>::certain(7), [&] { ++calls; return 1; }) == 7);
    BOOST_TEST(calls == 0);
    BOOST_TEST(filtered(Uncertain<int>::undecided(), [&] { ++calls; return 1; }) == 1);
    BOOST_TEST(calls == 1);
}
