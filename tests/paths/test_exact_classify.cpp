// Tests of the degenerate inputs in floating point (docs/paths.md, "Degenerate inputs in
// floating point"):
//  - expansion arithmetic (src/paths/expansion.hpp): sums and products of random expansions
//    equal the GMP rational values exactly, and the sign is the sign of the value;
//  - classify_expansions (src/paths/exact_classify.cpp), whenever it decides, equals
//    alhazen::classify (GMP) on every dataset family and on random inputs on a small integer
//    grid (where every degeneracy is common); it decides every record of the exactly
//    degenerate families;
//  - di_div and di_sqrt (src/paths/interval.hpp) contain the exact quotient / square root
//    (checked with GMP rationals);
//  - the closed forms (src/paths/degenerate.hpp): fast's N is bit for bit the exact path's
//    (correctly rounded) on the degenerate families and grid inputs, for the FMA and the
//    portable instantiations;
//  - nonsquare_proved never "proves" a square is not one;
//  - the exact integer arithmetic of small dyadic inputs (src/paths/degenerate_int.hpp): the
//    classification equals the expansions' and GMP's, the closed-form facts (rational or not,
//    the rational texts) equal the modular + GMP computation and the exact solution, the pole's
//    exactly-zero coordinates are those of the exact path, and the tangent-line irrationality
//    proof gives the same verdict from the integers' residues as from the inputs'.
#define BOOST_TEST_MODULE paths_exact_classify
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "alhazen/alhazen.hpp"
#include "core/exact_solver.hpp"
#include "datasets/families.hpp"
#include "paths/degenerate.hpp"
#include "paths/degenerate_int.hpp"
#include "paths/filters.hpp"
#include "paths/irrationality.hpp"
#include "paths/exact_classify.hpp"
#include "paths/expansion.hpp"
#include "paths/interval.hpp"
#include "paths/paths_internal.hpp"
#include "support/exact_input.hpp"
#include "support/random.hpp"

using namespace alhazen;
using namespace alhazen::paths;

