// The buffer-based writer of solve/classify records (docs/cli.md, "JSON
// Lines output" and "CSV output", format version 1): the bytes of
// result_json / result_csv_row / classification_* / error_* appended to a
// caller's buffer, with no heap allocation once the buffer has grown
// (numbers through core/number_text.hpp's write_* functions, flag and
// status names from fixed tables, enclosure endpoints written from their
// binary form by core::write_endpoint).  Equality with the string-building
// writers (json_writer.cpp, csv_writer.cpp, which remain the definition):
// the same fields in the same order with the same separators; a text that
// could need escaping (error messages, text-form endpoints) goes through
// the same escaping rules (append_json_quoted is json_quote appending; CSV
// cells the rule of csv_cell); an algebraic description (exact path only)
// is written by the string-building writer.  tests/formats/test_record_text.cpp
// checks byte equality on every status, flag, path and --bits 1000.
#include <charconv>
#include <cstring>

#include "core/number_text.hpp"
#include "formats/csv_writer.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::formats {

namespace {

// Appends [p, end) of a stack buffer: flushed into the output only when
// the next item might not fit (room()), so a record of binary endpoints is
// one append.
struct Buf {
    char b[4096];
    char* p = b;
    // Makes room for n more bytes (n <= sizeof b - 64: what precedes an
    // enclosure, at most ~450 bytes, always fits before a flush).
    void room(std::string& out, std::size_t n) {
        if (static_cast<std::size_t>(b + sizeof b - p) < n) flush(out);
    }
    void put(const char* s) {
        const std::size_t n = std::strlen(s);
        std::memcpy(p, s, n);
        p += n;
    }
    void put(char c) { *p++ = c; }
    void uint(std::uint64_t v) { p = std::to_chars(p, p + 24, v).ptr; }
    void flush(std::string& out) {
        out.append(b, static_cast<std::size_t>(p - b));
        p = b;
    }
};

void json_flags(Buf& b, Flags f) {
    b.put('[');
    bool first = true;
    for (Flag x : all_flags)
        if (f.has(x)) {
            if (!first) b.put(',');
            first = false;
            b.put('"');
            b.put(to_string(x));
            b.put('"');
        }
    b.put(']');
}

void csv_flags(Buf& b, Flags f) {
    bool first = true;
    for (Flag x : all_flags)
        if (f.has(x)) {
            if (!first) b.put('|');
            first = false;
            b.put(to_string(x));
        }
}

// The text of an endpoint into b, JSON-quoted (json: true) or as a CSV cell.
void endpoint(Buf& b, std::string& out, const Endpoint& e, bool json) {
    if (e.form() != Endpoint::Form::text) {
        if (json) b.put('"');
        b.p = core::write_endpoint(b.p, e);
        if (json) b.put('"');
        return;
    }
    b.flush(out);
    if (json)
        append_json_quoted(out, e.stored_text());
    else
        append_csv_cell(out, e.stored_text());
}

}  // namespace

void append_csv_cell(std::string& out, std::string_view s) {
    if (s.find_first_of(",\"\r\n") == std::string_view::npos) {
        out.append(s.data(), s.size());
        return;
    }
    out.push_back('"');
    for (char c : s) {
        if (c == '"') out.push_back('"');
        out.push_back(c);
    }
    out.push_back('"');
}

