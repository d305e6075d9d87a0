// Verification of a floating-point implementation against a certified
// dataset (docs/datasets.md, "verify").
//
// For each dataset record the implementation gives an Answer: a status
// (reflects, shadowed, invalid, or "none" = no reflection without saying
// why) and, when it reflects, three doubles.  Per family the Verifier keeps
//  - a confusion matrix: certified status (rows) x answer (columns:
//    reflects, shadowed, invalid, none, missing, unparsable); an answer is
//    correct when its status equals the certified one, or when it is "none"
//    and the certified status is not reflects;
//  - the ulp error of N when both reflect: the largest, over the three
//    coordinates, of the number of binary64 values between the answer and
//    the correctly rounded coordinate (0 = correctly rounded; -0 and +0 are
//    the same value; a NaN or infinite coordinate counts as an infinite
//    error); exact counts up to 1023 ulps and power-of-two buckets above, so
//    the median and p99 are exact whenever they are below 1024 ulps;
//  - beside it, when both reflect, the normwise error |N_answer - N| / R in
//    units of 2^-53 ("norm ulps"; it does not explode for coordinates near
//    zero as the per-coordinate ulp error does) and the absolute error
//    |N_answer - N| in the input's units, both against the dataset's
//    correctly rounded N (so a correctly rounded answer scores 0); norm ulps
//    computed in long double and rounded to double (a finite answer never
//    gets an infinite error: it is capped at DBL_MAX; a NaN or infinite
//    coordinate gives +inf), the absolute error as a rigorous upper bound
//    rounded up (distance.hpp), with the max_error verdict decided exactly
//    (|a - n| > max_error in rationals); the histogram of norm ulps counts
//    ceil(norm ulps);
//  - the worst cases: the `worst` records with the largest errors, and the
//    first `worst` misclassified ones, kept as reproducible records.
// Verdict (failure_reasons(); PASS when there is none): FAIL when a record
// has no answer (unless allow_missing; even then when no record has one),
// when answers are extra, duplicated,
// out of order, mixed or unparsable (set_match), when the caller reports a
// failure (set_program: the --run program's exit status, signal, timeout),
// when no record was checked, when more than max_misclassified answers are
// misclassified, or when an error exceeds max_ulps, max_norm_ulps or
// max_error.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/number_text.hpp"
#include "datasets/dataset_record.hpp"

namespace alhazen::datasets {

/// One implementation answer.
struct Answer {
    enum class Kind : std::uint8_t { reflects, shadowed, invalid, none, missing, unparsable };
    Kind kind = Kind::missing;
    std::array<double, 3> n{};
    std::string text;         ///< the answer as given (for the report); empty for a built-in's
    std::uint64_t line = 0;   ///< its line number in the results stream (0: not from a stream)
    bool has_seq = false;     ///< a JSONL "line" field (alhazen solve's) was given:
    std::uint64_t seq = 0;    ///< its value
};

struct MatchStats;  // verify_io.hpp

/// Returns the answer column name ("reflects", ..., "missing", "unparsable").
const char* to_string(Answer::Kind k) noexcept;

/// The binary64 distance between a and b (number of representable values
/// from one to the other; 0 when equal, -0 == +0; UINT64_MAX when either is
/// not finite): the one ordering module's (core/number_text.hpp).
using core::ulp_distance;

/// Returns the normwise error |a - n| / radius in units of 2^-53, guaranteed
/// finite for finite a (capped at DBL_MAX) and +inf when a coordinate of a
/// is NaN or infinite; `abs_error` gets |a - n| (same rules).
double norm_ulps(const std::array<double, 3>& a, const std::array<double, 3>& n, double radius, double& abs_error) noexcept;

/// Verification thresholds and report size.
struct VerifyOptions {
    std::uint64_t max_ulps = std::numeric_limits<std::uint64_t>::max();            ///< no limit by default
    double max_norm_ulps = std::numeric_limits<double>::infinity();                ///< no limit by default
    double max_error = std::numeric_limits<double>::infinity();                    ///< no limit by default
    bool max_error_in_metres = false;  ///< the threshold was given as --max-error-m (names it so in reasons)
    std::uint64_t max_misclassified = std::numeric_limits<std::uint64_t>::max();   ///< no limit by default
    bool allow_missing = false;  ///< missing answers are no reason for FAIL
    std::size_t worst = 10;
};

/// What the caller knows beyond the answers (the --run program's ending).
struct ExternalStatus {
    std::string text;                   ///< one summary line, e.g. "program: exited with status 0"
    std::string json;                   ///< a JSON object for the report's "program" member (or empty)
    std::vector<std::string> failures;  ///< reasons for FAIL
};

/// Exact-below-1024 histogram of ulp errors.
struct UlpHistogram {
    static constexpr std::size_t exact_limit = 1024;
    std::array<std::uint64_t, exact_limit> exact{};  ///< counts of errors 0..1023
    std::array<std::uint64_t, 64> log2{};            ///< log2[k]: errors in [2^k, 2^(k+1)), k >= 10
    std::uint64_t infinite = 0;                      ///< non-finite answers
    std::uint64_t count = 0;
    std::uint64_t max = 0;                           ///< UINT64_MAX when infinite
    void add(std::uint64_t ulps) noexcept;
    /// Returns the q-quantile (0 < q <= 1; nearest rank); sets `exact` false
    /// when the value is only known to lie in a power-of-two bucket (the
    /// bucket's lower end is returned).
    std::uint64_t quantile(double q, bool& exact) const noexcept;
};

/// A kept case for the report.
struct WorstCase {
    std::uint64_t ulps = 0;
    double norm_ulps = 0, error = 0;
    std::string record;       ///< the dataset record as a JSON object (reproducible: inputs, family, index)
    std::string answer;       ///< the answer's text (truncated to 200 bytes)
    std::string answer_json;  ///< the answer as a JSON object
    std::string certified_status, answer_status;
};

/// Per-family results.
struct FamilyReport {
    Family family = Family::generic_near;
    std::uint64_t records = 0;
    std::array<std::array<std::uint64_t, 6>, 3> confusion{};  ///< [certified status][answer kind]
    std::uint64_t misclassified = 0, missing = 0, unparsable = 0, over_ulps = 0, over_norm_ulps = 0, over_error = 0;
    std::uint64_t n_not_compared = 0;  ///< records whose certified N is undecided: status checked, N not compared
    UlpHistogram ulps;
    UlpHistogram norm;         ///< ceil(norm ulps)
    double max_norm_ulps = 0;  ///< exact maximum (not rounded up)
    double max_error = 0;      ///< largest upper bound of |N_answer - N| (distance.hpp), input units
    std::vector<WorstCase> worst;          ///< largest errors, descending
    std::vector<WorstCase> misclassified_cases;
};

/// Accumulates verification results; add() in any order, report at the end.
class Verifier {
public:
    explicit Verifier(VerifyOptions opt) : opt_(opt) {}

