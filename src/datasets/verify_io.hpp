// Inputs of `verify` (docs/datasets.md, "verify"): reading a dataset,
// reading an implementation's answers and matching them to records, running
// built-in implementations.  (Running a user's program: verify_run.hpp;
// one whole verify run: verify_session.hpp.)
//
// Lines: every line (dataset or answers) is read with a limit of
// `line_limit` bytes (1 MiB) without ever holding more than the limit in
// memory; a longer line is reported (a dataset error, or an unparsable
// answer), never a crash or an unbounded allocation.
//
// Results format (one line per record; blank lines and '#' lines skipped):
//   text:  [INDEX] STATUS [NX NY NZ]
//          STATUS is reflects | shadowed | invalid | none (no reflection);
//          NX NY NZ are decimal or C99 hex numbers (what strtod reads,
//          read by the one number parser, correctly rounded), required
//          when STATUS is reflects; INDEX is the record's global "index"
//          from the dataset.
//   JSONL: {"index":G,"status":"reflects","n":[x,y,z]} with numbers or
//          number strings; "index" optional (solve's output works as is;
//          its "line" field, when present, must increase).
// Matching (MatchStats counts every answer line as exactly one of matched,
// duplicate, extra or ignored):
//   - the first answer line decides: indexed (it has an INDEX) or positional;
//   - indexed: answers must come in ascending index order, the dataset's
//     order.  An answer whose index equals the previous answer's is a
//     duplicate (contradicting when it differs from it); one whose index is
//     smaller than the previous answer's is out of order, and since its
//     record has been passed, extra; an index that no record has is extra;
//     a record no answer names is missing.  The dataset must then have
//     ascending indices (dataset_order_error() otherwise);
//   - positional: the k-th answer belongs to the k-th record with a
//     certified answer; answers beyond the last record are extra; a "line"
//     field equal to the previous answer's is a duplicate (it takes no
//     position), smaller is out of order (it still takes its position);
//     an unreadable line takes a position;
//   - a readable line of the other form than the first (mixed) is extra;
//     an unreadable line with no index in an indexed stream is extra (and
//     unparsable).
#pragma once

#include <cstdio>
#include <functional>
#include <istream>
#include <string>
#include <vector>

#include "datasets/dataset_record.hpp"
#include "datasets/verify.hpp"

namespace alhazen::datasets {

/// The longest dataset or answer line accepted, in bytes (without the '\n').
inline constexpr std::size_t line_limit = std::size_t{1} << 20;

/// Reads lines from a byte source with a length limit, in bounded memory.
class LineReader {
public:
    /// The byte source: fills up to n bytes; returns the count, 0 at the
    /// end, -1 on a read error.
    using Fill = std::function<long(char* buf, std::size_t n)>;
    enum class Status { line, too_long, end, error };

