// Input records and output writers of the command-line tool (docs/cli.md,
// output format version 1).
//
// Reading: one record per physical line, `sx sy sz lx ly lz [cx cy cz r]`.
// Fields are separated by a run of spaces/tabs that contains at most one
// comma (so "1, 2" and "1 2" and "1,2" are the same; "1,,2" has an empty
// field).  A line whose first non-blank character is '#' and a blank line
// are skipped (but counted for line numbers), and so is a CSV header line
// (`sx,sy,sz,lx,ly,lz[,cx,cy,cz,r]`, spellings in is_header_fields) when it
// comes before the first record; a header after a record is an error
// record.  Numbers are read in the reader's NumberMode (exact by default,
// set_number_mode).  CRLF line ends are accepted
// (CR counts as a blank); a UTF-8 byte-order mark at the very start of the
// input is skipped; a NUL byte makes its line an error record.  Lines may
// have any length: the reader streams character by character and stores at
// most max_number_chars + 1 characters per field and max_fields fields.
// The last line needs no newline.
//
// Writing: a tiny JSON object builder and a CSV row builder, and the
// functions that append the fields of a Result in the documented order, so
// that every command (solve, classify, generate, verify) writes the same
// field names and the same exact text for the same value.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "alhazen/types.hpp"

namespace alhazen::formats {

/// The version of the output contract documented in docs/cli.md.
inline constexpr int output_format_version = 1;

// ---------------------------------------------------------------- reading

/// The most fields a record may have (6 without a sphere, 10 with one).
inline constexpr std::size_t max_fields = 10;

/// One input record: a Query, or an error message naming the line and the
/// reason.
struct Record {
    std::uint64_t line = 0;  ///< physical line number, 1-based
    bool ok = false;
    Query query{};           ///< valid when ok
    std::string error;       ///< when !ok, e.g. "line 7: field 4 'abc': not a number: ..."
};

/// Returns the record of the fields `fields` found on line `line`: a Query
/// when there are 6 or 10 fields and each parses in `mode`
/// (parse_number(text, mode)), or else an error naming the line, the field
/// (1-based and by name) and the reason.
Record record_from_fields(const std::vector<std::string>& fields, std::uint64_t line,
                          NumberMode mode = NumberMode::exact);

/// Returns true when the first `count` entries of `fields` are a CSV header:
/// 6 or 10 names, in order, each matching its input (sx sy sz lx ly lz cx cy
/// cz r) case-insensitively in one of the spellings "sx", "s_x", "s.x"
/// (for r: "r" or "radius"), optionally within double quotes.
bool is_header_fields(const std::vector<std::string>& fields, std::size_t count) noexcept;

/// Streams records from `in`, skipping blank and comment lines; memory use
/// is bounded independently of line length and input size.
class RecordReader {
public:
    explicit RecordReader(std::istream& in) : in_(in) {}

    /// Reads every later number in `mode` (NumberMode::exact until called).
    void set_number_mode(NumberMode mode) noexcept { mode_ = mode; }
    NumberMode number_mode() const noexcept { return mode_; }

    /// Reads the next record into `out` and returns true, or returns false at
    /// the end of the input or on a read error (then failed() is true).
    bool next(Record& out);

    /// True when reading stopped on an error of the stream (not at its end),
    /// e.g. FILE is a directory; read_error() says what happened.
    bool failed() const noexcept { return !read_error_.empty(); }
    const std::string& read_error() const noexcept { return read_error_; }

    /// True when more input is available without blocking (buffered, or in
    /// the pipe/terminal/file); a batch reader stops early when it is false,
    /// so interactive and slow producers get answers as records arrive.
    bool input_ready() const;