    /// Adds one record with the implementation's answer; `record_json` is
    /// the record as a JSON object (DatasetReader::record_json) for the report.
    /// An answer whose text is empty (a built-in's) gets answer_text() in the report.
    void add(const DatasetRecord& rec, std::string_view record_json, const Answer& answer);
    /// Counts a dataset record that holds no certified answer ("status":"error").
    void add_dataset_error() noexcept { ++dataset_errors_; }
    /// Sets how the answer lines matched the records (answers from a stream).
    void set_match(const MatchStats& m);
    /// Sets what the caller knows beyond the answers (the --run program).
    void set_program(ExternalStatus s) { program_ = std::move(s); }

    /// Returns every reason for FAIL, in a fixed order (empty: PASS).
    std::vector<std::string> failure_reasons() const;
    /// Returns true when there is no reason for FAIL.
    bool passed() const { return failure_reasons().empty(); }
    /// Returns the summary: counts (records, answered, missing, extra, ...),
    /// the program line, "result: PASS|FAIL" and one "reason:" line per reason.
    std::string summary_text() const;
    const std::vector<FamilyReport>& families() const noexcept { return fams_; }
    std::uint64_t dataset_errors() const noexcept { return dataset_errors_; }
    /// Records whose certified N is undecided (DatasetRecord::undecided): their status was
    /// checked, their N could not be compared.
    std::uint64_t n_not_compared() const noexcept { return n_not_compared_; }
    const VerifyOptions& options() const noexcept { return opt_; }

    /// Returns the human-readable report (tables per family, worst cases),
    /// ending with summary_text().
    std::string text_report(const std::string& implementation) const;
    /// Returns the machine-readable report (one JSON object, newline-terminated).
    std::string json_report(const std::string& implementation) const;

private:
    FamilyReport& family(Family f);
    VerifyOptions opt_;
    std::vector<FamilyReport> fams_;
    std::uint64_t dataset_errors_ = 0;
    std::uint64_t n_not_compared_ = 0;
    bool have_match_ = false;
    std::uint64_t m_lines_ = 0, m_extra_ = 0, m_dup_ = 0, m_contra_ = 0, m_order_ = 0, m_mixed_ = 0, m_unparsable_ = 0,
                  m_too_long_ = 0, m_ignored_ = 0;
    std::string m_read_error_;
    ExternalStatus program_;
};

}  // namespace alhazen::datasets
