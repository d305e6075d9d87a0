// alhazen core — Number's exact text, DoubleQuery conversion, names of
// statuses and flags, and the library version.
//
// A Number is either a finite binary64 value (its exact text is the dyadic
// rational it denotes, in lowest terms) or canonical "p/q" text kept by the
// parser (docs/numeric.md).  Names are the documented ones
// (docs/classification.md); parsing a name is exact and case-sensitive.
// Input checks name the field (input_field_names): require_finite throws
// std::invalid_argument for the first NaN or infinite input.
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "alhazen/alhazen.hpp"
#include "alhazen_version.hpp"  // generated from project(VERSION) (cmake/version.hpp.in)
#include "core/exact_number.hpp"

namespace alhazen {

const char* version() noexcept { return ALHAZEN_VERSION_STRING; }

std::string Number::exact_text() const {
    if (!is_double_) return rational_;
    return core::rational_text(core::to_mpq(*this));
}

Number Number::from_canonical_rational(std::string canonical, double nearest, bool exactly_double) {
    Number n(nearest);
    if (!exactly_double) {
        n.is_double_ = false;
        n.rational_ = std::move(canonical);
    }
    return n;
}

bool is_double_query(const Query& q) noexcept {
    for (const auto* p : {&q.s, &q.l, &q.center})
        for (const auto& v : *p)
            if (!v.is_double()) return false;
    return q.radius.is_double();
}

namespace {

// The ten inputs in input_field_names order.
std::array<const Number*, 10> inputs(const Query& q) noexcept {
    return {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2], &q.center[0], &q.center[1], &q.center[2], &q.radius};
}

[[noreturn]] void throw_nonfinite(std::size_t field, double v) {
    const char* what = std::isnan(v) ? "NaN" : (v > 0 ? "+infinity" : "-infinity");
    throw std::invalid_argument(std::string("input ") + input_field_names[field] + " is " + what +
                                " (every input must be finite)");
}

}  // namespace

const char* non_double_field(const Query& q) noexcept {
    const auto in = inputs(q);
    for (std::size_t i = 0; i < in.size(); ++i)
        if (!in[i]->is_double()) return input_field_names[i];
    return nullptr;
}

void require_finite(const Query& q) {
    const auto in = inputs(q);
    for (std::size_t i = 0; i < in.size(); ++i)
        if (!in[i]->is_finite()) throw_nonfinite(i, in[i]->as_double());
}

void require_finite(const DoubleQuery& q) {
    const double v[10] = {q.s[0], q.s[1], q.s[2], q.l[0], q.l[1], q.l[2], q.center[0], q.center[1], q.center[2], q.radius};
    for (std::size_t i = 0; i < 10; ++i)
        if (!std::isfinite(v[i])) throw_nonfinite(i, v[i]);
}

Query to_query(const DoubleQuery& q) {
    Query out;
    for (int i = 0; i < 3; ++i) {
        out.s[i] = Number(q.s[i]);
        out.l[i] = Number(q.l[i]);
        out.center[i] = Number(q.center[i]);
    }
    out.radius = Number(q.radius);
    return out;
}

std::optional<DoubleQuery> to_double_query(const Query& q) noexcept {
    if (!is_double_query(q)) return std::nullopt;
    DoubleQuery d;
    for (int i = 0; i < 3; ++i) {
        d.s[i] = q.s[i].as_double();
        d.l[i] = q.l[i].as_double();
        d.center[i] = q.center[i].as_double();
    }
    d.radius = q.radius.as_double();
    return d;
}

const char* to_string(Status s) noexcept {
    switch (s) {
        case Status::reflects: return "reflects";
        case Status::shadowed: return "shadowed";
        case Status::invalid: return "invalid";
    }
    return "unknown";
}

const char* to_string(Flag f) noexcept {
    switch (f) {
        case Flag::light_not_outside: return "light_not_outside";
        case Flag::receiver_inside: return "receiver_inside";
        case Flag::bad_radius: return "bad_radius";
        case Flag::receiver_on_sphere: return "receiver_on_sphere";
        case Flag::receiver_at_light: return "receiver_at_light";
        case Flag::parallel: return "parallel";
        case Flag::antiparallel: return "antiparallel";
        case Flag::grazing: return "grazing";
        case Flag::pole: return "pole";
        case Flag::multiple_root: return "multiple_root";
        case Flag::undecided: return "undecided";
    }
    return "unknown";
}

std::vector<std::string> flag_names(Flags f) {
    std::vector<std::string> out;
    for (Flag g : all_flags)
        if (f.has(g)) out.emplace_back(to_string(g));
    return out;
}

bool status_from_string(std::string_view name, Status& out) noexcept {
    for (Status s : {Status::reflects, Status::shadowed, Status::invalid}) {
        if (name == to_string(s)) {
            out = s;
            return true;
        }
    }
    return false;
}

bool flag_from_string(std::string_view name, Flag& out) noexcept {
    for (Flag g : all_flags) {
        if (name == to_string(g)) {
            out = g;
            return true;
        }
    }
    return false;
}

}  // namespace alhazen