    /// Number of physical lines consumed so far.
    std::uint64_t lines_read() const noexcept { return line_; }

private:
    bool next_unchecked(Record& out);
    std::istream& in_;
    std::uint64_t line_ = 0;
    bool at_start_ = true;
    bool header_allowed_ = true;  // no record (and no header) read yet
    NumberMode mode_ = NumberMode::exact;
    std::string read_error_;
    std::vector<std::string> fields_;  // reused field buffers (max_fields)
};

/// Returns every record of `text` (the same rules as RecordReader, numbers
/// read in `mode`); handy for built-in inputs and tests.
std::vector<Record> read_all_records(std::string_view text, NumberMode mode = NumberMode::exact);

// ------------------------------------------------------------- formatting

/// Returns `d` in the C99 "%a" form, e.g. "0x1.6a09e667f3bcdp-1", "0x0p+0",
/// "-0x1p-1074" (glibc's form: subnormals as "0x0.xxxp-1022"); exact.  An
/// infinity is "Infinity" / "-Infinity" (docs/cli.md, "Infinities"), NaN "NaN".
std::string hex_double(double d);

/// Returns the shortest decimal that reads back as `d` (std::to_chars); an
/// infinity is "Infinity" / "-Infinity", NaN "NaN".
std::string shortest_decimal(double d);

/// Returns `s` as a JSON string literal (quotes and escapes; bytes that are
/// not valid UTF-8 are replaced by U+FFFD so the output is always valid JSON).
std::string json_quote(std::string_view s);

/// Returns a JSON array of string literals.
std::string json_string_array(const std::vector<std::string>& values);

/// Builds one JSON object, keys in insertion order (the caller keeps keys
/// unique).  Values are appended already serialised; nothing is reordered.
class JsonObject {
public:
    JsonObject& add_string(std::string_view key, std::string_view value);
    JsonObject& add_uint(std::string_view key, std::uint64_t value);
    JsonObject& add_int(std::string_view key, std::int64_t value);
    JsonObject& add_bool(std::string_view key, bool value);
    JsonObject& add_string_array(std::string_view key, const std::vector<std::string>& values);
    /// Adds a value that is already JSON text (an array, object, number…).
    JsonObject& add_raw(std::string_view key, std::string_view json);
    JsonObject& add_object(std::string_view key, const JsonObject& value);
    /// Returns the object's JSON text, "{...}", without a newline.
    std::string str() const;

private:
    std::string body_;
};

/// Appends "status" and "flags" (array of names in canonical order).
void append_classification_fields(JsonObject& o, const Classification& c);

/// Appends, in this order: "status", "flags", and when the status is
/// reflects: "n" (three hex_double strings), "n_decimal" (three
/// shortest_decimal strings), then when `with_enclosure`: "enclosure"
/// ([[lo,hi],[lo,hi],[lo,hi]] exact strings) and "exact" (bool), then
/// "algebraic" when r.has_algebraic.
void append_result_fields(JsonObject& o, const Result& r, bool with_enclosure);

/// Returns the JSON object of the algebraic description:
/// {"kind","factor":[integers as strings, constant first],"interval":[lo,hi],"x"}.
JsonObject algebraic_json(const AlgebraicDescription& a);

/// Returns the `solve` output line (no newline): {"line":N, result fields}.
std::string result_json(std::uint64_t line, const Result& r, bool with_enclosure);

/// Returns the `classify` output line (no newline): {"line":N,"status","flags"}.
std::string classification_json(std::uint64_t line, const Classification& c);

/// Returns the error record (no newline): {"line":N,"status":"error","message":"..."}.
std::string error_json(std::uint64_t line, std::string_view message);

/// Returns `s` as one CSV cell (RFC 4180: quoted when it holds a comma, a
/// quote, CR or LF; quotes doubled).
std::string csv_cell(std::string_view s);

/// Builds one CSV row.
class CsvRow {
public:
    CsvRow& add(std::string_view cell);
    /// Appends `count` empty cells.
    CsvRow& add_empty(std::size_t count = 1);
    /// Returns the row text without a line end.
    std::string str() const { return body_; }
    std::size_t size() const noexcept { return cells_; }

private:
    std::string body_;
    std::size_t cells_ = 0;
};

/// The CSV columns that append_result_cells() fills, in order:
/// status, flags, n_x, n_y, n_z, n_decimal_x, n_decimal_y, n_decimal_z,
/// enclosure_x_lo, enclosure_x_hi, enclosure_y_lo, enclosure_y_hi,
/// enclosure_z_lo, enclosure_z_hi, exact, algebraic_kind, algebraic_factor,
/// algebraic_lo, algebraic_hi, algebraic_x, message.
const std::vector<std::string>& result_csv_columns();

/// The CSV columns of classify: status, flags, message.
const std::vector<std::string>& classification_csv_columns();

/// Appends exactly result_csv_columns().size() cells for `r`: flags joined
/// with '|', empty cells where a JSON field would be absent; factor
/// coefficients joined with ' '.
void append_result_cells(CsvRow& row, const Result& r, bool with_enclosure);

/// Appends exactly classification_csv_columns().size() cells for `c`.
void append_classification_cells(CsvRow& row, const Classification& c);

/// Appends an error record's cells: "error", empty cells, then `message`
/// in the last column; `columns` is the number of cells to append
/// (result_csv_columns().size() or classification_csv_columns().size()).
void append_error_cells(CsvRow& row, std::string_view message, std::size_t columns);

/// Returns a header row: `leading` columns followed by `columns`.
std::string csv_header(const std::vector<std::string>& leading, const std::vector<std::string>& columns);

}  // namespace alhazen::formats