namespace {

template <int Cap>
mpq_class value_of(const Expansion<Cap>& e) {
    mpq_class v = 0;
    for (int i = 0; i < e.n; ++i) v += mpq_class(e.e[i]);
    return v;
}

template <int Cap>
bool well_formed(const Expansion<Cap>& e) {
    for (int i = 0; i < e.n; ++i) {
        if (e.e[i] == 0.0) return false;
        if (i > 0 && !(std::fabs(e.e[i]) > std::fabs(e.e[i - 1]))) return false;
    }
    return true;
}

double random_leaf(std::mt19937_64& g) {
    std::uniform_int_distribution<int> kind(0, 4), e(-180, 0), small(-9, 9), edge(0, 2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    switch (kind(g)) {
        case 0: return std::ldexp(static_cast<double>(small(g)), e(g) / 8);
        case 1: return std::ldexp(u(g), e(g));
        case 2: return u(g);
        case 3: {
            // The edge of the documented range: |c| in [2^-200, 2^-197) with a full mantissa.
            const double m = 1.0 + static_cast<double>(g() >> 12) * 0x1p-52;
            return std::ldexp(g() % 2 ? m : -m, -200 + edge(g));
        }
        default: return 0.0;
    }
}

bool same_cls(const Classification& a, const Classification& b) {
    return a.status == b.status && a.flags.bits == b.flags.bits;
}

// A query on a small integer grid (coordinates in [-3, 3], radius in {-1, 0, 1, 2}) scaled by
// a power of two, so that every degeneracy of docs/classification.md is common.
DoubleQuery grid_query(std::mt19937_64& g) {
    std::uniform_int_distribution<int> c(-3, 3), rr(-1, 2), sc(-3, 3);
    const double k = std::ldexp(1.0, sc(g));
    DoubleQuery q;
    for (int i = 0; i < 3; ++i) {
        q.s[i] = k * c(g);
        q.l[i] = k * c(g);
        q.center[i] = (g() % 4 == 0) ? k * c(g) : 0.0;
    }
    q.radius = k * rr(g);
    return q;
}

bool family_is_degenerate(datasets::Family f) {
    using F = datasets::Family;
    return f == F::parallel || f == F::antiparallel || f == F::on_sphere || f == F::shadow_boundary || f == F::pole ||
           f == F::repeated_root || f == F::invalid || f == F::shadowed;
}

void check_fast_bits(const DoubleQuery& q, const std::string& ctx, long& compared) {
    SolveOptions noenc;
    noenc.want_enclosure = false;
    const Result ex = solve_exact(to_query(q), noenc);
    const FastResult a = solve_fast(q), b = solve_fast_generic(q);
    BOOST_TEST_CONTEXT(ctx) {
        BOOST_TEST(same_cls(a.classification, ex.classification));
        BOOST_TEST(same_cls(b.classification, ex.classification));
        if (ex.classification.status != Status::reflects) return;
        const Flags fl = ex.classification.flags;
        ClosedKind ck;
        if (!fl.has(Flag::receiver_on_sphere) && !closed_kind_of(fl, ck)) return;  // kernel: <= 1 ulp (test_fast)
        ++compared;
        for (int i = 0; i < 3; ++i) {
            BOOST_TEST(std::memcmp(&a.n[i], &ex.n[i], sizeof(double)) == 0, "fma n" << i << " " << a.n[i] << " vs " << ex.n[i]);
            BOOST_TEST(std::memcmp(&b.n[i], &ex.n[i], sizeof(double)) == 0, "generic n" << i);
        }
    }
}

}  // namespace

BOOST_AUTO_TEST_CASE(expansion_sums_and_products_are_exact) {
    std::mt19937_64 g(alhazen_test::test_seed("expansion_sums_and_products_are_exact", 0xe4a));
    for (long it = 0; it < alhazen_test::iterations(3000); ++it) {
        double h, l;
        h = two_sum(random_leaf(g), random_leaf(g), l);
        const Expansion<64> a = exp_of_pair<64>(h, l);
        h = two_sum(random_leaf(g), random_leaf(g), l);
        const Expansion<64> b = exp_of_pair<64>(h, l);
        const Expansion<64> c = exp_of<64>(random_leaf(g));
        const Expansion<64> ab = exp_mul<64>(a, b), s = exp_add<64>(ab, exp_neg(exp_mul<64>(c, c)));
        const Expansion<2048> p = exp_mul<2048>(s, exp_sub<64>(a, exp_scale<64>(b, 3.0)));
        const Expansion<2048> p4 = exp_mul<2048>(s, s);  // degree 4: components down to 2^-1008
        BOOST_TEST(well_formed(ab));
        BOOST_TEST(well_formed(s));
        BOOST_TEST(well_formed(p));
        const mpq_class va = value_of(a), vb = value_of(b), vc = value_of(c);
        BOOST_TEST(value_of(ab) == va * vb);
        const mpq_class vs = va * vb - vc * vc;
        BOOST_TEST(value_of(s) == vs);
        const mpq_class vp = vs * (va - 3 * vb);
        BOOST_TEST(value_of(p) == vp);
        BOOST_TEST(sign_value(exp_sign(p).get_certain()) == sgn(vp));
        BOOST_TEST(well_formed(p4));
        BOOST_TEST(value_of(p4) == vs * vs);
        BOOST_TEST(sign_value(exp_sign(exp_sub<2048>(p4, exp_scale<2048>(p4, 1.0))).get_certain()) == 0);
    }
}

BOOST_AUTO_TEST_CASE(expansion_classification_equals_gmp) {
    const std::uint64_t seed = alhazen_test::test_seed("expansion_classification_equals_gmp", 0xdec1);
    const long per_family = alhazen_test::iterations(300);
    for (datasets::Family f : datasets::all_families()) {
        long decided = 0;
        for (long i = 0; i < per_family; ++i) {
            const DoubleQuery q = datasets::make_case(f, seed, static_cast<std::uint64_t>(i));
            const Uncertain<FpClassification> e = classify_expansions(q);
            const Uncertain<FpClassification> x = classify_expansions(q, false);  // the expansions alone
            BOOST_TEST_CONTEXT(datasets::family_name(f) << " #" << i) {
                const Classification ex = classify(to_query(q));
                if (x.is_certain()) BOOST_TEST(same_cls(x.get_certain().cls, ex));
                if (x.is_certain() && e.is_certain()) {
                    BOOST_TEST(x.get_certain().tangent_line == e.get_certain().tangent_line);
                    BOOST_TEST(int(x.get_certain().kind) == int(e.get_certain().kind));
                }
                if (!e.is_certain()) continue;
                ++decided;
                BOOST_TEST(same_cls(e.get_certain().cls, ex));
            }
        }
        std::printf("  %-22s expansions decided %ld / %ld\n", datasets::family_name(f), decided, per_family);
        // Every family but the extreme ones (more than ~200 binades between differences) is
        // within the exact range; the exactly degenerate ones must all be decided.
        if (family_is_degenerate(f)) BOOST_TEST(decided == per_family);
    }
    std::mt19937_64 g(seed);
    long decided = 0, n = alhazen_test::iterations(20000), flagged = 0;
    for (long i = 0; i < n; ++i) {
        const DoubleQuery q = grid_query(g);
        const Uncertain<FpClassification> e = classify_expansions(q);
        const Uncertain<FpClassification> x = classify_expansions(q, false);  // the expansions alone
        const Classification ex = classify(to_query(q));
        BOOST_TEST_CONTEXT("grid #" << i) {
            // Grid inputs are small dyadics: e is decided in integers; both must equal GMP and
            // each other (the solution's kind and G = 0 included).
            if (x.is_certain()) BOOST_TEST(same_cls(x.get_certain().cls, ex));
            BOOST_TEST(e.is_certain() == x.is_certain());
            if (x.is_certain() && e.is_certain()) {
                BOOST_TEST(x.get_certain().tangent_line == e.get_certain().tangent_line);
                BOOST_TEST(int(x.get_certain().kind) == int(e.get_certain().kind));
            }
        }
        if (!e.is_certain()) continue;
        ++decided;
        if (!ex.flags.empty()) ++flagged;
        BOOST_TEST_CONTEXT("grid #" << i) { BOOST_TEST(same_cls(e.get_certain().cls, ex)); }
    }
    std::printf("grid: expansions decided %ld / %ld (%ld with flags)\n", decided, n, flagged);
    // Mixed magnitudes (a grid coordinate replaced by a subnormal or a huge value): a leaf that
    // would underflow in the scaling must make the stage decline, never decide (found by
    // fuzz_fast_certified: S = (2^-1074, -7, 0), L = (0, -242, 0) was called parallel).
    DoubleQuery tricky;
    tricky.s = {0x1p-1074, -7.0, 0.0};
    tricky.l = {0.0, -242.0, 0.0};
    const Uncertain<FpClassification> te = classify_expansions(tricky);
    if (te.is_certain()) BOOST_TEST(same_cls(te.get_certain().cls, classify(to_query(tricky))));
    std::uniform_int_distribution<int> ex(-1074, 1000), pick(0, 9);
    long mixed_decided = 0;
    for (long i = 0; i < n / 4; ++i) {
        DoubleQuery q = grid_query(g);
        double* slots[10] = {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2], &q.center[0], &q.center[1], &q.center[2], &q.radius};
        *slots[pick(g)] = std::ldexp(static_cast<double>(1 + pick(g)), ex(g));
        const Uncertain<FpClassification> e = classify_expansions(q);
        if (!e.is_certain()) continue;
        ++mixed_decided;
        BOOST_TEST_CONTEXT("mixed #" << i) { BOOST_TEST(same_cls(e.get_certain().cls, classify(to_query(q)))); }
    }
    std::printf("mixed magnitudes: expansions decided %ld / %ld\n", mixed_decided, n / 4);
    BOOST_TEST(decided >= n * 99 / 100);
    BOOST_TEST(flagged > n / 4);
}