void append_result_json(std::string& out, std::uint64_t line, const Result& r, bool with_enclosure) {
    if (r.has_algebraic) {
        out += result_json(line, r, with_enclosure);
        return;
    }
    Buf b;
    b.put("{\"line\":");
    b.uint(line);
    b.put(",\"status\":\"");
    b.put(to_string(r.classification.status));
    b.put("\",\"flags\":");
    json_flags(b, r.classification.flags);
    if (r.classification.status == Status::reflects) {
        b.put(",\"n\":[");
        for (int i = 0; i < 3; ++i) {
            b.put(i ? ",\"" : "\"");
            b.p = core::write_hex_double(b.p, r.n[i]);
            b.put('"');
        }
        b.put("],\"n_decimal\":[");
        for (int i = 0; i < 3; ++i) {
            b.put(i ? ",\"" : "\"");
            b.p = core::write_shortest_decimal(b.p, r.n[i]);
            b.put('"');
        }
        b.put(']');
        if (with_enclosure) {
            b.put(",\"enclosure\":[");
            for (int i = 0; i < 3; ++i) {
                b.room(out, 2 * core::max_dyadic_text + 16);  // a coordinate's two endpoints fit
                b.put(i ? ",[" : "[");
                endpoint(b, out, r.enclosure[i].lo, true);
                b.put(',');
                endpoint(b, out, r.enclosure[i].hi, true);
                b.put(']');
            }
            b.put(r.n_exact ? "],\"exact\":true" : "],\"exact\":false");
        }
    }
    b.put('}');
    b.flush(out);
}

void append_classification_json(std::string& out, std::uint64_t line, const Classification& c) {
    Buf b;
    b.put("{\"line\":");
    b.uint(line);
    b.put(",\"status\":\"");
    b.put(to_string(c.status));
    b.put("\",\"flags\":");
    json_flags(b, c.flags);
    b.put('}');
    b.flush(out);
}

void append_error_json(std::string& out, std::uint64_t line, std::string_view message) {
    Buf b;
    b.put("{\"line\":");
    b.uint(line);
    b.put(",\"status\":\"error\",\"message\":");
    b.flush(out);
    append_json_quoted(out, message);
    out.push_back('}');
}

namespace {

// The result cells from status on (no algebraic description), into b / out.
void result_csv_cells(Buf& b, std::string& out, const Result& r, bool with_enclosure) {
    b.put(to_string(r.classification.status));
    b.put(',');
    csv_flags(b, r.classification.flags);
    const std::size_t columns = result_csv_columns().size();  // status .. message
    if (r.classification.status != Status::reflects) {
        for (std::size_t i = 2; i < columns; ++i) b.put(',');
        b.flush(out);
        return;
    }
    for (int i = 0; i < 3; ++i) {
        b.put(',');
        b.p = core::write_hex_double(b.p, r.n[i]);
    }
    for (int i = 0; i < 3; ++i) {
        b.put(',');
        b.p = core::write_shortest_decimal(b.p, r.n[i]);
    }
    if (with_enclosure) {
        for (int i = 0; i < 3; ++i) {
            b.room(out, 2 * core::max_dyadic_text + 16);  // a coordinate's two endpoints fit
            b.put(',');
            endpoint(b, out, r.enclosure[i].lo, false);
            b.put(',');
            endpoint(b, out, r.enclosure[i].hi, false);
        }
        b.put(r.n_exact ? ",true" : ",false");
    } else {
        b.put(",,,,,,,");
    }
    b.put(",,,,,,");  // algebraic_* (5) and message
    b.flush(out);
}

}  // namespace

void append_result_csv_row(std::string& out, std::uint64_t line, const Result& r, bool with_enclosure) {
    if (r.has_algebraic) {
        out += result_csv_row(line, r, with_enclosure);
        return;
    }
    Buf b;
    b.uint(line);
    b.put(',');
    result_csv_cells(b, out, r, with_enclosure);
}

void append_result_csv_cells(std::string& out, const Result& r, bool with_enclosure) {
    Buf b;
    result_csv_cells(b, out, r, with_enclosure);
}

void append_classification_csv_row(std::string& out, std::uint64_t line, const Classification& c) {
    Buf b;
    b.uint(line);
    b.put(',');
    b.put(to_string(c.status));
    b.put(',');
    csv_flags(b, c.flags);
    b.put(',');  // message
    b.flush(out);
}

void append_error_csv_row(std::string& out, std::uint64_t line, std::string_view message, std::size_t columns) {
    Buf b;
    b.uint(line);
    b.put(",error");
    if (columns >= 2) {
        for (std::size_t i = 2; i < columns; ++i) b.put(',');
        b.put(',');
    }
    b.flush(out);
    if (columns >= 2) append_csv_cell(out, message);
}

}  // namespace alhazen::formats
