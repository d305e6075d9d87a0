// The record input shared by `solve` and `classify` (docs/cli.md,
// "Options"): the options that select the input (FILE, --S/--L/--center/
// --radius, --example), --format and --output, declared on the command's
// App (src/cli/app.hpp), and the source that yields the records in bounded
// batches.
// Degenerate cases (usage errors, exit 2): --S without --L (and vice versa),
// --center/--radius without --S/--L, more than one input (FILE, --example,
// --S/--L), a point that is not exactly three comma-separated numbers, a
// single-query option given twice.
#pragma once

#include <cstdint>
#include <fstream>
#include <istream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "cli/app.hpp"
#include "formats/record_reader.hpp"

namespace alhazen::cli {

/// The parsed command line of solve/classify.
struct Options {
    std::string file;             ///< empty or "-": standard input
    bool example = false;         ///< --example: the built-in example
    bool single = false;          ///< --S/--L given: one query from the options
    Query single_query{};
    Format format = Format::jsonl;
    std::string output = "-";     ///< --output FILE ("-" = standard output)
    SolveOptions solve{};
    Path path = Path::certified;
    unsigned threads = 0;         ///< 0: all cores
    NumberMode numbers = NumberMode::exact;  ///< --numbers exact|double
};

/// Declares FILE, --S, --L, --center, --radius, --example, --numbers,
/// --format and --output on `app`, stored in `opt`, with the checks listed above.
void add_record_options(App& app, Options& opt);

/// The built-in example input of `--example` (records with comments).
const char* example_input();

/// Yields the records of the selected input (file, stdin, example, or the
/// single query of the options, which has line number 0).
class RecordSource {
public:
    /// Opens the input; returns false and sets `error` when the file cannot be opened.
    bool open(const Options& opt, std::string& error);

    /// Appends up to `max_records` records (or until about `max_bytes` of
    /// exact text) to `out`; returns false when the input is exhausted and
    /// nothing was appended.
    bool next_batch(std::vector<formats::Record>& out, std::size_t max_records, std::size_t max_bytes);

    /// Non-empty when reading stopped on a read error (exit code 2).
    std::string read_error() const { return reader_ ? reader_->read_error() : std::string(); }

private:
    std::ifstream file_;
    std::istringstream text_;
    std::unique_ptr<formats::RecordReader> reader_;
    bool single_ = false;
    bool single_done_ = false;
    Query single_query_{};
};

/// Returns an approximate count of the bytes of exact text a query holds
/// (used to bound the memory of a batch).
std::size_t query_bytes(const Query& q);

/// The common start of `solve` and `classify` after their options are
/// declared: parses (help, version and usage errors answered by `app`),
/// opens the input and `out`.  Returns -1 when the command should go on,
/// or else the exit code to return.
int start_command(App& app, int argc, char** argv, Options& opt, RecordSource& source, Output& out);

/// The common end of `solve` and `classify`: returns the exit code.  A
/// write error ended the run at once (`write_ok` false; commit() reports
/// it, naming the output); after a read error a regular --output file is
/// not published (it would look complete) and the exit is 2; otherwise 1
/// when `any_error` (some record was an error record), else 0.
int finish_command(const App& app, RecordSource& source, Output& out, bool write_ok, bool any_error);


}  // namespace alhazen::cli
