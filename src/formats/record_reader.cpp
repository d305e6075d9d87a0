// Record reader (docs/cli.md, "Input format").
//
// A character-level state machine over one physical line, fed from the
// stream's buffer, so that memory is bounded whatever the line length:
//   - a field is a maximal run of characters other than space, tab, CR,
//     comma and NUL; at most max_number_chars + 1 characters of it are kept
//     (enough for parse_number to report "too long"), and at most max_fields
//     fields are kept (the rest are only counted, for the message);
//   - separators: a run of blanks (space, tab, CR) containing at most one
//     comma; a second comma in the same run, a comma at the start of the
//     line, or a comma at its end, delimits an empty field;
//   - a line whose first non-blank character is '#', or that has only
//     blanks, is skipped; a NUL byte anywhere on a line makes the line an
//     error record (NUL is never a valid character of a text record);
//   - the byte-order mark EF BB BF is skipped at the very start of input;
//   - a final line without '\n' is still a line;
//   - a CSV header (is_header_fields) on the first line that is neither
//     blank nor a comment is skipped; one after a record, or a second one,
//     is an error record saying so.
// Line numbers count every physical line, skipped ones included.  Numbers
// are parsed in the reader's NumberMode (parse_number(text, mode)).
#include <cstring>
#include <exception>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <memory>
#include <new>
#include <istream>
#include <sstream>

#include "formats/record_reader.hpp"

#include "core/number_text.hpp"

namespace alhazen::formats {

namespace {

const auto& field_names = input_field_names;

char lower(char c) noexcept { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

// True when `f` spells input `i`: "sx", "s_x", "s.x" (any case), or for r
// "r" / "radius"; optionally in double quotes.
bool header_name(std::string_view f, std::size_t i) noexcept {
    if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
    std::string g;
    for (char c : f) {
        if (g.size() > 8) return false;
        g.push_back(lower(c));
    }
    if (i == 9) return g == "r" || g == "radius";
    const char p = field_names[i][0], a = field_names[i][1];
    if (g.size() == 2) return g[0] == p && g[1] == a;
    return g.size() == 3 && g[0] == p && (g[1] == '_' || g[1] == '.') && g[2] == a;
}

// Returns `f` for quoting in a message: at most 40 bytes, non-printable
// bytes as \xNN.
std::string quoted_field(std::string_view f) {
    std::string out = "'";
    std::size_t n = f.size() > 40 ? 32 : f.size();
    for (std::size_t i = 0; i < n; ++i) {
        unsigned char c = static_cast<unsigned char>(f[i]);
        if (c >= 0x20 && c < 0x7F && c != '\\') {
            out.push_back(static_cast<char>(c));
        } else {
            static const char hex[] = "0123456789abcdef";
            out += "\\x";
            out.push_back(hex[c >> 4]);
            out.push_back(hex[c & 15]);
        }
    }
    if (n < f.size()) out += "...";
    out.push_back('\'');
    return out;
}

}  // namespace

bool is_header_fields(const std::vector<std::string>& fields, std::size_t count) noexcept {
    if ((count != 6 && count != 10) || fields.size() < count) return false;
    for (std::size_t i = 0; i < count; ++i)
        if (!header_name(fields[i], i)) return false;
    return true;
}

namespace {

bool header_views(const std::string_view* fields, std::size_t count) noexcept {
    if (count != 6 && count != 10) return false;
    for (std::size_t i = 0; i < count; ++i)
        if (!header_name(fields[i], i)) return false;
    return true;
}

}  // namespace

namespace {

// Makes `n` the Number of the binary64 value v, as n = Number(v) does,
// without the temporary and the move of its (empty) rational text: the old
// value is destroyed and the new one constructed in its place (a Number has
// no const or reference member, so the name n then denotes the new object,
// [basic.life]/8; both steps are noexcept).  Called once per field of every
// record: the move assignment was ~40 instructions a field.
inline void set_double(Number& n, double v) noexcept {
    n.~Number();
    ::new (static_cast<void*>(&n)) Number(v);
}

// Builds the record from the kept fields and the total field count.
void make_record(const std::string_view* fields, std::size_t count, std::uint64_t line, NumberMode mode,
                 Record& rec) {
    rec.line = line;
    rec.ok = false;
    rec.error.clear();
    auto where = [line] { return "line " + std::to_string(line) + ": "; };
    if (count != 6 && count != 10) {
        rec.error = where() + "expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got " + std::to_string(count);
        return;
    }
    // The common case: six or ten binary64 fields read without allocation
    // (core::read_binary64; parse_number gives the same Numbers).
    double d[max_fields];
    std::size_t k = 0;
    while (k < count && core::read_binary64(fields[k], mode, d[k])) ++k;
    if (k == count) {
        Query& q = rec.query;
        for (int i = 0; i < 3; ++i) {
            set_double(q.s[i], d[i]);
            set_double(q.l[i], d[3 + i]);
            set_double(q.center[i], count == 10 ? d[6 + i] : 0.0);
        }
        set_double(q.radius, count == 10 ? d[9] : 1.0);
        rec.ok = true;
        return;
    }
    Number v[max_fields];
    for (std::size_t i = 0; i < k; ++i) v[i] = Number(d[i]);
    for (std::size_t i = k; i < count; ++i) {
        NumberParse p = parse_number(fields[i], mode);
        if (!p.ok) {
            rec.error = where() + "field " + std::to_string(i + 1) + " (" + field_names[i] + ") " +
                        quoted_field(fields[i]) + ": " + p.error;
            return;
        }
        v[i] = std::move(p.value);
    }
    rec.query.s = {v[0], v[1], v[2]};
    rec.query.l = {v[3], v[4], v[5]};
    if (count == 10) {
        rec.query.center = {v[6], v[7], v[8]};
        rec.query.radius = v[9];
    } else {
        rec.query.center = {Number(0.0), Number(0.0), Number(0.0)};
        rec.query.radius = Number(1.0);
    }
    rec.ok = true;
}

bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

// The state of the line being read.
struct LineState {
    std::vector<std::string>& fields;  // buffers for the first max_fields fields
    std::size_t count = 0;             // number of fields seen
    bool started = false;             // any byte on this line
    bool nonblank = false;            // any non-blank byte
    bool comment = false;
    bool in_field = false;
    bool comma_pending = false;       // a comma since the last field ended
    std::uint64_t column = 0;
    std::uint64_t nul_column = 0;     // 1-based column of the first NUL, 0 if none

