// libFuzzer target: the record reader (src/formats/record_reader.cpp) and
// parse_number (src/core/number_parse.cpp) on arbitrary bytes
// (docs/hardening.md, "Fuzzing").
//
// Besides "no crash, no hang, no out-of-bounds read" (ASan + UBSan), each
// input is checked against oracles that do not use the code under test's
// own decisions:
//   1. Line accounting: an independent splitter of the input into physical
//      lines (after the documented BOM rule) predicts which lines yield a
//      record (a NUL anywhere, or a first non-blank byte other than '#'),
//      so records come in strictly increasing line order, none is lost or
//      invented, and each error message starts with "line N: ".
//   2. Fields: an independent tokenizer of the documented separator grammar
//      (words, commas, blanks; two commas in a row, a leading or a trailing
//      comma delimit an empty field) predicts the field count and, through
//      parse_number of each word, whether the record is ok and its exact
//      values.
//   3. Streaming: the same input read through a one-byte-at-a-time
//      streambuf gives the same records (buffer boundaries do not matter).
//   4. Round trip: an ok record written back as canonical exact text (and
//      as hex floats with commas and CRLF) reads back to the same values.
//   5. parse_number: exact_text() is canonical (GMP's canonical p/q form),
//      re-parses to itself, and as_double() is the round-to-nearest value:
//      equal to glibc's correctly rounded strtod whenever strtod consumes a
//      whole decimal or hex field and returns a finite value.
//   6. Error records serialise to JSON that is valid UTF-8 with no raw
//      control bytes.
#include <gmpxx.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "formats/record_reader.hpp"
#include "formats/json_writer.hpp"

namespace {

using namespace alhazen;

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "fuzz_record_parser oracle failed: %s\n", what);
    std::abort();
}

#define CHECK(cond)                        \
    do {                                   \
        if (!(cond)) fail(#cond);          \
    } while (0)

// A streambuf that hands out one byte per underflow().
class OneByteBuf : public std::streambuf {
public:
    explicit OneByteBuf(std::string_view s) : s_(s) {}

protected:
    int_type underflow() override {
        if (gptr() && gptr() < egptr()) return traits_type::to_int_type(*gptr());
        if (pos_ >= s_.size()) return traits_type::eof();
        ch_ = s_[pos_++];
        setg(&ch_, &ch_, &ch_ + 1);
        return traits_type::to_int_type(ch_);
    }

private:
    std::string_view s_;
    std::size_t pos_ = 0;
    char ch_ = 0;
};

bool same_number(const Number& a, const Number& b) {
    if (a.is_double() != b.is_double()) return false;
    double x = a.as_double(), y = b.as_double();
    // -0 and +0 both denote 0; otherwise compare exactly.
    if (!(x == y)) return false;
    return a.exact_text() == b.exact_text();
}

bool same_query(const Query& a, const Query& b) {
    for (int i = 0; i < 3; ++i)
        if (!same_number(a.s[i], b.s[i]) || !same_number(a.l[i], b.l[i]) || !same_number(a.center[i], b.center[i]))
            return false;
    return same_number(a.radius, b.radius);
}

bool same_records(const std::vector<formats::Record>& a, const std::vector<formats::Record>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].line != b[i].line || a[i].ok != b[i].ok || a[i].error != b[i].error) return false;
        if (a[i].ok && !same_query(a[i].query, b[i].query)) return false;
    }
    return true;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Independent tokenizer of one physical line (docs/cli.md, "Input format").
std::vector<std::string> tokenize(std::string_view line) {
    std::vector<std::string> fields;
    bool prev_comma = false, any = false;
    std::size_t i = 0;
    while (i < line.size()) {
        char c = line[i];
        if (is_blank(c)) {
            ++i;
        } else if (c == ',') {
            if (!any || prev_comma) fields.emplace_back();  // leading comma, or two in a row
            prev_comma = true;
            any = true;
            ++i;
        } else {
            std::size_t j = i;
            while (j < line.size() && !is_blank(line[j]) && line[j] != ',') ++j;
            fields.emplace_back(line.substr(i, j - i));
            prev_comma = false;
            any = true;
            i = j;
        }
    }
    if (prev_comma) fields.emplace_back();  // trailing comma
    return fields;
}

// Checks that `text` is valid UTF-8 without raw control bytes.
bool valid_json_text(std::string_view s) {
    for (std::size_t i = 0; i < s.size();) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        if (c < 0x20) return false;
        if (c < 0x80) {
            ++i;
            continue;
        }
        std::size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
        if (len == 0 || c > 0xF4 || i + len > s.size()) return false;
        for (std::size_t k = 1; k < len; ++k)
            if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
        i += len;
    }
    return true;
}

bool has_exponent_or_slash(std::string_view s) {
    for (char c : s)
        if (c == 'e' || c == 'E' || c == 'p' || c == 'P' || c == '/') return true;
    return false;
}

// Oracle 5 on one field.
void check_number(std::string_view field) {
    NumberParse p = parse_number(field);
    if (!p.ok) {
        CHECK(!p.error.empty());
        return;
    }
    const std::string t = p.value.exact_text();
    mpq_class q(t, 10);
    q.canonicalize();
    CHECK(q.get_str(10) == t);
    // A short field such as "1e100000" can denote a value whose canonical
    // text is longer than the field limit; it re-parses only within it.
    if (t.size() <= max_number_chars) {
        NumberParse again = parse_number(t);
        CHECK(again.ok && same_number(again.value, p.value));
    }
    const double d = p.value.as_double();
    CHECK(std::isfinite(d));
    if (p.value.is_double()) {
        CHECK(mpq_class(d) == q);
        NumberParse h = parse_number(formats::hex_double(d));
        CHECK(h.ok && h.value.is_double() && h.value.exact_text() == t);
    } else {
        CHECK(mpq_class(d) != q);
    }
    // glibc's strtod rounds correctly to nearest; compare where it applies.
    if (field.find('/') == std::string_view::npos && field.size() < 4096) {
        std::string z(field);
        char* end = nullptr;
        double s = std::strtod(z.c_str(), &end);
        if (end == z.c_str() + z.size() && std::isfinite(s) && std::fabs(s) <= 0x1.fffffffffffffp+1023)
            CHECK(s == d);
    }
}

