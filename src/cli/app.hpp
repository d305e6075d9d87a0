// The one option framework of the command-line tool (docs/cli.md,
// "Options common to every command"), built on CLI11 (Debian libcli11-dev,
// header-only).  CLI11 splits the command line (`--name value`,
// `--name=value`, `-x value`, `--` ends the options, `-` is a positional
// value, a value may start with '-' when it is a number such as `-2,1,0`);
// this layer owns everything a user sees: how each value is read, the
// messages, the help text and the exit codes, so that every command behaves
// the same.
//
// How a command uses it (see cmd_solve.cpp for a complete example):
//
//     int run(int argc, char** argv) {            // argv[0] is the command name
//         App app("bench", "Usage: alhazen bench [OPTIONS]\n\nMeasures ...\n");
//         std::uint64_t count = 4000;
//         unsigned threads = 0;
//         app.number("--count", "N", count, 1, 1000000, "queries per family (default 4000)");
//         app.add_threads(threads);                 // --threads N, 0 = all cores
//         app.check([&] { return count < 5 ? std::string("--count ...") : std::string(); });
//         if (int rc = app.parse(argc, argv); rc >= 0) return rc;   // help, version or usage error
//         ... run; report runtime errors with app.fail(...) (exit 1) ...
//     }
//
// The rules, the same for every command:
//   - `-h`/`--help` anywhere before `--` prints the help (the command's text,
//     then the generated option list, then the epilogue) on standard output,
//     exit 0; `--version` prints "alhazen VERSION (NOTE)", exit 0.  Both win
//     over any other option or error.
//   - A usage error prints ONE line "alhazen CMD: <reason> (see 'alhazen CMD
//     --help')" on standard error and gives exit 2 (exit_usage): an unknown
//     option, an unexpected argument, a missing value, a value given to a
//     flag, a single-valued option given more than once, a value that does
//     not convert, a failed check().  The first error found is reported:
//     unknown options/arguments, then repeated options, then conversions in
//     declaration order, then the checks in the order they were added.
//   - Integers (number()) are unsigned decimal: digits only, leading zeros do
//     NOT mean octal (`010` is 10), an exponent is allowed when the value is
//     an exact integer (`1e3` is 1000, `2.5e3` is 2500, `1.5` is an error),
//     `0x`/`0X` hexadecimal only where the option says so (Radix::hex_too).
//     A sign, a negative value (never wrapped), a blank, a value outside
//     [lo, hi] are errors: "NAME must be an integer from LO to HI, got 'X'".
//   - Flags take no value (`--flag=yes` is an error); a repeated flag is the
//     same as one.
// Degenerate cases: an option the command did not declare is unknown (so
// `classify --bits 1` is an error); an empty value (`--output=`) is a
// missing value; positional arguments are filled in declaration order, any
// beyond them are an error.  Values convert in declaration order, so a
// converter may read the target of an option declared BEFORE it (solve
// declares --numbers before --S, whose numbers are read in that mode).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace alhazen::formats {
class OutputFile;
}

namespace alhazen::cli {

/// Exit codes (docs/cli.md, "Exit codes").
inline constexpr int exit_ok = 0;
inline constexpr int exit_record_errors = 1;  ///< some record failed, or a write/runtime error
inline constexpr int exit_failure = 1;
inline constexpr int exit_usage = 2;

/// Output formats of --format.
enum class Format { jsonl, csv };

/// Whether number() also accepts 0x hexadecimal.
enum class Radix { decimal, hex_too };

class App {
public:
    /// `command` is the word after `alhazen` ("solve"); `text` is the head of
    /// the help (Usage lines and description, ending with a blank line or
    /// not), printed before the generated "Options:" list.
    App(std::string command, std::string text);
    ~App();
    App(const App&) = delete;
    App& operator=(const App&) = delete;

    // --- Declaring options ----------------------------------------------------
    // `names`: "--bits" or "-o,--output" (CLI11 syntax); `value_name` ("P")
    // is shown in the help; `help` may hold '\n' for more lines.  The target
    // keeps its initial value (the default) unless the option is given.

    /// A flag without a value.
    void flag(const std::string& names, bool& target, const std::string& help);

    /// A free text value (non-empty).
    void text(const std::string& names, const std::string& value_name, std::string& target, const std::string& help);

    /// An unsigned integer in [lo, hi], read by the rules above; T is any
    /// integer type that holds hi.
    template <class T>
    void number(const std::string& names, const std::string& value_name, T& target, std::uint64_t lo, std::uint64_t hi,
                const std::string& help, Radix radix = Radix::decimal) {
        const std::string name = display_name(names);
        custom(names, value_name, help, [&target, name, lo, hi, radix](const std::string& v) {
            std::uint64_t x = 0;
            std::string e = parse_unsigned(name, v, lo, hi, radix, x);
            if (e.empty()) target = static_cast<T>(x);
            return e;
        });
    }

    /// One of a fixed set of words, each mapped to a value of E.
    template <class E>
    void choice(const std::string& names, const std::string& value_name, E& target,
                std::vector<std::pair<std::string, E>> choices, const std::string& help) {
        const std::string name = display_name(names);
        custom(names, value_name, help, [&target, name, choices](const std::string& v) {
            for (const auto& c : choices)
                if (c.first == v) {
                    target = c.second;
                    return std::string();
                }
            std::vector<std::string> words;
            for (const auto& c : choices) words.push_back(c.first);
            return name + " must be " + one_of(words) + ", got '" + v + "'";
        });
    }

    /// A value read by `convert`, which stores it and returns "" or else the
    /// whole reason ("--S component 2 'abc': not a number").
    void custom(const std::string& names, const std::string& value_name, const std::string& help,
                std::function<std::string(const std::string&)> convert);

