// The derived quantities as JSON and CSV fields (derived_fields.hpp).  Numbers are the shortest
// decimals that read back to the same double (the one number-text module, formats::shortest_decimal).
#include "cli/derived_fields.hpp"

#include <optional>

#include "ellipsoid/ell_derived.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::cli {

namespace {

std::optional<DerivedQuantities> derived(const EllipsoidQuery& q, const Result& r) {
    if (r.classification.status != Status::reflects) return std::nullopt;
    try {
        return ellipsoid_derived(q, r.n);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

std::string num(double v) { return formats::shortest_decimal(v); }

}  // namespace

EllipsoidQuery sphere_as_ellipsoid(const Query& q) {
    EllipsoidQuery e;
    e.s = q.s, e.l = q.l, e.center = q.center;
    e.axes = {q.radius, q.radius, q.radius};
    return e;
}

void insert_derived_json(std::string& json, const EllipsoidQuery& q, const Result& r) {
    if (r.classification.status != Status::reflects || json.empty() || json.back() != '}') return;
    json.pop_back();
    const std::optional<DerivedQuantities> d = derived(q, r);
    if (!d) {
        json += ",\"derived\":null}";
        return;
    }
    auto vec = [](const std::array<double, 3>& v) { return "[" + num(v[0]) + "," + num(v[1]) + "," + num(v[2]) + "]"; };
    json += ",\"derived\":{\"elevation_deg\":" + num(d->elevation_deg) + ",\"excess_delay\":" + num(d->excess_delay) +
            ",\"normal\":" + vec(d->normal) + ",\"reflected\":" + vec(d->reflected);
    if (d->geodetic) json += ",\"lat_deg\":" + num(d->lat_deg) + ",\"lon_deg\":" + num(d->lon_deg) + ",\"h\":" + num(d->h);
    json += "}}";
}

const std::vector<std::string>& derived_csv_columns() {
    static const std::vector<std::string> cols = {"elevation_deg", "excess_delay", "normal_x",    "normal_y",
                                                  "normal_z",      "reflected_x",  "reflected_y", "reflected_z",
                                                  "lat_deg",       "lon_deg",      "h"};
    return cols;
}

void append_derived_csv_cells(std::string& row, const EllipsoidQuery& q, const Result* r) {
    const std::optional<DerivedQuantities> d = r ? derived(q, *r) : std::nullopt;
    if (!d) {
        row.append(derived_csv_columns().size(), ',');
        return;
    }
    for (double v : {d->elevation_deg, d->excess_delay, d->normal[0], d->normal[1], d->normal[2], d->reflected[0],
                     d->reflected[1], d->reflected[2]})
        row += "," + num(v);
    if (d->geodetic)
        row += "," + num(d->lat_deg) + "," + num(d->lon_deg) + "," + num(d->h);
    else
        row += ",,,";
}

std::optional<DerivedEnclosures> derived_enclosures_of(const EllipsoidQuery& q, const Query* sphere, const Result& r,
                                                       Path path, int bits) {
    if (r.classification.status != Status::reflects || path == Path::fast) return std::nullopt;
    try {
        return ellipsoid::derived_enclosures_from(q, sphere, path, bits, &r);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

namespace {

// {"enclosure":["lo","hi"],"correctly_rounded":x|null}
std::string certified_json(const CertifiedValue& v) {
    std::string s = "{\"enclosure\":[";
    formats::append_json_quoted(s, v.enclosure.lo.text());
    s += ',';
    formats::append_json_quoted(s, v.enclosure.hi.text());
    s += "],\"correctly_rounded\":" + (v.rounded_ok ? num(v.rounded) : std::string("null")) + "}";
    return s;
}

}  // namespace

void insert_derived_enclosure_json(std::string& json, const Result& r, const std::optional<DerivedEnclosures>& d) {
    if (r.classification.status != Status::reflects || json.empty() || json.back() != '}') return;
    json.pop_back();
    if (!d) {
        json += ",\"derived_enclosure\":null}";
        return;
    }
    auto vec = [](const std::array<CertifiedValue, 3>& v) {
        return "[" + certified_json(v[0]) + "," + certified_json(v[1]) + "," + certified_json(v[2]) + "]";
    };
    json += ",\"derived_enclosure\":{\"elevation_deg\":" + certified_json(d->elevation_deg) +
            ",\"excess_delay\":" + certified_json(d->excess_delay) + ",\"normal\":" + vec(d->normal) +
            ",\"reflected\":" + vec(d->reflected);
    if (d->geodetic)
        json += ",\"lat_deg\":" + certified_json(d->lat_deg) + ",\"lon_deg\":" + certified_json(d->lon_deg) +
                ",\"h\":" + certified_json(d->h);
    json += "}}";
}

const std::vector<std::string>& derived_enclosure_csv_columns() {
    static const std::vector<std::string> cols = [] {
        std::vector<std::string> c;
        for (const std::string& name : derived_csv_columns())
            for (const char* part : {"_lo", "_hi", "_cr"}) c.push_back(name + part);
        return c;
    }();
    return cols;
}

void append_derived_enclosure_csv_cells(std::string& row, const std::optional<DerivedEnclosures>& d) {
    if (!d) {
        row.append(derived_enclosure_csv_columns().size(), ',');
        return;
    }
    auto cell = [&row](const CertifiedValue& v) {
        row += "," + v.enclosure.lo.text() + "," + v.enclosure.hi.text() + "," + (v.rounded_ok ? num(v.rounded) : "");
    };
    for (const CertifiedValue* v : {&d->elevation_deg, &d->excess_delay, &d->normal[0], &d->normal[1], &d->normal[2],
                                    &d->reflected[0], &d->reflected[1], &d->reflected[2]})
        cell(*v);
    if (d->geodetic) {
        cell(d->lat_deg);
        cell(d->lon_deg);
        cell(d->h);
    } else {
        row.append(9, ',');
    }
}

}  // namespace alhazen::cli
