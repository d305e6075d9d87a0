// Tests of the SIMD batch path (src/paths/simd_kernel-inl.h, simd_fast.cpp, fast_soa.cpp;
// docs/paths.md, "SIMD batch path").  The expected answers come from the scalar fast path
// (fast.cpp), an independent implementation: for EVERY instruction set Highway compiled and
// this CPU runs (simd_targets(), the one-lane scalar fallback included), the kernel's outputs
// -- status, flags and the three doubles of N, compared bit for bit (memcmp: signed zeros
// too) -- equal those of the scalar instantiation with the same arithmetic (FMA iff the
// target has it), on every dataset family and on every kind of seeded random input, in
// batches whose size is not a multiple of the lane count.  Not vacuous: on the generic
// families the vector code itself must decide most queries on every target (else every
// answer would be the scalar path's and the comparison would prove nothing).  The public
// entry points (solve_fast_soa, solve_fast_batch) equal solve_fast; an empty batch touches
// nothing; a NaN input throws solve_fast's exception after the earlier outputs are written.
#define BOOST_TEST_MODULE paths_simd_batch
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "datasets/families.hpp"
#include "paths/fma_dispatch.hpp"
#include "paths/paths_internal.hpp"
#include "paths/simd_fast.hpp"
#include "support/random.hpp"
#include "support/random_cases.hpp"
#include "support/tiny_sphere.hpp"

using namespace alhazen;