// Oracle 5, reverse direction: a plain finite decimal or hex float without
// exponent that strtod consumes whole must parse.
void check_strtod_accepts(std::string_view field) {
    if (field.empty() || field.size() > 2000 || has_exponent_or_slash(field)) return;
    for (char c : field) {
        bool ok = (c >= '0' && c <= '9') || c == '.' || c == '+' || c == '-' || c == 'x' || c == 'X' ||
                  (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
        if (!ok) return;
    }
    std::string z(field);
    char* end = nullptr;
    double s = std::strtod(z.c_str(), &end);
    if (end == z.c_str() + z.size() && std::isfinite(s)) CHECK(parse_number(field).ok);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::vector<formats::Record> recs = formats::read_all_records(text);

    // 3. Streaming one byte at a time gives the same records.
    {
        OneByteBuf buf(text);
        std::istream in(&buf);
        formats::RecordReader reader(in);
        std::vector<formats::Record> again;
        formats::Record r;
        while (reader.next(r)) again.push_back(r);
        CHECK(same_records(recs, again));
    }

    // 1 and 2. Independent line splitting and tokenizing.
    std::string_view body = text;
    if (body.size() >= 3 && body.substr(0, 3) == "\xEF\xBB\xBF") body.remove_prefix(3);
    // Physical lines are the segments between '\n's; an empty segment after
    // the last '\n' yields nothing, so it need not be told apart.
    std::size_t k = 0;
    std::uint64_t line_no = 0;
    for (std::size_t pos = 0; pos <= body.size();) {
        std::size_t nl = body.find('\n', pos);
        std::string_view line = body.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
        ++line_no;
        std::size_t first = 0;
        while (first < line.size() && is_blank(line[first])) ++first;
        const bool has_nul = line.find('\0') != std::string_view::npos;
        const bool yields = has_nul || (first < line.size() && line[first] != '#');
        if (yields) {
            CHECK(k < recs.size());
            const formats::Record& r = recs[k++];
            CHECK(r.line == line_no);
            if (has_nul) {
                CHECK(!r.ok);
            } else {
                std::vector<std::string> f = tokenize(line);
                bool ok = f.size() == 6 || f.size() == 10;
                std::vector<Number> v;
                for (std::size_t i = 0; ok && i < f.size(); ++i) {
                    NumberParse p = parse_number(f[i]);
                    ok = p.ok;
                    if (ok) v.push_back(p.value);
                }
                CHECK(r.ok == ok);
                if (ok) {
                    const Query& q = r.query;
                    for (int i = 0; i < 3; ++i) {
                        CHECK(same_number(q.s[i], v[static_cast<std::size_t>(i)]));
                        CHECK(same_number(q.l[i], v[static_cast<std::size_t>(3 + i)]));
                    }
                    if (v.size() == 10) {
                        for (int i = 0; i < 3; ++i) CHECK(same_number(q.center[i], v[static_cast<std::size_t>(6 + i)]));
                        CHECK(same_number(q.radius, v[9]));
                    } else {
                        for (int i = 0; i < 3; ++i) CHECK(q.center[i].is_double() && q.center[i].as_double() == 0.0);
                        CHECK(q.radius.is_double() && q.radius.as_double() == 1.0);
                    }
                }
                for (const std::string& w : f) {
                    if (w.size() > max_number_chars + 1) continue;
                    check_number(w);
                    check_strtod_accepts(w);
                }
            }
            if (!r.ok) {
                const std::string prefix = "line " + std::to_string(line_no) + ": ";
                CHECK(r.error.compare(0, prefix.size(), prefix) == 0);
                CHECK(valid_json_text(formats::error_json(r.line, r.error)));
            }
        }
        if (nl == std::string_view::npos) break;
        pos = nl + 1;
    }
    CHECK(k == recs.size());

    // 4. Round trip of canonical text.
    for (const formats::Record& r : recs) {
        if (!r.ok) continue;
        const Query& q = r.query;
        const Number* all[10] = {&q.s[0], &q.s[1], &q.s[2], &q.l[0], &q.l[1], &q.l[2],
                                 &q.center[0], &q.center[1], &q.center[2], &q.radius};
        std::string exact, hex;
        bool fits = true;
        for (const Number* n : all) fits = fits && n->exact_text().size() <= max_number_chars;
        if (!fits) continue;
        for (const Number* n : all) {
            exact += n->exact_text() + " ";
            hex += (n->is_double() ? formats::hex_double(n->as_double()) : n->exact_text()) + ", ";
        }
        hex.resize(hex.size() - 2);
        const std::string two = "# comment\r\n" + exact + "\r\n\t" + hex;
        std::vector<formats::Record> back = formats::read_all_records(two);
        CHECK(back.size() == 2);
        CHECK(back[0].ok && back[0].line == 2 && same_query(back[0].query, q));
        CHECK(back[1].ok && back[1].line == 3 && same_query(back[1].query, q));
    }

    // 5. The whole input as one field.
    if (size <= max_number_chars + 1) {
        check_number(text);
        check_strtod_accepts(text);
    }
    return 0;
}
