// The CSV reader's cell splitter (RFC 4180, one physical line): the only CSV
// splitter of the project, used by the dataset reader and verify's answer
// reader (src/datasets/).  Degenerate cases: an empty line is one empty
// cell; a final CR is dropped; a quote opens a quoted cell only at the start
// of a cell ("a"b" is the cell a"b"? no: the text after the closing quote is
// appended: "a"b -> ab); an unterminated quote is a failure.  The record
// reader of solve/classify (record_reader.hpp) is not CSV: it splits
// numbers on blanks and single commas, streaming.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace alhazen::formats {

/// Returns true and the cells of the CSV line `line` in `cells` (quoted
/// cells unquoted, "" inside quotes read as "), or false when a quote is not
/// closed; guaranteed to leave at least one cell when it returns true.
bool split_csv_line(std::string_view line, std::vector<std::string>& cells);

}  // namespace alhazen::formats
