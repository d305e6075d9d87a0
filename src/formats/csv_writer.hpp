// The CSV writer of the command-line tool (docs/cli.md, "--format csv"):
// RFC 4180 cells, a row builder, and the columns and cells of solve and
// classify in the documented order (the same exact text as the JSON writer,
// formats/json_writer.hpp).  An absent JSON field is an empty cell.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "alhazen/types.hpp"

namespace alhazen::formats {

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

/// Returns solve's CSV row for record `line` (no line end): the line
/// number, then append_result_cells.
std::string result_csv_row(std::uint64_t line, const Result& r, bool with_enclosure);

/// Returns classify's CSV row for record `line` (no line end): the line
/// number, then append_classification_cells.
std::string classification_csv_row(std::uint64_t line, const Classification& c);

/// Returns an error record's CSV row (no line end): the line number, then
/// append_error_cells(row, message, columns).
std::string error_csv_row(std::uint64_t line, std::string_view message, std::size_t columns);

/// Appends csv_cell(s) to `out`.
void append_csv_cell(std::string& out, std::string_view s);

/// Append forms of the three rows above (the same bytes, no newline; no heap
/// allocation once `out` has grown, as the JSON append forms).
void append_result_csv_row(std::string& out, std::uint64_t line, const Result& r, bool with_enclosure);
/// The cells of append_result_csv_row after its line cell (from status on),
/// for writers that put other columns first (a dataset row); only for a
/// result without an algebraic description (r.has_algebraic false).
void append_result_csv_cells(std::string& out, const Result& r, bool with_enclosure);
void append_classification_csv_row(std::string& out, std::uint64_t line, const Classification& c);
void append_error_csv_row(std::string& out, std::uint64_t line, std::string_view message, std::size_t columns);

}  // namespace alhazen::formats
