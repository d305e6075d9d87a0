// Allocation-free record writer; see fast_format.hpp for the contract and
// the byte-equality argument.  Hex form: a binary64 with biased exponent e
// and fraction f (52 bits) is 1.f * 2^(e-1023) when e > 0 (printed
// "0x1.<f>p<e-1023>"), 0.f * 2^-1022 when e = 0 and f != 0 (printed
// "0x0.<f>p-1022"), and zero when both vanish; the 13 hex digits of f are
// printed without trailing zeros, and without the '.' when none remain.
#include "datasets/fast_format.hpp"

#include <charconv>
#include <cstring>

namespace alhazen::datasets {

namespace {

constexpr char hexdigits[] = "0123456789abcdef";

char* put(char* p, const char* s) noexcept {
    while (*s) *p++ = *s++;
    return p;
}

char* put_uint(char* p, std::uint64_t v) noexcept { return std::to_chars(p, p + 24, v).ptr; }

// Writes the text of a non-finite value (biased exponent 0x7FF) of bits `bits`.
char* write_nonfinite(char* p, std::uint64_t bits) noexcept {
    if ((bits & ((std::uint64_t{1} << 52) - 1)) != 0) return put(p, "NaN");
    return put(p, (bits >> 63) ? "-Infinity" : "Infinity");
}

// Appends a text that needs no escaping, quoted; false when it needs escaping.
bool quoted(std::string& out, std::string_view s) {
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

char* write_hex_double(char* p, double d) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    const int e = static_cast<int>((bits >> 52) & 0x7FF);
    if (e == 0x7FF) return write_nonfinite(p, bits);
    if (bits >> 63) *p++ = '-';
    std::uint64_t f = bits & ((std::uint64_t{1} << 52) - 1);
    *p++ = '0';
    *p++ = 'x';
    if (e == 0 && f == 0) return put(p, "0p+0");
    *p++ = e == 0 ? '0' : '1';
    if (f != 0) {
        *p++ = '.';
        int digits = 13;
        while ((f & 0xF) == 0) f >>= 4, --digits;
        for (int i = digits - 1; i >= 0; --i) *p++ = hexdigits[(f >> (4 * i)) & 0xF];
    }
    int x = e == 0 ? -1022 : e - 1023;
    *p++ = 'p';
    *p++ = x < 0 ? '-' : '+';
    return put_uint(p, static_cast<std::uint64_t>(x < 0 ? -x : x));
}

char* write_shortest_decimal(char* p, double d) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    if (((bits >> 52) & 0x7FF) == 0x7FF) return write_nonfinite(p, bits);
    return std::to_chars(p, p + 32, d).ptr;
}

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

}  // namespace alhazen::datasets