BOOST_AUTO_TEST_CASE(interval_division_and_square_root_contain_the_exact_value) {
    std::mt19937_64 g(alhazen_test::test_seed("interval_division_and_square_root", 0xd1f));
    std::uniform_real_distribution<double> u(0.5, 2.0);
    std::uniform_int_distribution<int> e(-60, 60);
    for (long it = 0; it < alhazen_test::iterations(5000); ++it) {
        double l;
        const double ah = std::ldexp(u(g), e(g)), bh = std::ldexp(u(g), e(g));
        DI a = di_exact(DD{ah, ah * 0x1p-60 * (u(g) - 1.25)});
        DI b = di_exact(DD{bh, bh * 0x1p-60 * (u(g) - 1.25)});
        a.m.h = two_sum(a.m.h, a.m.l, l);
        a.m.l = l;
        b.m.h = two_sum(b.m.h, b.m.l, l);
        b.m.l = l;
        const mpq_class va = mpq_class(a.m.h) + mpq_class(a.m.l), vb = mpq_class(b.m.h) + mpq_class(b.m.l);
        for (int fma = 0; fma < 2; ++fma) {
            const DI q = fma ? di_div<true>(a, b) : di_div<false>(a, b);
            const mpq_class mq = mpq_class(q.m.h) + mpq_class(q.m.l), rq(q.r), exact = va / vb;
            BOOST_TEST((mq - rq <= exact && exact <= mq + rq));
            BOOST_TEST(q.r <= std::fabs(q.m.h) * 0x1p-95);
            const DI s = fma ? di_sqrt<true>(a) : di_sqrt<false>(a);
            const mpq_class ms = mpq_class(s.m.h) + mpq_class(s.m.l), rs(s.r);
            BOOST_TEST(((ms - rs) * (ms - rs) <= va && va <= (ms + rs) * (ms + rs)));
            BOOST_TEST(s.r <= s.m.h * 0x1p-95);
        }
    }
}