namespace {

// The queries as arrays, and room for the answers.
struct Soa {
    std::vector<double> a[10];
    std::vector<Status> status;
    std::vector<std::uint16_t> flags;
    std::vector<double> n[3];
    explicit Soa(const std::vector<DoubleQuery>& qs) {
        for (const DoubleQuery& q : qs) {
            for (int j = 0; j < 3; ++j) {
                a[j].push_back(q.s[j]);
                a[3 + j].push_back(q.l[j]);
                a[6 + j].push_back(q.center[j]);
            }
            a[9].push_back(q.radius);
        }
        status.assign(qs.size(), Status::invalid);
        flags.assign(qs.size(), 0xffff);
        for (auto& v : n) v.assign(qs.size(), -1.0);
    }
    FastSoaInput in(std::size_t first, std::size_t count) const {
        return FastSoaInput{a[0].data() + first, a[1].data() + first, a[2].data() + first, a[3].data() + first,
                            a[4].data() + first, a[5].data() + first, a[6].data() + first, a[7].data() + first,
                            a[8].data() + first, a[9].data() + first, count};
    }
    FastSoaOutput out(std::size_t first) {
        return FastSoaOutput{status.data() + first, flags.data() + first, n[0].data() + first,
                             n[1].data() + first, n[2].data() + first};
    }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Checks answer i of s against `expect`; returns true when equal bit for bit.
bool equal_answer(const Soa& s, std::size_t i, const FastResult& expect) {
    return s.status[i] == expect.classification.status && s.flags[i] == expect.classification.flags.bits &&
           same_bits(s.n[0][i], expect.n[0]) && same_bits(s.n[1][i], expect.n[1]) &&
           same_bits(s.n[2][i], expect.n[2]);
}

// Runs the kernel of the current target over qs in pieces of the given sizes (cycled) and
// compares every answer with the scalar instantiation `fma`; returns the number the kernel decided.
std::size_t check_kernel(const std::vector<DoubleQuery>& qs, bool fma, const std::string& what) {
    static const std::size_t pieces[] = {1, 3, 5, 7, 9, 13, 255, 256, 257, 600};
    Soa s(qs);
    std::size_t decided = 0, first = 0;
    for (int p = 0; first < qs.size(); p = (p + 1) % 10) {
        const std::size_t m = std::min(pieces[p], qs.size() - first);
        decided += paths::solve_fast_soa_kernel(s.in(first, m), s.out(first));
        first += m;
    }
    std::size_t bad = 0;
    for (std::size_t i = 0; i < qs.size(); ++i) {
        const FastResult e = paths::solve_fast_instantiation(qs[i], fma);
        if (!equal_answer(s, i, e) && ++bad <= 5)
            BOOST_ERROR(what << " #" << i << ": kernel status " << static_cast<int>(s.status[i]) << " flags "
                             << s.flags[i] << " n " << s.n[0][i] << ' ' << s.n[1][i] << ' ' << s.n[2][i]
                             << ", scalar " << static_cast<int>(e.classification.status) << ' '
                             << e.classification.flags.bits << ' ' << e.n[0] << ' ' << e.n[1] << ' ' << e.n[2]);
    }
    BOOST_TEST(bad == 0u, what << ": " << bad << " answers differ");
    return decided;
}

bool is_generic(datasets::Family f) {
    using F = datasets::Family;
    return f == F::generic_near || f == F::generic_mid || f == F::generic_far || f == F::generic_offcenter ||
           f == F::gnss_leo || f == F::gnss_aircraft || f == F::gnss_surface || f == F::gnss_offcenter;
}

std::vector<DoubleQuery> family_queries(datasets::Family f, std::uint64_t seed, long count) {
    std::vector<DoubleQuery> qs;
    for (long i = 0; i < count; ++i) qs.push_back(datasets::make_case(f, seed, static_cast<std::uint64_t>(i)));
    return qs;
}

std::vector<DoubleQuery> random_queries(alhazen_test::RandomKind kind, std::uint64_t seed, long count) {
    alhazen_test::RandomCases g(seed);
    std::vector<DoubleQuery> qs;
    for (long i = 0; i < count; ++i) {
        const alhazen_test::ExactCase e = g.next(kind);
        DoubleQuery dq;
        for (int j = 0; j < 3; ++j) {
            dq.s[j] = e.s[j].get_d();
            dq.l[j] = e.l[j].get_d();
            dq.center[j] = e.c[j].get_d();
        }
        dq.radius = e.r.get_d();
        qs.push_back(dq);
    }
    return qs;
}

// Restores Highway's normal target choice when a test ends.
struct TargetGuard {
    ~TargetGuard() { paths::simd_force_target(0); }
};

}  // namespace

BOOST_AUTO_TEST_CASE(every_target_is_bit_identical_to_the_scalar_fast_path) {
    const std::uint64_t seed = alhazen_test::test_seed("every_target_is_bit_identical_to_the_scalar_fast_path", 0x51d);
    const std::vector<std::int64_t> targets = paths::simd_targets();
    BOOST_TEST_REQUIRE(targets.size() >= 1u);
    TargetGuard guard;
    const long per_family = alhazen_test::iterations(600), per_kind = alhazen_test::iterations(600);
    std::vector<std::vector<DoubleQuery>> fam, rnd;
    for (datasets::Family f : datasets::all_families()) fam.push_back(family_queries(f, seed, per_family));
    for (int k = 0; k < static_cast<int>(alhazen_test::RandomKind::count); ++k)
        rnd.push_back(random_queries(static_cast<alhazen_test::RandomKind>(k), seed + 1, per_kind));
    bool saw_scalar = false, saw_fma = false;
    for (std::int64_t t : targets) {
        paths::simd_force_target(t);
        const std::string name = paths::simd_target_name();
        const bool fma = paths::simd_kernel_fma();
        saw_scalar = saw_scalar || name == "SCALAR" || name == "EMU128";
        saw_fma = saw_fma || fma;
        // A kernel with FMA runs only on a CPU with it, where the scalar FMA instantiation runs too.
        BOOST_TEST_REQUIRE((!fma || paths::cpu_has_fma()), name);
        std::size_t generic_total = 0, generic_decided = 0;
        for (std::size_t fi = 0; fi < fam.size(); ++fi) {
            const datasets::Family f = datasets::all_families()[fi];
            const std::size_t d = check_kernel(fam[fi], fma, name + " " + datasets::family_name(f));
            if (is_generic(f)) {
                generic_total += fam[fi].size();
                generic_decided += d;
            }
        }
        std::size_t rnd_decided = 0, rnd_total = 0;
        for (std::size_t k = 0; k < rnd.size(); ++k) {
            rnd_decided += check_kernel(rnd[k], fma, name + " random " +
                                                         alhazen_test::kind_name(static_cast<alhazen_test::RandomKind>(k)));
            rnd_total += rnd[k].size();
        }
        std::printf("target %s (fma %d): the vector code decided %zu of %zu generic/GNSS queries, %zu of %zu random\n",
                    name.c_str(), fma ? 1 : 0, generic_decided, generic_total, rnd_decided, rnd_total);
        BOOST_TEST(generic_decided * 10 >= generic_total * 9, name);  // >= 90%: the comparison is not vacuous
    }
    // The machine's own FMA choice is among the targets tested (every x86-64 CPU has the scalar one).
    BOOST_TEST(saw_scalar);
    BOOST_TEST(saw_fma == paths::cpu_has_fma());
}

// The shape where the fast path's a-posteriori error bound decides (docs/paths.md, "Fast path: the
// a-posteriori error bound"): a tiny sphere with C nearly on the segment SL.  The kernel must accept
// a Newton step exactly where the scalar path does (same bits), and send the rest to it.  R/|S-C| in
// 2^-(8..25): small enough that the bound rejects steps, large enough for the static filter.
BOOST_AUTO_TEST_CASE(every_target_is_bit_identical_on_the_tiny_sphere_near_the_segment) {
    const std::uint64_t seed = alhazen_test::test_seed("every_target_is_bit_identical_on_the_tiny_sphere", 0x7e5);
    const std::vector<DoubleQuery> qs = alhazen_test::tiny_sphere_on_segment_queries(seed, alhazen_test::iterations(2000), 8, 18);
    TargetGuard guard;
    for (std::int64_t t : paths::simd_targets()) {
        paths::simd_force_target(t);
        const std::string name = paths::simd_target_name();
        const std::size_t d = check_kernel(qs, paths::simd_kernel_fma(), name + " tiny sphere near SL");
        std::printf("target %s: the vector code decided %zu of %zu tiny-sphere queries\n", name.c_str(), d, qs.size());
        BOOST_TEST(d > 0u, name);  // some lanes are decided in the kernel ...
        BOOST_TEST(d < qs.size(), name);  // ... and the bound sends others to the scalar path
    }
}

BOOST_AUTO_TEST_CASE(public_entry_points_equal_solve_fast) {
    const std::uint64_t seed = alhazen_test::test_seed("public_entry_points_equal_solve_fast", 0xb47);
    std::vector<DoubleQuery> qs;
    const long per_family = alhazen_test::iterations(60);
    for (datasets::Family f : datasets::all_families())  // families interleaved: mixed lanes in each vector
        for (long i = 0; i < per_family; ++i)
            qs.push_back(datasets::make_case(f, seed, static_cast<std::uint64_t>(i)));
    std::vector<DoubleQuery> mixed;
    const std::size_t nf = datasets::family_count;
    for (long i = 0; i < per_family; ++i)
        for (std::size_t f = 0; f < nf; ++f) mixed.push_back(qs[f * static_cast<std::size_t>(per_family) + i]);
    mixed.pop_back();  // not a multiple of any lane count or of the block size
    // Under every target the machine runs: where the kernel's FMA choice is not solve_fast's, the
    // public entry points must take the scalar loop instead, and still give solve_fast's answers.
    TargetGuard guard;
    for (std::int64_t t : paths::simd_targets()) {
        paths::simd_force_target(t);
        const std::string name = paths::simd_target_name();
        Soa s(mixed);
        solve_fast_soa(s.in(0, mixed.size()), s.out(0));
        const std::vector<FastResult> b1 = solve_fast_batch(mixed, 1), b2 = solve_fast_batch(mixed, 2);
        BOOST_TEST_REQUIRE(b1.size() == mixed.size());
        BOOST_TEST_REQUIRE(b2.size() == mixed.size());
        std::size_t bad = 0;
        for (std::size_t i = 0; i < mixed.size(); ++i) {
            const FastResult e = solve_fast(mixed[i]);
            const bool ok = equal_answer(s, i, e) && b1[i].classification.status == e.classification.status &&
                            b1[i].classification.flags == e.classification.flags &&
                            std::memcmp(b1[i].n.data(), e.n.data(), sizeof e.n) == 0 &&
                            b2[i].classification.status == e.classification.status &&
                            b2[i].classification.flags == e.classification.flags &&
                            std::memcmp(b2[i].n.data(), e.n.data(), sizeof e.n) == 0;
            if (!ok && ++bad <= 5) BOOST_ERROR(name << ": query #" << i << " differs from solve_fast");
        }
        BOOST_TEST(bad == 0u, name);
    }
}

BOOST_AUTO_TEST_CASE(empty_batches_touch_nothing) {
    solve_fast_soa(FastSoaInput{}, FastSoaOutput{});  // null arrays, n = 0
    BOOST_TEST(paths::solve_fast_soa_kernel(FastSoaInput{}, FastSoaOutput{}) == 0u);
    BOOST_TEST(solve_fast_batch({}, 1).empty());
    BOOST_TEST(solve_fast_batch({}, 2).empty());
}

BOOST_AUTO_TEST_CASE(a_nan_input_throws_after_the_earlier_outputs) {
    std::vector<DoubleQuery> qs = family_queries(datasets::Family::generic_mid, 7, 11);
    qs[6].l[1] = std::nan("");
    Soa s(qs);
    BOOST_CHECK_THROW(solve_fast_soa(s.in(0, qs.size()), s.out(0)), std::invalid_argument);
    for (std::size_t i = 0; i < 6; ++i) BOOST_TEST(equal_answer(s, i, solve_fast(qs[i])), "query " << i);
    BOOST_CHECK_THROW(solve_fast_batch(qs, 2), std::invalid_argument);
}
