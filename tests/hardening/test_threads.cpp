// Thread safety of the library API (docs/threads.md): many threads call
// solve_exact, solve_certified, solve_fast, classify and parse_number on
// the SAME const queries at once, and every answer must equal the answer
// computed single-threaded before the threads start (deterministic
// comparison; under the `tsan` preset ThreadSanitizer also checks that no
// two threads touch shared memory without synchronisation).  solve_batch
// with 1, 2, 8 and 1000 threads (capped at max_threads = 256 by the worker
// pool, src/core/parallel.hpp) must give identical results, and so must
// concurrent solve_batch calls (each starts its own workers).  The pool
// itself (caps, thread start failures) is tests/hardening/test_pool.cpp.
//
// The queries cover the code paths with internal state worth racing on:
// generic irrational N (root isolation with CGAL, whose algebraic reals
// have non-atomic reference counts and must never be shared), rational N,
// the pole, parallel, S on the sphere, grazing, shadowed, invalid, huge and
// tiny magnitudes, non-double rational inputs, the algebraic description,
// and the CGAL isolation path (core::solve_exact_with(q, opt, false)).  Expected values come from the library itself, run
// sequentially: this test checks concurrency, not correctness (that is
// tests/core and tests/paths).
#define BOOST_TEST_MODULE hardening_threads
#include <boost/test/unit_test.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "core/exact_solver.hpp"
#include "support/random.hpp"

using namespace alhazen;

namespace {

bool tsan_build() {
#if defined(__SANITIZE_THREAD__)
    return true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
    return true;
#endif
#endif
    return false;
}

Query parse_query(const std::vector<std::string>& f) {
    std::vector<Number> v;
    for (const auto& t : f) {
        NumberParse p = parse_number(t);
        BOOST_REQUIRE_MESSAGE(p.ok, t << ": " << p.error);
        v.push_back(p.value);
    }
    Query q;
    q.s = {v[0], v[1], v[2]};
    q.l = {v[3], v[4], v[5]};
    if (v.size() == 10) {
        q.center = {v[6], v[7], v[8]};
        q.radius = v[9];
    }
    return q;
}

std::vector<Query> fixed_queries() {
    const std::vector<std::vector<std::string>> rows = {
        {"2", "0", "0", "0", "2", "0"},                       // generic, N = (h, h, 0)
        {"0.4", "2.2", "0", "2", "1", "0"},                   // rational N = (3/5, 4/5, 0)
        {"-2", "1", "0", "1", "1", "1"},                      // pole
        {"0.35", "1.2", "0", "1.25", "0", "0"},               // grazing
        {"-3", "0.5", "0", "3", "0", "0"},                    // shadowed
        {"2", "0", "0", "0", "0.5", "0"},                     // invalid
        {"3", "0", "0", "2", "0", "0"},                       // parallel
        {"1", "0", "0", "2", "2", "0"},                       // S on the sphere
        {"12", "10", "0", "10", "12", "0", "10", "10", "0", "1"},
        {"1e308", "0", "0", "0", "1e308", "0"},               // huge (non-double decimal)
        {"0x1p-1059", "0", "0", "0", "0x1p-1059", "0", "0", "0", "0", "0x1p-1060"},  // subnormal scale
        {"1/3", "5/7", "2", "-3/11", "4", "1/9"},             // rationals
        {"1e40", "3", "-2", "7", "1e-5", "2.5"},
    };
    std::vector<Query> out;
    for (const auto& r : rows) {
        out.push_back(parse_query(r));
        // Under ThreadSanitizer the exact path of the huge-magnitude queries (CGAL isolation of
        // ~4000-bit polynomials) needs ~2 GB of shadow memory per concurrent call: skip them there.
        if (tsan_build() && std::fabs(out.back().s[0].as_double()) > 1e30) out.pop_back();
    }
    return out;
}

std::vector<Query> random_queries(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-4.0, 4.0);
    std::vector<Query> out;
    while (out.size() < n) {
        DoubleQuery d;
        for (double& x : d.s) x = u(rng);
        for (double& x : d.l) x = u(rng);
        out.push_back(to_query(d));
    }
    return out;
}

