// Rigorous distance bound and exact comparison; the argument is in distance.hpp.
#include "datasets/distance.hpp"

#include <gmp.h>
#include <mpfr.h>

#include <cmath>

namespace alhazen::datasets {

double distance_upper(const std::array<double, 3>& a, const std::array<double, 3>& n) noexcept {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(a[i]) || !std::isfinite(n[i])) return INFINITY;
    if (a == n) return 0;
    mpfr_t d, sum;
    mpfr_init2(d, 64);
    mpfr_init2(sum, 64);
    mpfr_set_zero(sum, 1);
    for (int i = 0; i < 3; ++i) {
        mpfr_set_d(d, a[i], MPFR_RNDN);          // exact: 64 >= 53 bits
        mpfr_sub_d(d, d, n[i], MPFR_RNDA);       // |result| >= |a_i - n_i|
        mpfr_sqr(d, d, MPFR_RNDU);               // >= (a_i - n_i)^2
        mpfr_add(sum, sum, d, MPFR_RNDU);
    }
    mpfr_sqrt(sum, sum, MPFR_RNDU);
    const double out = mpfr_get_d(sum, MPFR_RNDU);  // +inf on overflow: still an upper bound
    mpfr_clear(d);
    mpfr_clear(sum);
    return out;
}

bool distance_exceeds(const std::array<double, 3>& a, const std::array<double, 3>& n, double x) {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(a[i]) || !std::isfinite(n[i])) return true;
    if (distance_upper(a, n) <= x) return false;  // |a - n| <= the bound <= x
    mpq_t d, t, sum;
    mpq_init(d);
    mpq_init(t);
    mpq_init(sum);
    for (int i = 0; i < 3; ++i) {
        mpq_set_d(d, a[i]);  // exact
        mpq_set_d(t, n[i]);
        mpq_sub(d, d, t);
        mpq_mul(d, d, d);
        mpq_add(sum, sum, d);
    }
    mpq_set_d(t, x);
    mpq_mul(t, t, t);
    const bool over = mpq_cmp(sum, t) > 0;
    mpq_clear(d);
    mpq_clear(t);
    mpq_clear(sum);
    return over;
}

}  // namespace alhazen::datasets
