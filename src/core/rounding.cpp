// alhazen core — exact correct rounding (see rounding.hpp for the proof).
#include "core/rounding.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <climits>
#include <stdexcept>

#include "core/exact_number.hpp"
#include "core/interval.hpp"
#include "core/number_text.hpp"

namespace alhazen::core {

namespace {

double mpfr_rn(const mpfr_t x) {
    if (mpfr_zero_p(x)) return 0.0;  // +0: an exact zero endpoint means v >= 0 or v <= 0, see below
    return mpfr_get_d(x, MPFR_RNDN);
}

// Sets m to the boundary between the adjacent results dlo < dhi.
void boundary(mpfr_t m, double dlo, double dhi) {
    if (std::isinf(dhi)) {  // DBL_MAX | +inf
        mpfr_set_d(m, DBL_MAX, MPFR_RNDN);
        MpfrVar t(64);
        mpfr_set_ui_2exp(t, 1, 970, MPFR_RNDN);
        mpfr_add(m, m, t, MPFR_RNDN);  // exact at 128 bits
        return;
    }
    if (std::isinf(dlo)) {  // -inf | -DBL_MAX
        mpfr_set_d(m, -DBL_MAX, MPFR_RNDN);
        MpfrVar t(64);
        mpfr_set_ui_2exp(t, 1, 970, MPFR_RNDN);
        mpfr_sub(m, m, t, MPFR_RNDN);
        return;
    }
    if (dlo == 0.0 && dhi == 0.0) {  // -0 | +0
        mpfr_set_zero(m, 1);
        return;
    }
    MpfrVar t(128);
    mpfr_set_d(m, dlo, MPFR_RNDN);
    mpfr_set_d(t, dhi, MPFR_RNDN);
    mpfr_add(m, m, t, MPFR_RNDN);  // exact: two adjacent doubles, 128 bits
    mpfr_div_2ui(m, m, 1, MPFR_RNDN);
}

mpq_class mpfr_to_q(const mpfr_t x) {
    mpq_class q;
    mpfr_get_q(q.get_mpq_t(), x);
    return q;
}

}  // namespace

double round_rational(const mpq_class& v) {
    // The enclosure of a rational at 128 bits and the exact sign test
    // decide RN(v) by the same argument as round_coordinate.
    class RationalOracle final : public CoordinateOracle {
    public:
        explicit RationalOracle(const mpq_class& v) : v_(v) {}
        bool exact_value(mpq_class& out) override {
            out = v_;
            return true;
        }
        void enclose(long, mpfr_t lo, mpfr_t hi) override {
            mpfr_set_q(lo, v_.get_mpq_t(), MPFR_RNDD);
            mpfr_set_q(hi, v_.get_mpq_t(), MPFR_RNDU);
        }
        int sign_minus(const mpq_class& t) override { return cmp(v_, t) > 0 ? 1 : (v_ == t ? 0 : -1); }

    private:
        const mpq_class& v_;
    } o(v);
    return round_coordinate(o, 1, false).n;
}

namespace {

// The loop above may have raised the precision far beyond what the width
// needs (to decide the rounding).  Printing such endpoints would give
// thousands of digits: round lo down and hi up to
// p = max(bits + 64, E + bits + 2) bits (E the larger exponent), which moves
// each endpoint outward by at most 2^(E-p) <= 2^-(bits+2).  The result still contains the coordinate;
// it is kept only if its width is still <= 2^-bits.
void trim_enclosure(mpfr_t lo, mpfr_t hi, int bits) {
    if (mpfr_zero_p(lo) && mpfr_zero_p(hi)) return;
    long e = LONG_MIN;
    if (!mpfr_zero_p(lo)) e = static_cast<long>(mpfr_get_exp(lo));
    if (!mpfr_zero_p(hi)) e = std::max(e, static_cast<long>(mpfr_get_exp(hi)));
    // At least bits + 64 significant bits are kept, so that small
    // coordinates keep a relative accuracy far below one ulp of a double.
    const long p = std::max(static_cast<long>(bits) + 64, e + static_cast<long>(bits) + 2);
    if (p >= static_cast<long>(mpfr_get_prec(lo)) && p >= static_cast<long>(mpfr_get_prec(hi))) return;
    MpfrVar tlo(static_cast<mpfr_prec_t>(p)), thi(static_cast<mpfr_prec_t>(p)), w(64);
    mpfr_set(tlo, lo, MPFR_RNDD);
    mpfr_set(thi, hi, MPFR_RNDU);
    mpfr_sub(w, thi, tlo, MPFR_RNDU);
    if (mpfr_cmp_si_2exp(w, 1, -bits) <= 0) {
        mpfr_set_prec(lo, static_cast<mpfr_prec_t>(p));
        mpfr_set_prec(hi, static_cast<mpfr_prec_t>(p));
        mpfr_set(lo, tlo, MPFR_RNDD);  // exact: same precision
        mpfr_set(hi, thi, MPFR_RNDU);
    }
}

}  // namespace

namespace {

// What one round_coordinate call has decided so far, and its steps.
struct Rounder {
    CoordinateOracle& c;
    const int bits;
    const bool want_enclosure;
    RoundedCoordinate out;
    mpq_class exact;            ///< the exact value, once known
    bool is_exact = false;      ///< the oracle knows the coordinate is rational
    bool need_width = false;    ///< an enclosure of width <= 2^-bits is still owed
    bool rounded = false;       ///< out.n is decided
    bool width_ok = false;      ///< the current enclosure is narrow enough (or none is owed)
    bool magnitude_known = false, zero_tested = false;
    bool exact_point = false;   ///< the coordinate equals a rounding boundary (or 0) exactly

