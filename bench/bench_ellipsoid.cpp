// alhazen_bench_ellipsoid — time per query of the ellipsoid solver beside the sphere solver on
// the GNSS families, in one run (docs/ellipsoid.md, "Timing").  For each family it takes the
// family's receivers and transmitters and solves them (1) on the family's sphere with the sphere
// solver, certified and fast; (2) on WGS84 with the ellipsoid solver, certified and fast (records
// that do not reflect on WGS84 are skipped), and prints the median and p90 microseconds per query
// and the ratios; it also prints the fast path's error against the certified N on WGS84 in ulps
// (max, and the share within 1 ulp) and in metres; and (3) the exact paths (the sphere's GMP/CGAL
// path and the ellipsoid's MPFR path, no floating-point filter) on the first `exact_count`
// reflecting queries of each family.
// Usage: alhazen_bench_ellipsoid [queries_per_family] [seed] [exact_count]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "datasets/families.hpp"

using namespace alhazen;

namespace {

double now_us() {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Stat {
    double median = 0, p90 = 0;
};

Stat stat(std::vector<double> v) {
    Stat s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    s.median = v[v.size() / 2];
    s.p90 = v[std::min(v.size() - 1, v.size() * 9 / 10)];
    return s;
}

std::int64_t ordinal(double x) {
    std::int64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i < 0 ? -(i & 0x7fffffffffffffff) : i;
}

volatile double sink = 0;

}  // namespace

int main(int argc, char** argv) {
    const int count = argc > 1 ? std::atoi(argv[1]) : 300;
    const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 7;
    const int exact_count = argc > 3 ? std::atoi(argv[3]) : 30;
    Point wgs;
    ellipsoid_datum("wgs84", wgs);
    std::printf("%-14s %6s | %22s %22s %8s | %20s %20s\n", "family", "n", "certified us (med/p90)", "", "ratio",
                "fast us (med)", "");
    std::printf("%-14s %6s | %11s %11s %11s %8s | %10s %10s %8s\n", "", "", "sphere", "", "WGS84", "W/S",
                "sphere", "WGS84", "W/S");
    for (datasets::Family f : {datasets::Family::gnss_leo, datasets::Family::gnss_aircraft,
                               datasets::Family::gnss_surface}) {
        std::vector<double> cs, ce, fs, fe, xs, xe;
        CertifiedStats st;
        long max_ulps = 0, within1 = 0, cmp = 0, nan = 0;
        double max_m = 0;
        for (int i = 0; i < count; ++i) {
            const DoubleQuery dq = datasets::make_case(f, seed, static_cast<std::uint64_t>(i));
            const Query q = to_query(dq);
            EllipsoidQuery e;
            e.s = q.s;
            e.l = q.l;
            e.center = q.center;
            e.axes = wgs;
            if (classify_ellipsoid(e).status != Status::reflects || classify(q).status != Status::reflects) continue;
            double t0 = now_us();
            Result rs = solve(q, Path::certified);
            double t1 = now_us();
            Result re = solve_ellipsoid(e, Path::certified, SolveOptions{}, &st);
            double t2 = now_us();
            FastResult a = solve_fast(dq);
            double t3 = now_us();
            FastResult b = solve_ellipsoid_fast(e);
            double t4 = now_us();
            sink = sink + rs.n[0] + re.n[0] + a.n[0] + b.n[0];
            if (static_cast<int>(xs.size()) < exact_count) {
                const double u0 = now_us();
                Result xa = solve(q, Path::exact);
                const double u1 = now_us();
                Result xb = solve_ellipsoid(e, Path::exact);
                const double u2 = now_us();
                sink = sink + xa.n[0] + xb.n[0];
                xs.push_back(u1 - u0);
                xe.push_back(u2 - u1);
            }
            cs.push_back(t1 - t0);
            ce.push_back(t2 - t1);
            fs.push_back(t3 - t2);
            fe.push_back(t4 - t3);
            if (!(std::isfinite(b.n[0]) && std::isfinite(b.n[1]) && std::isfinite(b.n[2]))) {
                ++nan;  // the fast path declined (no evidence of quadratic convergence)
                continue;
            }
            double d2 = 0;
            long worst = 0;
            for (int k = 0; k < 3; ++k) {
                worst = std::max<long>(worst, static_cast<long>(std::llabs(ordinal(b.n[k]) - ordinal(re.n[k]))));
                d2 += (b.n[k] - re.n[k]) * (b.n[k] - re.n[k]);
            }
            max_ulps = std::max(max_ulps, worst);
            within1 += worst <= 1;
            max_m = std::max(max_m, std::sqrt(d2));
            ++cmp;
        }
        const Stat a = stat(cs), b = stat(ce), c = stat(fs), d = stat(fe);
        std::printf("%-14s %6ld | %5.1f/%5.1f %11s %5.1f/%5.1f %8.1f | %10.2f %10.2f %8.1f\n", datasets::family_name(f),
                    cmp, a.median, a.p90, "", b.median, b.p90, b.median / a.median, c.median, d.median,
                    d.median / c.median);
        const Stat xa = stat(xs), xb = stat(xe);
        std::printf("%-14s exact (first %zu): sphere %.1f us, WGS84 %.1f us (median), W/S %.1f\n", "", xs.size(),
                    xa.median, xb.median, xa.median > 0 ? xb.median / xa.median : 0.0);
        std::printf("%-14s fast WGS84 vs certified: %ld NaN; of the others max %ld ulp, %.1f%% within 1 ulp, max %.3g m\n",
                    "", nan, max_ulps, cmp ? 100.0 * static_cast<double>(within1) / static_cast<double>(cmp) : 0.0, max_m);
        std::printf("%-14s certified WGS84: %llu queries, fallback rate %.3g (%llu to the MPFR path;", "",
                    static_cast<unsigned long long>(st.queries),
                    st.queries ? static_cast<double>(st.solve_fallbacks) / static_cast<double>(st.queries) : 0.0,
                    static_cast<unsigned long long>(st.solve_fallbacks));
        for (int k = 0; k < fallback_reason_count; ++k)
            if (st.fallback_by_reason[k])
                std::printf(" %s %llu", to_string(static_cast<FallbackReason>(k)),
                            static_cast<unsigned long long>(st.fallback_by_reason[k]));
        std::printf("), %llu continued in MPFR from the filter's point, %llu classifications by GMP\n",
                    static_cast<unsigned long long>(st.continued), static_cast<unsigned long long>(st.classify_fallbacks));
    }
    return 0;
}