bool same_result(const Result& a, const Result& b) {
    if (a.classification.status != b.classification.status || a.classification.flags != b.classification.flags)
        return false;
    if (a.classification.status != Status::reflects) return true;
    if (std::memcmp(a.n.data(), b.n.data(), sizeof(double) * 3) != 0 || a.n_exact != b.n_exact) return false;
    for (int i = 0; i < 3; ++i)
        if (a.enclosure[i].lo != b.enclosure[i].lo || a.enclosure[i].hi != b.enclosure[i].hi) return false;
    if (a.has_algebraic != b.has_algebraic) return false;
    if (a.has_algebraic)
        return a.algebraic.kind == b.algebraic.kind && a.algebraic.factor == b.algebraic.factor &&
               a.algebraic.lo == b.algebraic.lo && a.algebraic.hi == b.algebraic.hi &&
               a.algebraic.x_expression == b.algebraic.x_expression;
    return true;
}

bool same_fast(const FastResult& a, const FastResult& b) {
    return a.classification.status == b.classification.status && a.classification.flags == b.classification.flags &&
           std::memcmp(a.n.data(), b.n.data(), sizeof(double) * 3) == 0;
}

DoubleQuery as_double_query(const Query& q) {
    DoubleQuery d;
    for (int i = 0; i < 3; ++i) {
        d.s[i] = q.s[i].as_double();
        d.l[i] = q.l[i].as_double();
        d.center[i] = q.center[i].as_double();
    }
    d.radius = q.radius.as_double();
    return d;
}

}  // namespace

BOOST_AUTO_TEST_CASE(concurrent_calls_on_shared_const_queries) {
    const std::uint64_t seed = alhazen_test::test_seed("threads.shared", 0x7eadu);
    std::vector<Query> qs = fixed_queries();
    std::vector<Query> more = random_queries(static_cast<std::size_t>(alhazen_test::iterations(40)), seed);
    qs.insert(qs.end(), more.begin(), more.end());
    const std::vector<Query>& shared = qs;  // every thread reads the same objects

    SolveOptions o64, o_alg;
    o_alg.bits = 200;
    o_alg.want_algebraic = true;
    std::vector<Result> ex, ce, al, cg;
    std::vector<Classification> cl;
    std::vector<FastResult> fa;
    std::vector<std::string> texts;
    for (const Query& q : shared) {
        ex.push_back(solve_exact(q, o64));
        ce.push_back(solve_certified(q, o64));
        al.push_back(solve_exact(q, o_alg));
        cg.push_back(core::solve_exact_with(q, o64, false));  // CGAL isolation for every simple root
        cl.push_back(classify(q));
        fa.push_back(solve_fast(as_double_query(q)));
        texts.push_back(q.s[0].exact_text());
    }

    const unsigned nthreads = 8;
    const int rounds = 2;
    std::atomic<int> mismatches{0};
    std::atomic<bool> go{false};
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < nthreads; ++t) {
        pool.emplace_back([&, t] {
            while (!go.load(std::memory_order_acquire)) std::this_thread::yield();
            for (int r = 0; r < rounds; ++r) {
                // Each thread walks the queries in its own order, so different
                // threads work on the same query at the same time.
                for (std::size_t k = 0; k < shared.size(); ++k) {
                    std::size_t i = (k * (2 * t + 1) + t) % shared.size();
                    const Query& q = shared[i];
                    int bad = 0;
                    switch ((i + t + static_cast<unsigned>(r)) % 6) {
                        case 0: bad = !same_result(solve_exact(q, o64), ex[i]); break;
                        case 1: bad = !same_result(solve_certified(q, o64), ce[i]); break;
                        case 2: bad = !same_result(solve_exact(q, o_alg), al[i]); break;
                        case 4: bad = !same_result(core::solve_exact_with(q, o64, false), cg[i]); break;
                        case 3: {
                            Classification c = classify(q);
                            bad = c.status != cl[i].status || c.flags != cl[i].flags;
                            break;
                        }
                        default: {
                            bad = !same_fast(solve_fast(as_double_query(q)), fa[i]);
                            NumberParse p = parse_number(texts[i]);
                            bad = bad || !p.ok || p.value.exact_text() != texts[i];
                        }
                    }
                    if (bad) mismatches.fetch_add(1);
                }
            }
        });
    }
    go.store(true, std::memory_order_release);
    for (auto& th : pool) th.join();
    BOOST_TEST(mismatches.load() == 0);
    BOOST_TEST_MESSAGE(shared.size() << " shared queries, " << nthreads << " threads x " << rounds << " rounds");
}