    explicit LineState(std::vector<std::string>& buffers) : fields(buffers) {
        if (fields.size() < max_fields) fields.resize(max_fields);
    }
    void reset() {
        count = 0;
        started = nonblank = comment = in_field = comma_pending = false;
        column = nul_column = 0;
    }
    void new_field() {
        ++count;
        if (count <= max_fields) fields[count - 1].clear();
    }
    void feed(char c) {
        started = true;
        ++column;
        if (c == '\0') {
            if (nul_column == 0) nul_column = column;
            in_field = false;
            return;
        }
        if (comment || nul_column) return;
        if (!nonblank) {
            if (is_blank(c)) return;
            if (c == '#') {
                comment = true;
                return;
            }
            nonblank = true;
        }
        if (c == ',') {
            if (in_field) {
                in_field = false;
            } else if (comma_pending || count == 0) {
                new_field();  // empty field
            }
            comma_pending = true;
            return;
        }
        if (is_blank(c)) {
            in_field = false;
            return;
        }
        if (!in_field) {
            new_field();
            in_field = true;
            comma_pending = false;
        }
        if (count <= max_fields && fields[count - 1].size() <= max_number_chars) fields[count - 1].push_back(c);
    }
    // Ends the line; returns true and fills `out` when it holds a record.
    // A header line is skipped when `header_allowed` (and then `header` is
    // set), else it is an error record.
    bool finish(std::uint64_t line, Record& out, NumberMode mode, bool header_allowed, bool& header) {
        header = false;
        if (nul_column) {
            out.line = line;
            out.ok = false;
            out.error = "line " + std::to_string(line) + ": NUL byte at column " + std::to_string(nul_column);
            return true;
        }
        if (comment || !nonblank) return false;
        if (comma_pending) new_field();  // trailing comma: an empty last field
        std::string_view views[max_fields];
        for (std::size_t i = 0; i < count && i < max_fields; ++i) views[i] = fields[i];
        if (header_views(views, count)) {
            if (header_allowed) {
                header = true;
                return false;
            }
            out.line = line;
            out.ok = false;
            out.error = "line " + std::to_string(line) +
                        ": a CSV header line (sx,sy,sz,...) is accepted only as the first line, before any record";
            return true;
        }
        make_record(views, count, line, mode, out);
        return true;
    }
};

namespace {

// One table lookup per byte: 0 a field byte, 1 a blank, 2 a comma, 3 NUL.
constexpr struct ByteClass {
    unsigned char v[256];
    constexpr ByteClass() : v() {
        v[static_cast<unsigned char>(' ')] = v[static_cast<unsigned char>('\t')] = 1;
        v[static_cast<unsigned char>('\r')] = 1;
        v[static_cast<unsigned char>(',')] = 2;
        v[0] = 3;
    }
} byte_class{};

// The first index j >= i with b[j] a blank, comma or NUL (n when none).
// SSE2 (every x86-64): sixteen bytes compared with the five separators at
// once, the first match the lowest bit of the byte mask; the last (partial)
// step reloads the line's final sixteen bytes and drops the mask bits below
// i, so no byte outside [b, b + n) is read.  Elsewhere one byte at a time.
inline std::size_t field_end(const char* b, std::size_t i, std::size_t n) noexcept {
#if defined(__SSE2__)
    if (n >= 16) {
        const __m128i sp = _mm_set1_epi8(' '), tab = _mm_set1_epi8('\t'), cr = _mm_set1_epi8('\r'),
                      comma = _mm_set1_epi8(','), nul = _mm_setzero_si128();
        auto separators = [&](const char* at) {
            const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(at));
            const __m128i m = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(x, sp), _mm_cmpeq_epi8(x, tab)),
                                           _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(x, cr), _mm_cmpeq_epi8(x, comma)),
                                                        _mm_cmpeq_epi8(x, nul)));
            return static_cast<unsigned>(_mm_movemask_epi8(m));
        };
        for (; i + 16 <= n; i += 16)
            if (const unsigned bits = separators(b + i)) return i + static_cast<std::size_t>(__builtin_ctz(bits));
        if (i >= n) return n;
        const unsigned bits = separators(b + n - 16) >> (i - (n - 16));
        return bits ? i + static_cast<std::size_t>(__builtin_ctz(bits)) : n;
    }