BOOST_AUTO_TEST_CASE(interval_division_and_square_root_with_radii) {
    // Nonzero radii, intervals touching or containing 0, magnitudes at closed_form_n's guards
    // (2^-400 and 2^+-1000 scales): the result contains a'/b' and sqrt(a') at the corners (both
    // monotone in each argument on the intervals), or has an infinite radius.
    std::mt19937_64 g(alhazen_test::test_seed("interval_division_and_square_root_with_radii", 0xd2f));
    std::uniform_real_distribution<double> u(0.5, 2.0), rr(0.0, 1.0);
    std::uniform_int_distribution<int> e(-400, 400), kind(0, 3);
    long finite = 0, n = alhazen_test::iterations(4000);
    for (long it = 0; it < n; ++it) {
        const int ea = kind(g) == 0 ? -400 : e(g), eb = kind(g) == 0 ? 400 : e(g);
        DI a = di_exact(std::ldexp(u(g), ea)), b = di_exact(std::ldexp(u(g) * (g() % 2 ? 1 : -1), eb));
        const int k = kind(g);
        a.r = std::fabs(a.m.h) * (k == 3 ? 1.0 : std::ldexp(rr(g), -20 - static_cast<int>(g() % 80)));  // 3: touches 0
        b.r = std::fabs(b.m.h) * (k == 2 ? 1.5 : std::ldexp(rr(g), -20 - static_cast<int>(g() % 80)));  // 2: contains 0
        for (int fma = 0; fma < 2; ++fma) {
            const DI q = fma ? di_div<true>(a, b) : di_div<false>(a, b);
            const DI s = fma ? di_sqrt<true>(a) : di_sqrt<false>(a);
            const mpq_class am(a.m.h), ar(a.r), bm(b.m.h), br(b.r);
            if (q.r < HUGE_VAL) {
                ++finite;
                BOOST_TEST(sgn(bm - br) == sgn(bm + br));  // b does not contain 0
                const mpq_class mq = mpq_class(q.m.h) + mpq_class(q.m.l), rq(q.r);
                const mpq_class xs[2] = {am - ar, am + ar}, ys[2] = {bm - br, bm + br};
                for (const mpq_class& x : xs)
                    for (const mpq_class& y : ys) {
                        const mpq_class v = x / y;
                        BOOST_TEST((mq - rq <= v && v <= mq + rq));
                    }
            } else {
                BOOST_TEST(!(sgn(bm - br) == sgn(bm + br) && sgn(bm - br) != 0 && br < abs(bm) / 2));
            }
            if (s.r < HUGE_VAL) {
                BOOST_TEST(sgn(am - ar) > 0);
                const mpq_class ms = mpq_class(s.m.h) + mpq_class(s.m.l), rs(s.r);
                const mpq_class xs[2] = {am - ar, am + ar};
                for (const mpq_class& x : xs) BOOST_TEST(((ms - rs) * (ms - rs) <= x && x <= (ms + rs) * (ms + rs)));
            } else {
                BOOST_TEST(!(ar < am / 2));
            }
        }
    }
    BOOST_TEST(finite > n);
}