    Rounder(CoordinateOracle& oracle, int b, bool want) : c(oracle), bits(b), want_enclosure(want) {
        is_exact = c.exact_value(exact);
        out.exact = is_exact;
        if (is_exact && want_enclosure) {
            out.enclosure.lo = rational_text(exact);
            out.enclosure.hi = out.enclosure.lo;
        }
        need_width = want_enclosure && !is_exact;
        width_ok = !need_width;
    }

    // Absolute width 2^-bits needs about bits + exponent bits: returns true
    // (prec raised, enclose again) the first time that is more than prec.
    bool raise_for_magnitude(const mpfr_t lo, const mpfr_t hi, long& prec) {
        if (magnitude_known || !need_width) return false;
        magnitude_known = true;
        long e = std::max(mpfr_zero_p(lo) ? 0L : static_cast<long>(mpfr_get_exp(lo)),
                          mpfr_zero_p(hi) ? 0L : static_cast<long>(mpfr_get_exp(hi)));
        if (e > 0 && prec < bits + e + 16) {
            prec = bits + e + 16;
            return true;
        }
        return false;
    }

    void check_width(mpfr_ptr w, const mpfr_t lo, const mpfr_t hi) {
        mpfr_set_prec(w, 64);
        mpfr_sub(w, hi, lo, MPFR_RNDU);
        width_ok = mpfr_cmp_si_2exp(w, 1, -bits) <= 0;
    }

    // Decides out.n when [lo, hi] allows (see rounding.hpp): equal
    // roundings, an exact zero, or the sign at the one boundary m between
    // adjacent roundings.
    void try_round(const mpfr_t lo, const mpfr_t hi, mpfr_ptr m) {
        // An endpoint equal to 0 is rounded as +0: for lo = 0, v >= 0 so
        // RN(v) >= +0; for hi = 0, v <= 0 so RN(v) <= +0 (= RN(0)).
        double dlo = mpfr_rn(lo), dhi = mpfr_rn(hi);
        // Positions in the ordered sequence of binary64 results (-0 < +0).
        std::int64_t klo = binary64_order(dlo), khi = binary64_order(dhi);
        if (klo == khi) {
            out.n = dlo;
            rounded = true;
        } else if (!zero_tested && mpfr_sgn(lo) <= 0 && mpfr_sgn(hi) >= 0) {
            // An enclosure around 0 would need ~1075 bits to isolate the
            // boundary 0; test v == 0 exactly first.
            zero_tested = true;
            if (c.sign_minus(mpq_class(0)) == 0) {
                out.n = 0.0;
                rounded = true;
                exact_point = true;
                exact = 0;
            }
        }
        if (!rounded && khi == klo + 1) {
            boundary(m, dlo, dhi);
            int s = c.sign_minus(mpfr_to_q(m));
            if (s > 0)
                out.n = dhi;
            else if (s < 0)
                out.n = dlo;
            else {
                out.n = mpfr_zero_p(m) ? 0.0 : mpfr_get_d(m, MPFR_RNDN);
                exact_point = true;
                exact = mpfr_to_q(m);
            }
            rounded = true;
        }
    }

    // The coordinate equals a rounding boundary exactly: report it exactly.
    void report_exact_point() {
        out.exact = true;
        if (want_enclosure) out.enclosure.lo = out.enclosure.hi = rational_text(exact);
        need_width = false;
        width_ok = true;
    }
};

}  // namespace

RoundedCoordinate round_coordinate(CoordinateOracle& c, int bits, bool want_enclosure) {
    Rounder r(c, bits, want_enclosure);
    long prec = std::max(64L, static_cast<long>(bits) + 16);
    // RAII: cleared on every exit, including an exception from the oracle
    // (a resource limit, std::bad_alloc) or the logic_error below.
    MpfrVar lo_v(64), hi_v(64), w_v(64), m_v(128);
    const mpfr_ptr lo = lo_v, hi = hi_v, w = w_v, m = m_v;
    for (int round = 0; round < 64; ++round) {
        mpfr_set_prec(lo, static_cast<mpfr_prec_t>(prec));
        mpfr_set_prec(hi, static_cast<mpfr_prec_t>(prec));
        c.enclose(prec, lo, hi);
        if (!mpfr_number_p(lo) || !mpfr_number_p(hi) || mpfr_cmp(lo, hi) > 0)
            throw std::logic_error("coordinate enclosure is not a finite interval");
        if (r.raise_for_magnitude(lo, hi, prec)) continue;
        if (!r.width_ok) r.check_width(w, lo, hi);
        if (!r.rounded) r.try_round(lo, hi, m);
        if (r.exact_point && !r.is_exact) r.report_exact_point();
        if (r.rounded && r.width_ok) break;
        if (prec > (1L << 28)) break;
        prec *= 2;
    }
    const bool ok = r.rounded && r.width_ok;
    if (ok && r.need_width) {
        trim_enclosure(lo, hi, bits);
        r.out.enclosure.lo = hex_text(lo);
        r.out.enclosure.hi = hex_text(hi);
    }
    if (!ok) throw std::logic_error("rounding did not converge");
    return r.out;
}

}  // namespace alhazen::core
