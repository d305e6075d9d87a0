// Option parsing and input sources shared by `solve` and `classify`
// (docs/cli.md).  Hand-written: the grammar is small, and a dependency-free
// parser keeps the error messages under our control.
//
// Accepted forms: `--name value`, `--name=value`, flags `--name`, one
// positional FILE ("-" is standard input), and `--` ending the options.
// Anything else is a usage error (exit code 2).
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
#include "formats/records.hpp"

namespace alhazen::cli {


/// What a command accepts beyond the common input options.
struct OptionSpec {
    const char* command;  ///< "solve" or "classify"
    bool solve_options;   ///< --bits, --path, --threads, --algebraic
};

/// The parsed command line.
struct Options {
    bool help = false;
    bool version = false;
    std::string file;             ///< empty: standard input
    bool example = false;         ///< --example: the built-in example
    bool single = false;          ///< --S/--L given: one query from the options
    Query single_query{};
    Format format = Format::jsonl;
    SolveOptions solve{};
    Path path = Path::certified;
    unsigned threads = 0;         ///< 0: all cores
};

/// Parses argv (argv[0] is the command name); returns false and sets
/// `error` to a one-line reason on a usage error.
bool parse_options(int argc, char** argv, const OptionSpec& spec, Options& out, std::string& error);

/// Prints "alhazen CMD: message" and a pointer to --help on stderr; returns exit_usage.
int usage_error(const char* command, const std::string& message);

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

/// The common start of `solve` and `classify`: parses the options, answers
/// --help (with `help`) and --version, and opens the input.  Returns -1 when
/// the command should go on, or else the exit code to return.
int start_command(int argc, char** argv, const OptionSpec& spec, const char* help, Options& opt,
                  RecordSource& source);

/// Writes `text` to standard output; returns false on a write error.
bool write_out(const std::string& text);

}  // namespace alhazen::cli