BOOST_AUTO_TEST_CASE(fast_closed_forms_are_the_exact_bits) {
    const std::uint64_t seed = alhazen_test::test_seed("fast_closed_forms_are_the_exact_bits", 0xc105);
    long compared = 0;
    for (datasets::Family f : datasets::all_families()) {
        if (!family_is_degenerate(f) && f != datasets::Family::shadow_boundary_near &&
            f != datasets::Family::parallel_near && f != datasets::Family::on_sphere_near)
            continue;
        for (long i = 0; i < alhazen_test::iterations(150); ++i)
            check_fast_bits(datasets::make_case(f, seed, static_cast<std::uint64_t>(i)),
                            std::string(datasets::family_name(f)) + " #" + std::to_string(i), compared);
    }
    std::mt19937_64 g(seed);
    for (long i = 0; i < alhazen_test::iterations(3000); ++i) check_fast_bits(grid_query(g), "grid #" + std::to_string(i), compared);
    std::printf("closed forms compared bit for bit: %ld\n", compared);
    BOOST_TEST(compared > alhazen_test::iterations(500));  // the volume scales with ALHAZEN_TEST_MULTIPLIER
}

BOOST_AUTO_TEST_CASE(squares_are_never_proved_nonsquare) {
    std::mt19937_64 g(alhazen_test::test_seed("squares_are_never_proved_nonsquare", 0x5a));
    std::uniform_int_distribution<int> c(-40, 40);
    long proved = 0, nonsq = 0;
    for (long it = 0; it < alhazen_test::iterations(2000); ++it) {
        DoubleQuery q;
        for (int i = 0; i < 3; ++i) {
            q.l[i] = std::ldexp(static_cast<double>(c(g)), c(g) / 8);
            q.center[i] = std::ldexp(static_cast<double>(c(g)), c(g) / 8);
            q.l[i] += q.center[i];
        }
        mpq_class k = 0;
        for (int i = 0; i < 3; ++i) {
            const mpq_class d = mpq_class(q.l[i]) - mpq_class(q.center[i]);
            k += d * d;
        }
        mpq_class num(k.get_num()), den(k.get_den());
        const bool square = mpz_perfect_square_p(num.get_num_mpz_t()) && mpz_perfect_square_p(den.get_num_mpz_t());
        const bool p = nonsquare_proved(q, 0);
        if (square) BOOST_TEST(!p);
        if (!square) {
            ++nonsq;
            proved += p;
        }
    }
    std::printf("non-squares proved: %ld / %ld\n", proved, nonsq);
    BOOST_TEST(proved >= nonsq * 95 / 100);
}