#endif
    while (i < n && byte_class.v[static_cast<unsigned char>(b[i])] == 0) ++i;
    return i;
}

// A line holding a NUL byte: the character-level rules (LineState) decide, rarely.
bool parse_line_bytewise(std::string_view text, std::uint64_t line, NumberMode mode, bool header_allowed, Record& out,
                         bool& header) {
    std::vector<std::string> buffers;
    LineState st(buffers);
    for (char c : text) st.feed(c);
    return st.finish(line, out, mode, header_allowed, header);
}

}  // namespace

Record record_from_fields(const std::vector<std::string>& fields, std::uint64_t line, NumberMode mode) {
    Record rec;
    std::string_view views[max_fields];
    for (std::size_t i = 0; i < fields.size() && i < max_fields; ++i) views[i] = fields[i];
    make_record(views, fields.size(), line, mode, rec);
    return rec;
}

bool parse_record_line(std::string_view text, std::uint64_t line, NumberMode mode, bool header_allowed, Record& out,
                       bool& header) {
    header = false;
    const char* const b = text.data();
    const std::size_t n = text.size();
    std::size_t i = 0;
    while (i < n && is_blank(b[i])) ++i;
    if (i == n) return false;  // a blank line
    if (b[i] == '#')           // a comment line, unless it holds a NUL byte
        return std::memchr(b + i, '\0', n - i) && parse_line_bytewise(text, line, mode, header_allowed, out, header);
    // The separator rules of LineState::feed, on views of the line.
    std::string_view f[max_fields];
    std::size_t count = 0;
    bool comma_pending = false;
    while (i < n) {
        const unsigned k = byte_class.v[static_cast<unsigned char>(b[i])];
        if (k == 0) {  // a field: to the next blank, comma or NUL
            const std::size_t start = i;
            i = field_end(b, i + 1, n);
            if (i < n && b[i] == '\0') return parse_line_bytewise(text, line, mode, header_allowed, out, header);
            if (++count <= max_fields) {
                std::size_t len = i - start;
                if (len > max_number_chars + 1) len = max_number_chars + 1;  // what LineState keeps
                f[count - 1] = std::string_view(b + start, len);
            }
            comma_pending = false;
            continue;
        }
        if (k == 3) return parse_line_bytewise(text, line, mode, header_allowed, out, header);  // NUL
        if (k == 2) {
            // A comma after a comma (blanks between) or at the line's start
            // delimits an empty field; one after a field does not.
            if (comma_pending || count == 0) {
                ++count;
                if (count <= max_fields) f[count - 1] = std::string_view();
            }
            comma_pending = true;
        }
        ++i;
    }
    if (comma_pending) {
        ++count;  // trailing comma: an empty last field
        if (count <= max_fields) f[count - 1] = std::string_view();
    }
    // A header's first field spells sx (is_header_fields): it starts with 's',
    // 'S' or '"', which no number does.
    if (count && !f[0].empty() && (f[0][0] == 's' || f[0][0] == 'S' || f[0][0] == '"') && header_views(f, count)) {
        if (header_allowed) {
            header = true;
            return false;
        }
        out.line = line;
        out.ok = false;
        out.error = "line " + std::to_string(line) +
                    ": a CSV header line (sx,sy,sz,...) is accepted only as the first line, before any record";
        return true;
    }
    make_record(f, count, line, mode, out);
    return true;
}