    LineReader(Fill fill, std::size_t limit = line_limit) : fill_(std::move(fill)), limit_(limit) {}
    /// Returns line with the next line in `line` (without '\n'; a last line
    /// without '\n' counts), guaranteed at most `limit` bytes; too_long when
    /// the line was longer (then `line` holds its first 64 bytes and the rest
    /// was skipped up to the next '\n'); end at the end; error on a read error.
    Status next(std::string& line);
    /// Returns the number of the line last returned (1-based).
    std::uint64_t line_number() const noexcept { return line_no_; }

private:
    Fill fill_;
    std::size_t limit_;
    std::vector<char> buf_ = std::vector<char>(1 << 16);
    std::size_t pos_ = 0, end_ = 0;
    std::uint64_t line_no_ = 0;
    bool done_ = false;
};

/// Returns a LineReader::Fill reading `in` (a read error gives -1).
LineReader::Fill istream_fill(std::istream& in);

/// Streams dataset records (JSONL, or CSV with its header: detected from
/// the first line).
class DatasetReader {
public:
    explicit DatasetReader(std::istream& in) : lines_(istream_fill(in)) {}
    explicit DatasetReader(LineReader::Fill fill) : lines_(std::move(fill)) {}
    /// Reads the next record and its line text; false at the end.  A line
    /// that is not a record (or longer than line_limit, or a read error)
    /// sets `error` (naming the line) and returns true with `ok` false.
    bool next(DatasetRecord& rec, std::string& line, bool& ok, std::string& error);
    /// next() in two steps, so that the parsing can run on other threads:
    /// next_line reads the next record line (blank lines and the CSV
    /// header skipped, trailing blanks stripped) and its line number, with
    /// next()'s return value, `ok` and `error`; parse (const, callable
    /// concurrently) reads a line next_line gave, `error` naming the line.
    bool next_line(std::string& line, std::uint64_t& line_no, bool& ok, std::string& error);
    bool parse(const std::string& line, std::uint64_t line_no, DatasetRecord& rec, std::string& error,
               bool want_enclosure = true) const;
    /// True when the dataset is CSV (known after the first record line).
    bool csv() const noexcept { return csv_; }
    std::uint64_t line_number() const noexcept { return lines_.line_number(); }
    /// Returns the record `line` (as returned by next()) as a JSON object:
    /// the line itself for JSONL, {"column":"cell",...} (non-empty cells)
    /// for CSV.
    std::string record_json(const std::string& line) const;

private:
    LineReader lines_;
    bool started_ = false, csv_ = false;
    std::vector<std::string> header_;
    CsvRecordParser csv_parser_;
};

/// Parses one answer line (text or JSON); sets has_index/index when the
/// line names its record.  Returns false when the line is blank or a comment.
bool parse_answer_line(const std::string& line, Answer& out, bool& has_index, std::uint64_t& index);

/// How the answer lines matched the records (see the file comment).
struct MatchStats {
    std::uint64_t lines = 0;          ///< answer lines read (not blank, not comments)
    std::uint64_t matched = 0;        ///< lines taken as a record's answer
    std::uint64_t duplicates = 0;     ///< a further answer for the previous answer's record
    std::uint64_t contradicting = 0;  ///< duplicates that differ from the answer they repeat
    std::uint64_t extra = 0;          ///< lines that match no record
    std::uint64_t out_of_order = 0;   ///< index (or "line") below the previous answer's
    std::uint64_t mixed = 0;          ///< lines of the other form (indexed/positional) than the first
    std::uint64_t unparsable_unmatched = 0;  ///< unreadable lines that name no record (counted in extra)
    std::uint64_t too_long = 0;       ///< lines longer than line_limit (unparsable)
    std::uint64_t ignored = 0;        ///< answers for dataset records without a certified answer
    bool indexed = false;             ///< the stream's form (valid when lines > 0)
    std::string read_error;           ///< non-empty when reading the answers failed
};

/// Answers read from a results stream, matched to dataset records.
class ResultsReader {
public:
    explicit ResultsReader(std::istream& in) : lines_(istream_fill(in)) {}
    explicit ResultsReader(LineReader::Fill fill) : lines_(std::move(fill)) {}
    /// Returns the answer for the next dataset record (global index `index`;
    /// records are asked for in dataset order); kind missing when absent.
    Answer answer_for(std::uint64_t index);
    /// Consumes, without counting it as matched, an indexed answer for a
    /// dataset record that has no certified answer (positional streams skip
    /// nothing: --run does not send such records).
    void skip_record(std::uint64_t index);
    /// Reads the rest of the stream after the last record (counting extra
    /// answers); returns the final statistics.
    const MatchStats& finish();
    const MatchStats& stats() const noexcept { return st_; }
    /// Non-empty when the dataset's indices were not ascending (indexed
    /// answers cannot be matched then: an input error).
    const std::string& dataset_order_error() const noexcept { return order_error_; }
    /// Number of answer lines that matched no dataset record.
    std::uint64_t unmatched() const noexcept { return st_.extra; }

private:
    bool fetch();                        // reads the next answer line into pending_, classifies it
    void drop_pending();                 // counts pending_ as extra
    void check_record_order(std::uint64_t index);
    bool take(std::uint64_t index, bool positional_too, Answer& out);
    LineReader lines_;
    MatchStats st_;
    bool mode_known_ = false, have_pending_ = false, eof_ = false;
    bool pending_drop_ = false, pending_dup_ = false;  // pending_ is extra / a duplicate
    Answer pending_;
    std::uint64_t pending_index_ = 0;
    bool have_prev_ = false;             // the previous keyed answer (indexed: its index; positional: "line")
    std::uint64_t prev_key_ = 0;
    Answer prev_;
    bool have_record_ = false;
    std::uint64_t last_record_ = 0;
    std::string order_error_;
};

/// The implementations verify can run in process.
enum class Builtin { fast, seed, exact, certified };

/// Parses "fast", "seed", "exact", "certified".
bool parse_builtin(const std::string& name, Builtin& out);

/// Returns the built-in implementation's answer for the record (no text; an
/// exception gives an "unparsable" answer naming the reason).  An ellipsoid
/// record is solved by the ellipsoid solver's path; the seed's method has no
/// answer for one ("unparsable": it solves spheres only).
Answer builtin_answer(Builtin impl, const DatasetRecord& rec);

/// Fills answers[i] with the built-in implementation's answer for records[i],
/// on `threads` threads (0 = all cores).
void builtin_answers(Builtin impl, const std::vector<DatasetRecord>& records, std::vector<Answer>& answers,
                     unsigned threads);

/// Returns the input line a user's program receives for the record:
/// "sx sy sz lx ly lz cx cy cz r" (shortest decimals, or hex floats); for an
/// ellipsoid record "sx sy sz lx ly lz cx cy cz a b c" (the fields of
/// `alhazen solve --ellipsoid`'s 12-field records), a semi-axis that is not a
/// binary64 value written as its exact rational "p/q" in both forms.
std::string program_input_line(const DatasetRecord& rec, bool hex);

/// Formats an answer as a text results line body ("STATUS NX NY NZ").
std::string answer_text(Answer::Kind kind, const std::array<double, 3>& n);

}  // namespace alhazen::datasets