BOOST_AUTO_TEST_CASE(solve_batch_is_independent_of_thread_count) {
    const std::uint64_t seed = alhazen_test::test_seed("threads.batch", 0xba7c4u);
    std::vector<Query> qs = random_queries(static_cast<std::size_t>(alhazen_test::iterations(600)), seed);
    std::vector<Query> fixed = fixed_queries();
    for (std::size_t i = 0; i < fixed.size(); ++i) qs.insert(qs.begin() + static_cast<long>(i * 37 % qs.size()), fixed[i]);
    for (Path path : {Path::certified, Path::exact}) {
        CertifiedStats s1, s2, s8, sk;
        std::vector<Result> r1 = solve_batch(qs, path, {}, 1, &s1);
        std::vector<Result> r2 = solve_batch(qs, path, {}, 2, &s2);
        std::vector<Result> r8 = solve_batch(qs, path, {}, 8, &s8);
        std::vector<Result> rk = solve_batch(qs, path, {}, 1000, &sk);  // capped at 256 workers
        BOOST_REQUIRE(r1.size() == qs.size());
        BOOST_REQUIRE(r2.size() == qs.size());
        BOOST_REQUIRE(r8.size() == qs.size());
        BOOST_REQUIRE(rk.size() == qs.size());
        std::size_t diff = 0;
        for (std::size_t i = 0; i < qs.size(); ++i) {
            diff += !same_result(r1[i], r2[i]) || !same_result(r1[i], r8[i]) || !same_result(r1[i], rk[i]);
            diff += !r1[i].error.empty();
            // Each slot holds the answer to its own query.
            if (i % 50 == 0) diff += !same_result(r1[i], solve(qs[i], path));
        }
        BOOST_TEST(diff == 0u, "path " << static_cast<int>(path) << ": " << diff << " results differ");
        BOOST_TEST(s1.queries == s2.queries);
        BOOST_TEST(s1.queries == s8.queries);
        BOOST_TEST(s1.solve_fallbacks == s8.solve_fallbacks);
        BOOST_TEST(s1.queries == sk.queries);
    }
    {
        // Two batches at once, from two threads of the caller, each with 4 workers.
        std::vector<Result> a, b;
        std::thread other([&] { a = solve_batch(qs, Path::certified, {}, 4); });
        b = solve_batch(qs, Path::certified, {}, 4);
        other.join();
        std::vector<Result> ref = solve_batch(qs, Path::certified, {}, 1);
        std::size_t diff = 0;
        for (std::size_t i = 0; i < qs.size(); ++i) diff += !same_result(a[i], ref[i]) || !same_result(b[i], ref[i]);
        BOOST_TEST(diff == 0u, "concurrent batches: " << diff << " results differ");
    }
    std::vector<DoubleQuery> dq;
    for (const Query& q : qs) dq.push_back(as_double_query(q));
    std::vector<FastResult> f1 = solve_fast_batch(dq, 1), f8 = solve_fast_batch(dq, 8);
    std::size_t diff = 0;
    for (std::size_t i = 0; i < dq.size(); ++i) diff += !same_fast(f1[i], f8[i]);
    BOOST_TEST(diff == 0u);
}
