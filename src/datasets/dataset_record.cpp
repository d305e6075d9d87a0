// Dataset records, schema version 1: writer and reader (dataset_record.hpp;
// docs/datasets.md, "Record format").  The result fields are written by the
// formats component (formats::append_result_fields / append_result_cells),
// so a dataset record carries exactly solve's fields; the inputs use the
// same exact number texts (hex_double, shortest_decimal).
// Degenerate cases: unit sphere (center/radius omitted or empty cells),
// error records, -0.0 inputs (written "-0x0p+0", read back as -0.0).
#include "datasets/dataset_record.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/number_text.hpp"
#include "datasets/json_read.hpp"
#include "formats/record_reader.hpp"
#include "formats/json_writer.hpp"
#include "formats/csv_reader.hpp"
#include "formats/csv_writer.hpp"

namespace alhazen::datasets {

namespace {

using formats::hex_double;
using formats::shortest_decimal;

std::vector<std::string> hex3(const std::array<double, 3>& v) {
    return {hex_double(v[0]), hex_double(v[1]), hex_double(v[2])};
}
std::vector<std::string> dec3(const std::array<double, 3>& v) {
    return {shortest_decimal(v[0]), shortest_decimal(v[1]), shortest_decimal(v[2])};
}

std::vector<std::string> axes_text(const Point& axes, bool decimal) {
    std::vector<std::string> t;
    for (const Number& a : axes)
        t.push_back(!a.is_double() ? a.exact_text() : decimal ? shortest_decimal(a.as_double()) : hex_double(a.as_double()));
    return t;
}

formats::JsonObject input_object(const RecordKey& key, const DoubleQuery& q, const Point* axes) {
    formats::JsonObject o;
    o.add_uint("schema", static_cast<std::uint64_t>(axes ? ellipsoid_schema_version : dataset_schema_version));
    o.add_uint("index", key.index);
    o.add_string("family", family_name(key.family));
    o.add_uint("family_index", key.family_index);
    const bool origin = q.center[0] == 0.0 && q.center[1] == 0.0 && q.center[2] == 0.0;
    const bool unit = axes ? origin : is_unit_sphere(q);
    o.add_string_array("s", hex3(q.s));
    o.add_string_array("l", hex3(q.l));
    if (!unit) o.add_string_array("center", hex3(q.center));
    if (!unit && !axes) o.add_string("radius", hex_double(q.radius));
    if (axes) o.add_string_array("axes", axes_text(*axes, false));
    o.add_string_array("s_decimal", dec3(q.s));
    o.add_string_array("l_decimal", dec3(q.l));
    if (!unit) o.add_string_array("center_decimal", dec3(q.center));
    if (!unit && !axes) o.add_string("radius_decimal", shortest_decimal(q.radius));
    if (axes) o.add_string_array("axes_decimal", axes_text(*axes, true));
    return o;
}

void input_cells(formats::CsvRow& row, const RecordKey& key, const DoubleQuery& q) {
    row.add(std::to_string(dataset_schema_version))
        .add(std::to_string(key.index))
        .add(family_name(key.family))
        .add(std::to_string(key.family_index));
    const bool unit = is_unit_sphere(q);
    // The hex floats, then the shortest decimals: s, l, then centre and radius
    // (empty cells for the unit sphere).
    using Text = std::string (*)(double);
    for (Text text : {Text(&hex_double), Text(&shortest_decimal)}) {
        for (double v : q.s) row.add(text(v));
        for (double v : q.l) row.add(text(v));
        if (unit) {
            row.add_empty(4);
        } else {
            for (double v : q.center) row.add(text(v));
            row.add(text(q.radius));
        }
    }
}

const std::vector<std::string>& input_columns() {
    static const std::vector<std::string> cols = {
        "schema", "index", "family", "family_index", "s_x", "s_y", "s_z", "l_x", "l_y", "l_z", "center_x",
        "center_y", "center_z", "radius", "s_decimal_x", "s_decimal_y", "s_decimal_z", "l_decimal_x", "l_decimal_y",
        "l_decimal_z", "center_decimal_x", "center_decimal_y", "center_decimal_z", "radius_decimal"};
    return cols;
}

bool parse_uint(std::string_view t, std::uint64_t& out) {
    if (t.empty() || t.size() > 20) return false;
    std::uint64_t v = 0;
    for (char c : t) {
        if (c < '0' || c > '9') return false;
        std::uint64_t d = static_cast<std::uint64_t>(c - '0');
        if (v > (UINT64_MAX - d) / 10) return false;
        v = v * 10 + d;
    }
    out = v;
    return true;
}

// The record's fields read from a JSON tree: R is JsonFlat::Ref (the
// allocation-free view form, tried first) or DomRef (parse_json's tree,
// for every text the view form declines), so both give the same record and
// the same error for the same tree.
struct DomRef {
    const JsonValue* v = nullptr;
    explicit operator bool() const noexcept { return v != nullptr; }
    JsonValue::Kind kind() const noexcept { return v->kind; }
    bool boolean() const noexcept { return v->boolean; }
    std::string_view text() const noexcept { return v->text; }
    std::size_t size() const noexcept { return v->kind == JsonValue::Kind::object ? v->members.size() : v->items.size(); }
    bool is_string() const noexcept { return v->is_string(); }
    bool is_array() const noexcept { return v->is_array(); }
    bool is_object() const noexcept { return v->is_object(); }
    DomRef item(std::size_t k) const noexcept { return DomRef{&v->items[k]}; }
    DomRef find(std::string_view key) const noexcept { return DomRef{v->find(key)}; }
    template <class F>
    void each_member(F&& f) const {
        for (const auto& m : v->members) f(std::string_view(m.first), DomRef{&m.second});
    }
};

// The members record_from reads, found in one pass over the object (the
// first member of each name, as find() gives it).
enum Key { k_schema, k_index, k_family_index, k_family, k_s, k_l, k_center, k_radius, k_axes, k_status, k_message,
           k_flags, k_n, k_enclosure, k_exact, key_count };

int key_of(std::string_view k) noexcept {
    switch (k.size()) {
        case 1: return k[0] == 's' ? k_s : k[0] == 'l' ? k_l : k[0] == 'n' ? k_n : -1;
        case 4: return k == "axes" ? k_axes : -1;
        case 5: return k == "index" ? k_index : k == "flags" ? k_flags : k == "exact" ? k_exact : -1;
        case 6:
            return k == "schema" ? k_schema : k == "family" ? k_family : k == "center" ? k_center
                 : k == "radius" ? k_radius : k == "status" ? k_status : -1;
        case 7: return k == "message" ? k_message : -1;
        case 9: return k == "enclosure" ? k_enclosure : -1;
        case 12: return k == "family_index" ? k_family_index : -1;
        default: return -1;
    }
}

template <class R>
struct Members {
    R at[key_count];
    explicit Members(const R& o) {
        o.each_member([this](std::string_view name, const R& v) {
            const int k = key_of(name);
            if (k >= 0 && !at[k]) at[k] = v;
        });
    }
    // The object-like interface json_uint / json_vec use.
    const R& find(Key k) const noexcept { return at[k]; }
};

template <class M>
bool json_uint(const M& o, Key k, const char* key, std::uint64_t& out, std::string& error) {
    const auto v = o.find(k);
    if (!v || v.kind() != JsonValue::Kind::number || !parse_uint(v.text(), out)) {
        error = std::string("field '") + key + "' missing or not a non-negative integer";
        return false;
    }
    return true;
}

template <class R>
bool json_double(const R& v, double& out) {
    return v && v.is_string() && parse_double_text(v.text(), out);
}

template <class M>
bool json_vec(const M& o, Key k, const char* key, std::array<double, 3>& out, std::string& error) {
    const auto v = o.find(k);
    bool ok = v && v.is_array() && v.size() == 3;
    for (int i = 0; ok && i < 3; ++i) ok = json_double(v.item(static_cast<std::size_t>(i)), out[i]);
    if (!ok) error = std::string("field '") + key + "' missing or not three number strings";
    return ok;
}

bool add_flag(std::string_view n, Flags& out, std::string& error) {
    if (n.empty()) return true;
    Flag f;
    if (!flag_from_string(n, f)) {
        error = "unknown flag '" + std::string(n) + "'";
        return false;
    }
    out.set(f);
    return true;
}

bool parse_flags(const std::vector<std::string>& names, Flags& out, std::string& error) {
    out = Flags{};
    for (const auto& n : names)
        if (!add_flag(n, out, error)) return false;
    return true;
}

// The semi-axes of a schema-2 record: three exact number texts (hex floats
// or rationals p/q, read without rounding), each positive.
template <class R>
bool read_axes(const R& v, DatasetRecord& out, std::string& error) {
    if (!v || !v.is_array() || v.size() != 3) return error = "field 'axes' missing or not three number strings", false;
    double largest = 0;
    for (std::size_t i = 0; i < 3; ++i) {
        const R a = v.item(i);
        if (!a.is_string()) return error = "field 'axes' holds a non-string", false;
        NumberParse p = parse_number(a.text());
        if (!p.ok) return error = "field 'axes' item " + std::to_string(i + 1) + " '" + std::string(a.text()) + "': " + p.error, false;
        out.axes[i] = std::move(p.value);
        largest = std::max(largest, std::fabs(out.axes[i].as_double()));
    }
    out.ellipsoid = true;
    out.query.radius = largest;
    return true;
}

}  // namespace

bool family_matches_schema(Family f, std::uint64_t schema, std::string& error) {
    const bool ell = is_ellipsoid_family(f);
    if (ell && schema == static_cast<std::uint64_t>(dataset_schema_version))
        return error = std::string("field 'family' '") + family_name(f) + "' is an ellipsoid family, but field 'schema' is " +
                       std::to_string(dataset_schema_version) + " (spheres); ellipsoid records have schema " +
                       std::to_string(ellipsoid_schema_version),
               false;
    if (!ell && schema == static_cast<std::uint64_t>(ellipsoid_schema_version))
        return error = std::string("field 'family' '") + family_name(f) + "' is a sphere family, but field 'schema' is " +
                       std::to_string(ellipsoid_schema_version) + " (ellipsoids); sphere records have schema " +
                       std::to_string(dataset_schema_version),
               false;
    return true;
}

namespace {

template <class R>
bool record_from(const R& obj, DatasetRecord& out, std::string& error, bool want_enclosure) {
    if (!obj.is_object()) return error = "not a JSON object", false;
    const Members<R> o(obj);
    out = DatasetRecord{};
    std::uint64_t schema = 0;
    if (!json_uint(o, k_schema, "schema", schema, error)) return false;
    if (schema != static_cast<std::uint64_t>(dataset_schema_version) &&
        schema != static_cast<std::uint64_t>(ellipsoid_schema_version))
        return error = "unsupported schema version " + std::to_string(schema), false;
    if (!json_uint(o, k_index, "index", out.key.index, error) || !json_uint(o, k_family_index, "family_index", out.key.family_index, error))
        return false;
    const R fam = o.find(k_family);
    if (!fam || !fam.is_string() || !parse_family(fam.text(), out.key.family))
        return error = "field 'family' missing or unknown", false;
    if (!family_matches_schema(out.key.family, schema, error)) return false;
    if (!json_vec(o, k_s, "s", out.query.s, error) || !json_vec(o, k_l, "l", out.query.l, error)) return false;
    if (schema == static_cast<std::uint64_t>(ellipsoid_schema_version)) {
        if (o.find(k_radius)) return error = "field 'radius' in a schema-2 (ellipsoid) record", false;
        if (o.find(k_center) && !json_vec(o, k_center, "center", out.query.center, error)) return false;
        if (!read_axes(o.find(k_axes), out, error)) return false;
    } else if (o.find(k_center) || o.find(k_radius)) {
        if (!json_vec(o, k_center, "center", out.query.center, error)) return false;
        if (!json_double(o.find(k_radius), out.query.radius)) return error = "field 'radius' missing or bad", false;
    }
    const R st = o.find(k_status);
    if (!st || !st.is_string()) return error = "field 'status' missing", false;
    if (st.text() == "error") {
        out.error = true;
        if (const R m = o.find(k_message); m && m.is_string()) out.message = std::string(m.text());
        return true;
    }
    if (!status_from_string(st.text(), out.classification.status))
        return error = "unknown status '" + std::string(st.text()) + "'", false;
    const R fl = o.find(k_flags);
    if (!fl || !fl.is_array()) return error = "field 'flags' missing", false;
    for (std::size_t i = 0; i < fl.size(); ++i)
        if (!fl.item(i).is_string()) return error = "field 'flags' holds a non-string", false;
    out.classification.flags = Flags{};
    for (std::size_t i = 0; i < fl.size(); ++i)
        if (!add_flag(fl.item(i).text(), out.classification.flags, error)) return false;
    if (out.classification.status != Status::reflects) return true;
    if (out.classification.flags.has(Flag::undecided)) {
        // No certified N (docs/ellipsoid.md §6), but a certified status and flags: verify checks
        // those and reports N as not compared.
        out.undecided = true;
        out.n = {std::nan(""), std::nan(""), std::nan("")};
        return true;
    }
    if (!json_vec(o, k_n, "n", out.n, error)) return false;
    if (const R enc = o.find(k_enclosure)) {
        bool ok = enc.is_array() && enc.size() == 3;
        for (std::size_t i = 0; ok && i < 3; ++i) {
            const R p = enc.item(i);
            ok = p.is_array() && p.size() == 2 && p.item(0).is_string() && p.item(1).is_string();
            if (ok && want_enclosure)
                out.enclosure[i] = Enclosure{std::string(p.item(0).text()), std::string(p.item(1).text())};
        }
        if (!ok) return error = "field 'enclosure' malformed", false;
        out.has_enclosure = true;
    }
    if (const R ex = o.find(k_exact)) out.exact = ex.kind() == JsonValue::Kind::boolean && ex.boolean();
    return true;
}

}  // namespace

bool parse_double_text(std::string_view text, double& out) {
    // strtod's accepted set, read by the one number parser: leading blanks
    // skipped, no rational p/q, at most 1000 characters; the sign of a zero
    // is kept ("-0x0p+0" and "-1e-400" are -0.0), parse_number drops it.
    if (text.empty() || text.size() > 1000) return false;
    std::size_t b = 0;
    while (b < text.size() && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
    std::string_view t = text.substr(b);
    double fast = 0.0;
    if (core::read_binary64(t, NumberMode::binary64, fast)) {  // parse_number's own first step, without its result object
        out = fast == 0.0 && t.front() == '-' ? -0.0 : fast;
        return true;
    }
    if (t.find('/') != std::string_view::npos) return false;
    const NumberParse p = parse_number(t, NumberMode::binary64);
    if (!p.ok) return false;
    double v = p.value.as_double();
    if (v == 0.0 && !t.empty() && t.front() == '-') v = -0.0;
    out = v;
    return true;
}

void append_record_jsonl(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r,
                         const Point* axes) {
    formats::JsonObject o = input_object(key, q, axes);
    formats::append_result_fields(o, r, true);
    out += o.str();
    out.push_back('\n');
}

void append_error_record_jsonl(std::string& out, const RecordKey& key, const DoubleQuery& q, std::string_view message,
                               const Point* axes) {
    formats::JsonObject o = input_object(key, q, axes);
    o.add_string("status", "error").add_string("message", message);
    out += o.str();
    out.push_back('\n');
}

const std::vector<std::string>& dataset_csv_columns() {
    static const std::vector<std::string> cols = [] {
        std::vector<std::string> c = input_columns();
        for (const auto& r : formats::result_csv_columns()) c.push_back(r);
        return c;
    }();
    return cols;
}

void append_csv_header(std::string& out) {
    out += formats::csv_header(input_columns(), formats::result_csv_columns());
    out.push_back('\n');
}

void append_record_csv(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r) {
    formats::CsvRow row;
    input_cells(row, key, q);
    formats::append_result_cells(row, r, true);
    out += row.str();
    out.push_back('\n');
}

void append_error_record_csv(std::string& out, const RecordKey& key, const DoubleQuery& q, std::string_view message) {
    formats::CsvRow row;
    input_cells(row, key, q);
    formats::append_error_cells(row, message, formats::result_csv_columns().size());
    out += row.str();
    out.push_back('\n');
}

bool parse_record_jsonl(std::string_view line, DatasetRecord& out, std::string& error, bool want_enclosure) {
    // The view form first (no allocation: the hot path of verify); a text it
    // declines (escapes, malformed) is read by parse_json, which names the reason.
    thread_local JsonFlat flat;
    if (flat.parse(line)) return record_from(flat.root(), out, error, want_enclosure);
    JsonValue o;
    if (!parse_json(line, o, error)) return false;
    return record_from(DomRef{&o}, out, error, want_enclosure);
}

bool CsvRecordParser::header(std::string_view line, std::string& error) {
    std::vector<std::string> cells;
    if (!formats::split_csv_line(line, cells)) return error = "malformed CSV header", false;
    const auto& want = dataset_csv_columns();
    col_.assign(want.size(), -1);
    for (std::size_t i = 0; i < cells.size(); ++i)
        for (std::size_t j = 0; j < want.size(); ++j)
            if (cells[i] == want[j]) col_[j] = static_cast<int>(i);
    for (const char* need : {"schema", "index", "family", "family_index", "s_x", "l_z", "status", "flags", "n_z"}) {
        for (std::size_t j = 0; j < want.size(); ++j)
            if (want[j] == need && col_[j] < 0) return error = std::string("CSV header lacks column '") + need + "'", false;
    }
    return true;
}

bool CsvRecordParser::parse(std::string_view line, DatasetRecord& out, std::string& error) const {
    std::vector<std::string> cells;
    const auto& names = dataset_csv_columns();
    // No accepted header yet (a malformed one leaves col_ empty): no column
    // can be found, and col_ must not be indexed.
    if (col_.size() != names.size()) return error = "no valid CSV header before this row", false;
    if (!formats::split_csv_line(line, cells)) return error = "unterminated quote", false;
    auto cell = [&](const char* name) -> std::string {
        for (std::size_t j = 0; j < names.size(); ++j)
            if (names[j] == name) return col_[j] >= 0 && static_cast<std::size_t>(col_[j]) < cells.size() ? cells[col_[j]] : "";
        return "";
    };
    out = DatasetRecord{};
    std::uint64_t schema = 0;
    if (!parse_uint(cell("schema"), schema) || schema != static_cast<std::uint64_t>(dataset_schema_version))
        return error = "bad or unsupported schema cell", false;
    if (!parse_uint(cell("index"), out.key.index) || !parse_uint(cell("family_index"), out.key.family_index))
        return error = "bad index cells", false;
    if (!parse_family(cell("family"), out.key.family)) return error = "unknown family '" + cell("family") + "'", false;
    if (!family_matches_schema(out.key.family, schema, error)) return false;  // CSV datasets are spheres (schema 1)
    static const char* axes[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
        std::string a = axes[i];
        if (!parse_double_text(cell(("s_" + a).c_str()), out.query.s[i]) ||
            !parse_double_text(cell(("l_" + a).c_str()), out.query.l[i]))
            return error = "bad input cell", false;
    }
    if (!cell("radius").empty()) {
        for (int i = 0; i < 3; ++i)
            if (!parse_double_text(cell(("center_" + std::string(axes[i])).c_str()), out.query.center[i]))
                return error = "bad centre cell", false;
        if (!parse_double_text(cell("radius"), out.query.radius)) return error = "bad radius cell", false;
    }
    std::string st = cell("status");
    if (st == "error") {
        out.error = true;
        out.message = cell("message");
        return true;
    }
    if (!status_from_string(st, out.classification.status)) return error = "unknown status '" + st + "'", false;
    std::vector<std::string> flag_list;
    std::string fl = cell("flags");
    for (std::size_t p = 0; p <= fl.size();) {
        std::size_t bar = fl.find('|', p);
        if (bar == std::string::npos) bar = fl.size();
        flag_list.push_back(fl.substr(p, bar - p));
        p = bar + 1;
    }
    if (!parse_flags(flag_list, out.classification.flags, error)) return false;
    if (out.classification.status != Status::reflects) return true;
    if (out.classification.flags.has(Flag::undecided)) {  // as in the JSONL reader
        out.undecided = true;
        out.n = {std::nan(""), std::nan(""), std::nan("")};
        return true;
    }
    for (int i = 0; i < 3; ++i)
        if (!parse_double_text(cell(("n_" + std::string(axes[i])).c_str()), out.n[i])) return error = "bad n cell", false;
    return true;
}

}  // namespace alhazen::datasets