BOOST_AUTO_TEST_CASE(certified_fallbacks_are_counted_per_reason) {
    const std::uint64_t seed = alhazen_test::test_seed("certified_fallbacks_are_counted_per_reason", 0xfb);
    CertifiedStats st;
    for (datasets::Family f : datasets::all_families())
        for (int i = 0; i < 40; ++i) solve_certified(to_query(datasets::make_case(f, seed, static_cast<std::uint64_t>(i))), {}, &st);
    std::uint64_t sum = 0;
    for (int r = 0; r < fallback_reason_count; ++r) sum += st.fallback_by_reason[r];
    BOOST_TEST(sum == st.solve_fallbacks);
    BOOST_TEST(st.expansion_classified > 0u);
    BOOST_TEST(st.fallbacks(FallbackReason::options) == 0u);
    // Asking for the algebraic description is an exact answer by design: reason `options`.
    CertifiedStats s2;
    SolveOptions alg;
    alg.want_algebraic = true;
    solve_certified(to_query(datasets::make_case(datasets::Family::generic_near, seed, 0)), alg, &s2);
    BOOST_TEST(s2.solve_fallbacks == 1u);
    BOOST_TEST(s2.fallbacks(FallbackReason::options) == 1u);
    BOOST_TEST(std::string(to_string(FallbackReason::irrationality)) == "irrationality");
}

