// alhazen core — Uncertain<T>: the outcome of a filter that may not decide
// (in the spirit of CGAL's Uncertain<T> and Filtered_predicate).
//
// A filter (an interval or error-bound test) either certifies an answer or
// declines; an Uncertain<T> holds the certified value or "undecided".  It
// cannot be mistaken for an answer: there is no implicit conversion to T, the
// value is read only through get_certain() after is_certain(), and an
// undecided value compares equal to nothing.  The one call site of a filtered
// predicate is
//     const Uncertain<T> r = filter(...);
//     return r.is_certain() ? r.get_certain() : exact(...);
// (filtered() below).  Signs use the enum Sign (-1, 0, +1): "exact zero" is
// the certain value Sign::zero, never a stand-in for "undecided".
// Degenerate cases: get_certain() on an undecided value is a programming
// error (checked by assert in debug builds, returns T{} otherwise).
#pragma once

#include <cassert>
#include <utility>

namespace alhazen {

/// The sign of a real number, certain.
enum class Sign : signed char { negative = -1, zero = 0, positive = 1 };

/// Returns the sign as -1, 0 or +1.
constexpr int sign_value(Sign s) noexcept { return static_cast<int>(s); }

/// Returns the Sign of an int's sign (-1, 0, +1 for < 0, == 0, > 0).
constexpr Sign sign_of(int v) noexcept { return v > 0 ? Sign::positive : (v < 0 ? Sign::negative : Sign::zero); }

/// A value of T certified by a filter, or undecided.
template <class T>
class Uncertain {
public:
    /// Constructs the undecided value.
    constexpr Uncertain() noexcept : value_{}, certain_(false) {}
    /// Returns the undecided value.
    static constexpr Uncertain undecided() noexcept { return Uncertain(); }
    /// Returns the certain value v.
    static constexpr Uncertain certain(T v) noexcept { return Uncertain(std::move(v), true); }

    /// Returns true when the filter certified the value.
    constexpr bool is_certain() const noexcept { return certain_; }
    /// Returns the certified value; precondition is_certain().
    constexpr const T& get_certain() const noexcept {
        assert(certain_);
        return value_;
    }
    /// Returns true when certain and equal to v (false when undecided).
    constexpr bool is(const T& v) const noexcept { return certain_ && value_ == v; }

private:
    constexpr Uncertain(T v, bool c) noexcept : value_(std::move(v)), certain_(c) {}
    T value_;
    bool certain_;
};

/// An uncertain sign.
using USign = Uncertain<Sign>;

/// Returns the certain sign of x when |x| > bound certainly (x > bound:
/// positive, -x > bound: negative), else undecided.  A NaN is undecided.
constexpr USign sign_beyond(double x, double bound) noexcept {
    if (x > bound) return USign::certain(Sign::positive);
    if (-x > bound) return USign::certain(Sign::negative);
    return USign::undecided();
}

/// Returns true when s is certain and not zero.
constexpr bool certainly_nonzero(USign s) noexcept { return s.is_certain() && s.get_certain() != Sign::zero; }

/// The filtered call: returns r's value when certain, else exact().
template <class T, class Exact>
T filtered(const Uncertain<T>& r, Exact&& exact) {
    if (r.is_certain()) return r.get_certain();
    return std::forward<Exact>(exact)();
}

}  // namespace alhazen