    /// A positional argument (filled in declaration order; optional).
    void positional(const std::string& name, std::string& target, const std::string& help);

    /// A check run after every option converted: returns "" or the reason of
    /// a usage error (options that need or exclude each other).
    void check(std::function<std::string()> fn);

    // --- Common options (docs/cli.md): the same name, syntax and meaning on
    // every command that has them. ------------------------------------------

    /// --threads N: worker threads, 0 = all cores; any value up to 2^32-1 is
    /// accepted and capped by the pool (max_threads in core/parallel.hpp and
    /// the amount of work).  The default is the target's value (0 everywhere).
    void add_threads(unsigned& target);

    /// -o/--output FILE: where the command writes ("-" = standard output, the
    /// default unless the target says otherwise); written through
    /// formats::OutputFile (open_output/finish_output below).
    void add_output(std::string& target, const std::string& what = "the output");

    /// --numbers exact|double: how input numbers are read (exact rationals,
    /// or each rounded to the nearest binary64 first).  Mode is NumberMode
    /// (include/alhazen/types.hpp; any enum with `exact` and `binary64`).
    template <class Mode>
    void add_numbers(Mode& target) {
        choice("--numbers", "M", target, {{"exact", Mode::exact}, {"double", Mode::binary64}},
               "exact (default): numbers are the exact rationals written; double: each\n"
               "number is first rounded to the nearest binary64 (as strtod), e.g. to check\n"
               "a program that computed in doubles (docs/numeric.md)");
    }

    /// --format jsonl|csv (F is any enum with `jsonl` and `csv`).
    template <class F>
    void add_format(F& target) {
        choice("--format", "F", target, {{"jsonl", F::jsonl}, {"csv", F::csv}}, "jsonl (default) or csv");
    }

    /// Replaces the text after "alhazen VERSION" of --version (default:
    /// "output format version 1").
    void set_version_note(std::string note);

    /// Adds text printed after the option list in --help.
    void set_epilog(std::string text);

    // --- Running ----------------------------------------------------------------

    /// Parses argv (argv[0] is the command name).  Returns -1 when the command
    /// should run (every target set); otherwise the exit code to return, the
    /// help/version/usage error already printed: 0 help or version, 2 usage
    /// error, 1 when printing the help or version failed (write error).
    int parse(int argc, char** argv);

    /// Returns true when the option (any of its names, e.g. "--S") was given.
    bool given(const std::string& name) const;

    /// Prints "alhazen CMD: reason (see 'alhazen CMD --help')" on stderr;
    /// returns exit_usage.
    int usage_error(const std::string& reason) const;

    /// Prints "alhazen CMD: reason" on stderr; returns `code`.
    int fail(const std::string& reason, int code = exit_failure) const;

    /// Opens `out` on `path` ("-" = standard output); on failure prints
    /// "alhazen CMD: <reason naming the path>" and returns false.
    bool open_output(formats::OutputFile& out, const std::string& path) const;

    /// Commits `out`; returns true when every byte reached the target,
    /// otherwise prints the error (naming the path) and returns false.
    bool finish_output(formats::OutputFile& out) const;

    /// Returns the full --help text.
    std::string help() const;

    /// Returns the command name.
    const std::string& command() const { return command_; }

    // --- Helpers (also used by the templates above) ------------------------------

    /// Returns "" and sets `out` when `text` is an unsigned integer in [lo, hi]
    /// by the rules above; otherwise the reason "NAME must be an integer from
    /// LO to HI, got 'TEXT'".
    static std::string parse_unsigned(const std::string& name, const std::string& text, std::uint64_t lo,
                                      std::uint64_t hi, Radix radix, std::uint64_t& out);

    /// Returns "a", "a or b", "a, b or c".
    static std::string one_of(const std::vector<std::string>& words);

    /// Returns the long name of "-o,--output" ("--output").
    static std::string display_name(const std::string& names);

private:
    struct Entry;
    std::string command_, text_, epilog_, version_note_;
    std::unique_ptr<CLI::App> cli_;
    std::vector<std::unique_ptr<Entry>> entries_;
    std::vector<std::function<std::string()>> checks_;
};

/// Returns true when `text` was written completely to standard output
/// (fwrite, then fflush); false on a write error.
bool write_stdout(const std::string& text);

/// A command's output (--output FILE, "-" = standard output) written through
/// formats::OutputFile, with every error reported in the command's style.
/// write() flushes when the target is read as it comes (standard output, a
/// FIFO, a device) so that answers stream; an atomic regular file is only
/// published by finish().
class Output {
public:
    explicit Output(const App& app);
    ~Output();
    Output(const Output&) = delete;
    Output& operator=(const Output&) = delete;

    /// Returns true when `path` is open; otherwise prints "alhazen CMD:
    /// <reason naming the path>" and returns false.
    bool open(const std::string& path);

    /// Returns true when `text` was handed on (and flushed for a stream);
    /// false from the first write error on (reported by finish()).
    bool write(const std::string& text);

    /// Returns true when every byte reached the target (for a regular file:
    /// fsynced and renamed over it); otherwise prints "alhazen CMD: write
    /// error on <name>: <strerror>" and returns false (the temporary removed).
    bool finish();

    /// Drops the output (a regular file's target is left as it was).
    void abort() noexcept;

    /// Returns the underlying file (for writers that take a FILE*).
    formats::OutputFile& file() { return *file_; }

private:
    const App& app_;
    std::unique_ptr<formats::OutputFile> file_;
    int errno_ = 0;  // first flush error of a stream
};

}  // namespace alhazen::cli