bool LongLine::feed(const char* data, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
        if (data[k] == '\n') return consumed_ = k + 1, true;
        state().feed(data[k]);
    }
    consumed_ = n;
    return false;
}

bool LongLine::finish(std::uint64_t line, NumberMode mode, bool header_allowed, Record& out, bool& header) {
    const bool got = state().finish(line, out, mode, header_allowed, header);
    state().reset();
    return got;
}

LineState& LongLine::state() {
    if (!state_) state_ = std::make_unique<LineState>(buffers_);
    return *state_;
}

LongLine::LongLine() = default;
LongLine::~LongLine() = default;

bool RecordReader::next(Record& out) {
    if (failed()) return false;
    try {
        return next_unchecked(out);
    } catch (const std::exception& e) {
        // std::filebuf reports read errors (EISDIR, EIO) by throwing.
        read_error_ = std::string("read error after line ") + std::to_string(line_) + ": " + e.what();
        return false;
    }
}

bool RecordReader::next_unchecked(Record& out) {
    std::streambuf* sb = in_.rdbuf();
    if (!sb) return false;
    using traits = std::char_traits<char>;
    static const int bom[3] = {0xEF, 0xBB, 0xBF};
    LineState st(fields_);
    // The byte-order mark: consumed only when all three bytes match; a
    // partial match is replayed as ordinary bytes.
    std::string replay;
    if (at_start_) {
        at_start_ = false;
        for (int k = 0; k < 3; ++k) {
            int c = sb->sgetc();
            if (traits::eq_int_type(c, traits::eof()) || c != bom[k]) break;
            replay.push_back(traits::to_char_type(sb->sbumpc()));
        }
        if (replay.size() == 3) replay.clear();
    }
    std::size_t r = 0;
    for (;;) {
        int c;
        if (r < replay.size()) {
            c = static_cast<unsigned char>(replay[r++]);
        } else {
            c = sb->sbumpc();
            if (traits::eq_int_type(c, traits::eof())) {
                if (!st.started) return false;
                ++line_;
                bool header = false;
                bool got = st.finish(line_, out, mode_, header_allowed_, header);
                if (got || header) header_allowed_ = false;
                st.reset();
                return got;
            }
        }
        if (c == '\n') {
            ++line_;
            bool header = false;
            bool got = st.finish(line_, out, mode_, header_allowed_, header);
            if (got || header) header_allowed_ = false;
            st.reset();
            if (got) return true;
            continue;
        }
        st.feed(traits::to_char_type(c));
    }
}

bool RecordReader::input_ready() const {
    if (failed()) return false;
    try {
        std::streambuf* sb = in_.rdbuf();
        return sb && sb->in_avail() > 0;
    } catch (const std::exception&) {
        return false;
    }
}

std::vector<Record> read_all_records(std::string_view text, NumberMode mode) {
    std::istringstream in{std::string(text)};
    RecordReader reader(in);
    reader.set_number_mode(mode);
    std::vector<Record> out;
    Record rec;
    while (reader.next(rec)) out.push_back(rec);
    return out;
}

}  // namespace alhazen::formats
