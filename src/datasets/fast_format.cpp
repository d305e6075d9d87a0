// Allocation-free record writer; see fast_format.hpp for the contract and
// the byte-equality argument (number texts: core/number_text.hpp).
#include "datasets/fast_format.hpp"

#include <charconv>

#include "formats/csv_writer.hpp"

namespace alhazen::datasets {

namespace {

char* put(char* p, const char* s) noexcept {
    while (*s) *p++ = *s++;
    return p;
}

char* put_uint(char* p, std::uint64_t v) noexcept { return std::to_chars(p, p + 24, v).ptr; }

// Appends an endpoint's text quoted (binary forms: written from the binary
// value, never needing escapes); false when a text needs escaping.
bool quoted(std::string& out, const Endpoint& e) {
    if (e.form() != Endpoint::Form::text) {
        char buf[core::max_dyadic_text + 2];
        char* p = buf;
        *p++ = '"';
        p = core::write_endpoint(p, e);
        *p++ = '"';
        out.append(buf, static_cast<std::size_t>(p - buf));
        return true;
    }
    const std::string_view s = e.stored_text();
    if (!json_plain(s)) return false;
    out.push_back('"');
    out.append(s.data(), s.size());
    out.push_back('"');
    return true;
}

char* hex3(char* p, const std::array<double, 3>& v) {
    *p++ = '[';
    for (int i = 0; i < 3; ++i) {
        if (i) *p++ = ',';
        *p++ = '"';
        p = write_hex_double(p, v[i]);
        *p++ = '"';
    }
    *p++ = ']';
    return p;
}

char* dec3(char* p, const std::array<double, 3>& v) {
    *p++ = '[';
    for (int i = 0; i < 3; ++i) {
        if (i) *p++ = ',';
        *p++ = '"';
        p = write_shortest_decimal(p, v[i]);
        *p++ = '"';
    }
    *p++ = ']';
    return p;
}

}  // namespace

bool json_plain(std::string_view s) noexcept {
    for (char c : s) {
        auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7F || c == '"' || c == '\\') return false;
    }
    return true;
}

void append_record_jsonl_fast(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r) {
    if (r.has_algebraic) return append_record_jsonl(out, key, q, r);
    const std::size_t rollback = out.size();
    char buf[2048];  // > the longest record without enclosures (about 1100 bytes)
    char* p = put(buf, "{\"schema\":");
    p = put_uint(p, static_cast<std::uint64_t>(dataset_schema_version));
    p = put(p, ",\"index\":");
    p = put_uint(p, key.index);
    p = put(p, ",\"family\":\"");
    p = put(p, family_name(key.family));
    p = put(p, "\",\"family_index\":");
    p = put_uint(p, key.family_index);
    const bool unit = is_unit_sphere(q);
    p = hex3(put(p, ",\"s\":"), q.s);
    p = hex3(put(p, ",\"l\":"), q.l);
    if (!unit) {
        p = hex3(put(p, ",\"center\":"), q.center);
        p = write_hex_double(put(p, ",\"radius\":\""), q.radius);
        *p++ = '"';
    }
    p = dec3(put(p, ",\"s_decimal\":"), q.s);
    p = dec3(put(p, ",\"l_decimal\":"), q.l);
    if (!unit) {
        p = dec3(put(p, ",\"center_decimal\":"), q.center);
        p = write_shortest_decimal(put(p, ",\"radius_decimal\":\""), q.radius);
        *p++ = '"';
    }
    p = put(p, ",\"status\":\"");
    p = put(p, to_string(r.classification.status));
    p = put(p, "\",\"flags\":[");
    bool first = true;
    for (Flag f : all_flags)
        if (r.classification.flags.has(f)) {
            if (!first) *p++ = ',';
            first = false;
            *p++ = '"';
            p = put(p, to_string(f));
            *p++ = '"';
        }
    *p++ = ']';
    if (r.classification.status != Status::reflects) {
        *p++ = '}';
        *p++ = '\n';
        out.append(buf, static_cast<std::size_t>(p - buf));
        return;
    }
    p = hex3(put(p, ",\"n\":"), r.n);
    p = dec3(put(p, ",\"n_decimal\":"), r.n);
    p = put(p, ",\"enclosure\":[");
    out.append(buf, static_cast<std::size_t>(p - buf));
    for (int i = 0; i < 3; ++i) {
        if (i) out.push_back(',');
        out.push_back('[');
        bool ok = quoted(out, r.enclosure[i].lo);
        out.push_back(',');
        ok = ok && quoted(out, r.enclosure[i].hi);
        out.push_back(']');
        if (!ok) {
            out.resize(rollback);
            return append_record_jsonl(out, key, q, r);
        }
    }
    out += r.n_exact ? "],\"exact\":true}\n" : "],\"exact\":false}\n";
}

void append_record_csv_fast(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r) {
    if (r.has_algebraic) return append_record_csv(out, key, q, r);
    // Every input cell is a number or a family name: none needs CSV quoting.
    char buf[2048];  // > 4 integers + 24 number texts of at most max_double_text bytes + commas
    char* p = put_uint(buf, static_cast<std::uint64_t>(dataset_schema_version));
    *p++ = ',';
    p = put_uint(p, key.index);
    *p++ = ',';
    p = put(p, family_name(key.family));
    *p++ = ',';
    p = put_uint(p, key.family_index);
    const bool unit = is_unit_sphere(q);
    for (int form = 0; form < 2; ++form) {
        auto text = [form](char* at, double v) { return form == 0 ? write_hex_double(at, v) : write_shortest_decimal(at, v); };
        for (double v : q.s) *p++ = ',', p = text(p, v);
        for (double v : q.l) *p++ = ',', p = text(p, v);
        if (unit) {
            p = put(p, ",,,,");
        } else {
            for (double v : q.center) *p++ = ',', p = text(p, v);
            *p++ = ',';
            p = text(p, q.radius);
        }
    }
    *p++ = ',';
    out.append(buf, static_cast<std::size_t>(p - buf));
    formats::append_result_csv_cells(out, r, true);
    out.push_back('\n');
}

}  // namespace alhazen::datasets