namespace {

// Checks closed_facts in integers against the modular + GMP computation and the exact solution
// for one reflecting closed-form query; counts the cases decided in integers.
void check_integer_facts(const DoubleQuery& q, const std::string& ctx, long& checked, long& in_integers,
                         long& rational_coordinates) {
    FilterValues fv;
    const Classification cls = classify_filtered(q, fv, [&q] { return classify(to_query(q)); });
    ClosedKind ck;
    if (cls.status != Status::reflects || !fv.ok || !closed_kind_of(cls.flags, ck)) return;
    ClosedN cn;
    if (!closed_form_n<false>(q, exact_diffs(q, 1.0 / fv.up), fv.up, ck, cn)) return;
    ClosedFacts a, b;
    const bool da = closed_facts(q, ck, cn, true, a), db = closed_facts(q, ck, cn, true, b, false);
    IntQuery iq;
    const bool small = int_query(q, iq);
    ++checked;
    BOOST_TEST_CONTEXT(ctx) {
        if (db) {
            BOOST_TEST(da);  // the integers never decline what GMP decides
            for (int i = 0; i < 3; ++i) {
                BOOST_TEST(a.rational[i] == b.rational[i]);
                if (a.rational[i] && b.rational[i]) BOOST_TEST(a.text[i].text() == b.text[i].text());
            }
        }
        if (!da) return;
        if (small) ++in_integers;
        // Every rational coordinate's text is the exact coordinate; the others are irrational:
        // not equal to the rational midpoint of their enclosure (an irrational value never is).
        core::ExactSolution sol = core::exact_solution(to_query(q));
        for (int i = 0; i < 3; ++i) {
            if (a.rational[i]) {
                ++rational_coordinates;
                const auto t = alhazen_test::parse_exact_text(a.text[i].text());
                BOOST_TEST_REQUIRE(t.has_value());
                BOOST_TEST(core::coordinate_sign(sol, i, *t) == 0, "rational coordinate " << i << " " << a.text[i].text());
            } else {
                const mpq_class mid = mpq_class(cn.n[i].m.h) + mpq_class(cn.n[i].m.l);
                BOOST_TEST(core::coordinate_sign(sol, i, mid) != 0);
            }
        }
    }
}

// A pole query from the dataset's construction, rescaled by 2^k (k > 0 leaves the integers
// V unchanged, the unit 2^e moves): the facts do not depend on the unit.
DoubleQuery scaled(DoubleQuery q, int k) {
    for (int i = 0; i < 3; ++i) {
        q.s[i] = std::ldexp(q.s[i], k);
        q.l[i] = std::ldexp(q.l[i], k);
        q.center[i] = std::ldexp(q.center[i], k);
    }
    q.radius = std::ldexp(q.radius, k);
    return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(integer_closed_facts_equal_gmp_and_the_exact_solution) {
    const std::uint64_t seed = alhazen_test::test_seed("integer_closed_facts_equal_gmp_and_the_exact_solution", 0x1a7);
    long checked = 0, in_integers = 0, rational = 0;
    using F = datasets::Family;
    for (F f : {F::parallel, F::shadow_boundary, F::pole, F::repeated_root, F::on_sphere})
        for (long i = 0; i < alhazen_test::iterations(200); ++i) {
            const DoubleQuery q = datasets::make_case(f, seed, static_cast<std::uint64_t>(i));
            const std::string ctx = std::string(datasets::family_name(f)) + " #" + std::to_string(i);
            check_integer_facts(q, ctx, checked, in_integers, rational);
            if (f == F::pole && i % 10 == 0) check_integer_facts(scaled(q, i % 20 == 0 ? -40 : 37), ctx + " scaled", checked, in_integers, rational);
        }
    std::mt19937_64 g(seed);
    for (long i = 0; i < alhazen_test::iterations(3000); ++i)
        check_integer_facts(grid_query(g), "grid #" + std::to_string(i), checked, in_integers, rational);
    std::printf("closed-form facts checked: %ld, decided in integers %ld, rational coordinates %ld\n", checked,
                in_integers, rational);
    // The volume happened (624 checked at the default seed and multiplier 1, 149 at the
    // sanitizer script's 0.25): a fifth of margin for other seeds.
    BOOST_TEST(checked > alhazen_test::iterations(500));
    BOOST_TEST(in_integers * 10 > checked * 9);  // the dataset and grid inputs are small dyadics
    BOOST_TEST(rational * 2 > checked);  // grazing points, rational parallel and pole solutions
}

BOOST_AUTO_TEST_CASE(pole_zero_coordinates_are_the_exact_paths) {
    const std::uint64_t seed = alhazen_test::test_seed("pole_zero_coordinates_are_the_exact_paths", 0x90e);
    SolveOptions noenc;
    noenc.want_enclosure = false;
    long zeros = 0, poles = 0;
    for (long i = 0; i < alhazen_test::iterations(1500); ++i) {
        const DoubleQuery q = datasets::make_case(datasets::Family::pole, seed, static_cast<std::uint64_t>(i));
        const Result ex = solve_exact(to_query(q), noenc);
        if (ex.classification.status != Status::reflects || !ex.classification.flags.has(Flag::pole)) continue;
        ++poles;
        BOOST_TEST_CONTEXT("pole #" << i) {
            for (int k = 0; k < 3; ++k) {
                // N_k = 0 decided by the exact sign; then the exact path's N_k is +0 (RN(0)).
                const bool zero = core::exact_coordinate_sign(to_query(q), k, mpq_class(0)) == 0;
                BOOST_TEST(pole_coordinate_is_zero(q, k) == zero);
                if (zero) {
                    ++zeros;
                    BOOST_TEST(ex.n[k] == 0.0);
                    BOOST_TEST(!std::signbit(ex.n[k]));
                }
            }
        }
        const Result c = solve_certified(to_query(q));
        BOOST_TEST(std::memcmp(c.n.data(), ex.n.data(), sizeof(double) * 3) == 0);
    }
    std::printf("pole cases %ld, coordinates exactly 0: %ld\n", poles, zeros);
    BOOST_TEST(poles > alhazen_test::iterations(1000));
    BOOST_TEST(zeros > 0);
}

BOOST_AUTO_TEST_CASE(q128_text_is_gmps_canonical_text) {
    // Q128 (degenerate_int.hpp) reduction and q_text against mpq_class's canonical text, with
    // numerators and denominators up to ~2^120 and the power of two 2^e on either side.
    std::mt19937_64 g(alhazen_test::test_seed("q128_text_is_gmps_canonical_text", 0x9128));
    std::uniform_int_distribution<int> bits(0, 120), ex(-130, 130);
    auto big = [&](int b) {
        const i128 v = static_cast<i128>((static_cast<u128>(g()) << 64 | g()) >> (128 - b - 1));
        return v == 0 ? i128(1) : v;
    };
    auto mpz_of = [](i128 v) {
        const u128 m = mag(v);
        mpz_class z = mpz_class(static_cast<unsigned long>(m >> 64));
        z <<= 64;
        z += mpz_class(static_cast<unsigned long>(static_cast<std::uint64_t>(m)));
        return v < 0 ? mpz_class(-z) : z;
    };
    long written = 0;
    for (long it = 0; it < alhazen_test::iterations(4000); ++it) {
        const i128 n = (g() % 2 ? 1 : -1) * (g() % 8 == 0 ? i128(0) : big(bits(g))), d = big(bits(g));
        const int e = ex(g);
        const Q128 v = q_make(n, d);
        BOOST_TEST_REQUIRE(v.ok);
        mpq_class want(mpz_of(n), mpz_of(d));
        want.canonicalize();
        if (e >= 0) want *= mpq_class(mpz_class(1) << e);
        else want /= mpq_class(mpz_class(1) << -e);
        std::string t;
        if (!q_text(v, e, t)) {  // declines only beyond 126 bits
            BOOST_TEST((mpz_sizeinbase(want.get_num_mpz_t(), 2) >= 126 || mpz_sizeinbase(want.get_den_mpz_t(), 2) >= 126));
            continue;
        }
        ++written;
        BOOST_TEST(t == want.get_str(10));
        const Q128 w = q_add(q_mul(v, q_make(3, 7)), q_make(-1, 5));  // exact or not ok
        if (w.ok) {
            mpq_class ww = mpq_class(mpz_of(n), mpz_of(d)) * mpq_class(3, 7) - mpq_class(1, 5);
            ww.canonicalize();
            BOOST_TEST(mpz_of(w.n) == ww.get_num());
            BOOST_TEST(mpz_of(w.d) == ww.get_den());
        }
    }
    BOOST_TEST(written > alhazen_test::iterations(2000));
    BOOST_TEST((isqrt128((u128(1) << 120) - 1) == (u128(1) << 60) - 1));  // floor(sqrt(2^120 - 1))
    BOOST_TEST((isqrt128(u128(1) << 120) == u128(1) << 60));
}

BOOST_AUTO_TEST_CASE(grazing_zero_coordinates_are_exact) {
    // grazing_coordinate_is_zero in integers (small inputs) against the exact sign of T_i.
    const std::uint64_t seed = alhazen_test::test_seed("grazing_zero_coordinates_are_exact", 0x62a);
    long grazing = 0, zeros = 0;
    for (long i = 0; i < alhazen_test::iterations(600); ++i) {
        const DoubleQuery q = datasets::make_case(datasets::Family::shadow_boundary, seed, static_cast<std::uint64_t>(i));
        const Classification cls = classify(to_query(q));
        if (cls.status != Status::reflects || !cls.flags.has(Flag::grazing)) continue;
        ++grazing;
        for (int k = 0; k < 3; ++k) {
            const bool zero = core::exact_coordinate_sign(to_query(q), k, mpq_class(0)) == 0;
            BOOST_TEST(grazing_coordinate_is_zero(q, k) == zero, "shadow_boundary #" << i << " T_" << k);
            zeros += zero;
        }
    }
    std::printf("grazing cases %ld, coordinates exactly 0: %ld\n", grazing, zeros);
    BOOST_TEST(grazing > alhazen_test::iterations(200));
    BOOST_TEST(zeros > 0);
}

BOOST_AUTO_TEST_CASE(tangent_line_proof_from_integer_residues) {
    const std::uint64_t seed = alhazen_test::test_seed("tangent_line_proof_from_integer_residues", 0x7a9);
    long tangent = 0, proved = 0;
    for (long i = 0; i < alhazen_test::iterations(600); ++i) {
        const DoubleQuery q = datasets::make_case(datasets::Family::shadow_boundary, seed, static_cast<std::uint64_t>(i));
        const Classification cls = classify(to_query(q));
        if (cls.status != Status::reflects || !cls.flags.empty()) continue;  // the tangent-line half
        ++tangent;
        const bool a = tangent_line_root_irrational(q), b = tangent_line_root_irrational(q, false);
        BOOST_TEST(a == b, "shadow_boundary #" << i);
        proved += a;
    }
    std::printf("tangent-line cases %ld, proved irrational %ld\n", tangent, proved);
    BOOST_TEST(tangent > alhazen_test::iterations(200));
    BOOST_TEST(proved * 100 >= tangent * 99);
}
