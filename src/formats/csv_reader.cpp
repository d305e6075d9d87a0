// RFC 4180 cell splitter (csv_reader.hpp): one pass over the line, quotes
// recognised at the start of a cell only, "" inside quotes is a quote.
// Degenerate cases: empty line (one empty cell), trailing CR (dropped),
// unterminated quote (false).
#include "formats/csv_reader.hpp"

namespace alhazen::formats {

bool split_csv_line(std::string_view line, std::vector<std::string>& cells) {
    cells.clear();
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::string cell;
    bool quoted = false, in_quotes = false;
    for (std::size_t i = 0; i <= line.size(); ++i) {
        if (i == line.size()) {
            if (in_quotes) return false;
            cells.push_back(std::move(cell));
            break;
        }
        char c = line[i];
        if (in_quotes) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cell.push_back('"'), ++i;
            else if (c == '"') in_quotes = false;
            else cell.push_back(c);
        } else if (c == '"' && cell.empty() && !quoted) {
            in_quotes = quoted = true;
        } else if (c == ',') {
            cells.push_back(std::move(cell));
            cell.clear();
            quoted = false;
        } else {
            cell.push_back(c);
        }
    }
    return true;
}

}  // namespace alhazen::formats
