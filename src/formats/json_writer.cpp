// JSON Lines writer (docs/cli.md, "JSON Lines output", format version 1).
//
// Every number is written as a JSON *string* of exact text so that no JSON
// parser can round it: "n" in the C99 %a form of the correctly rounded
// double (exact), "n_decimal" the shortest decimal that reads back as that
// double, enclosure endpoints as the exact text the library produced.
// Degenerate cases: records whose status is not reflects carry no "n",
// "n_decimal", "enclosure", "exact", "algebraic"; -0.0 is written "-0x0p+0"
// and "-0" (it can only arise as the correct rounding of a tiny negative
// value); bytes that are not valid UTF-8 in a message are replaced by
// U+FFFD so every line is valid JSON.  A coordinate of N beyond the binary64
// range rounds to an infinity: it is written "Infinity" / "-Infinity" in
// both "n" and "n_decimal" (a string like every number here; Python's
// float() and float.fromhex(), strtod, std::from_chars, JavaScript's
// Number(), Java's Double.parseDouble and pandas all read it as +-inf;
// docs/cli.md, "Infinities"), never "0x1p+1024" or "inf"; the enclosure
// keeps its finite exact endpoints.  NaN (never an output) is "NaN".
#include <cstdio>

#include "core/number_text.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::formats {

namespace {

// Returns the length of the valid UTF-8 sequence starting at s[i], or 0.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
    auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    unsigned char c = b(i);
    std::size_t len = 0;
    unsigned cp = 0;
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
        cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        cp = c & 0x07u;
    } else {
        return 0;
    }
    if (i + len > s.size()) return 0;
    for (std::size_t k = 1; k < len; ++k) {
        if ((b(i + k) & 0xC0u) != 0x80u) return 0;
        cp = (cp << 6) | (b(i + k) & 0x3Fu);
    }
    if ((len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
        return 0;
    return len;
}

}  // namespace

std::string json_quote(std::string_view s) {
    std::string out;
    out.reserve(s.size() + 2);
    append_json_quoted(out, s);
    return out;
}

void append_json_quoted(std::string& out, std::string_view s) {
    out.push_back('"');
    for (std::size_t i = 0; i < s.size();) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        if (c >= 0x80) {
            std::size_t len = utf8_sequence(s, i);
            if (len == 0) {
                out += "\xEF\xBF\xBD";  // U+FFFD
                ++i;
            } else {
                out.append(s.data() + i, len);
                i += len;
            }
            continue;
        }
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            default:
                if (c < 0x20 || c == 0x7F) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
                    out += buf;
                } else {
                    out.push_back(static_cast<char>(c));
                }
        }
        ++i;
    }
    out.push_back('"');
}

std::string json_string_array(const std::vector<std::string>& values) {
    std::string out = "[";
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (i) out.push_back(',');
        out += json_quote(values[i]);
    }
    out.push_back(']');
    return out;
}

JsonObject& JsonObject::add_raw(std::string_view key, std::string_view json) {
    body_.push_back(body_.empty() ? '{' : ',');
    body_ += json_quote(key);
    body_.push_back(':');
    body_.append(json.data(), json.size());
    return *this;
}

JsonObject& JsonObject::add_string(std::string_view key, std::string_view value) { return add_raw(key, json_quote(value)); }
JsonObject& JsonObject::add_uint(std::string_view key, std::uint64_t value) { return add_raw(key, std::to_string(value)); }
JsonObject& JsonObject::add_int(std::string_view key, std::int64_t value) { return add_raw(key, std::to_string(value)); }
JsonObject& JsonObject::add_bool(std::string_view key, bool value) { return add_raw(key, value ? "true" : "false"); }
JsonObject& JsonObject::add_string_array(std::string_view key, const std::vector<std::string>& values) {
    return add_raw(key, json_string_array(values));
}
JsonObject& JsonObject::add_object(std::string_view key, const JsonObject& value) { return add_raw(key, value.str()); }

std::string JsonObject::str() const { return body_.empty() ? std::string("{}") : body_ + "}"; }

void append_classification_fields(JsonObject& o, const Classification& c) {
    o.add_string("status", to_string(c.status));
    o.add_string_array("flags", flag_names(c.flags));
}

JsonObject algebraic_json(const AlgebraicDescription& a) {
    JsonObject o;
    o.add_string("kind", a.kind);
    o.add_string_array("factor", a.factor);
    o.add_string_array("interval", {a.lo, a.hi});
    o.add_string("x", a.x_expression);
    return o;
}

void append_result_fields(JsonObject& o, const Result& r, bool with_enclosure) {
    append_classification_fields(o, r.classification);
    if (r.classification.status != Status::reflects) return;
    o.add_string_array("n", {hex_double(r.n[0]), hex_double(r.n[1]), hex_double(r.n[2])});
    o.add_string_array("n_decimal", {shortest_decimal(r.n[0]), shortest_decimal(r.n[1]), shortest_decimal(r.n[2])});
    if (with_enclosure && !r.classification.flags.has(Flag::undecided)) {  // undecided: no enclosure
        std::string enc = "[";
        for (int i = 0; i < 3; ++i) {
            if (i) enc.push_back(',');
            enc += json_string_array({r.enclosure[i].lo.text(), r.enclosure[i].hi.text()});
        }
        enc.push_back(']');
        o.add_raw("enclosure", enc);
        o.add_bool("exact", r.n_exact);
    }
    if (r.has_algebraic) o.add_object("algebraic", algebraic_json(r.algebraic));
}

std::string result_json(std::uint64_t line, const Result& r, bool with_enclosure) {
    JsonObject o;
    o.add_uint("line", line);
    append_result_fields(o, r, with_enclosure);
    return o.str();
}

std::string classification_json(std::uint64_t line, const Classification& c) {
    JsonObject o;
    o.add_uint("line", line);
    append_classification_fields(o, c);
    return o.str();
}

std::string error_json(std::uint64_t line, std::string_view message) {
    JsonObject o;
    o.add_uint("line", line).add_string("status", "error").add_string("message", message);
    return o.str();
}

}  // namespace alhazen::formats
