// Dataset records, schema version 1 (docs/datasets.md, "Record format"):
// writing them (JSON Lines, CSV) and reading them back.
//
// A JSONL record, keys in this order:
//   {"schema":1,"index":G,"family":"pole","family_index":i,
//    "s":[3 hex],"l":[3 hex],["center":[3 hex],"radius":hex,]
//    "s_decimal":[3],"l_decimal":[3],["center_decimal":[3],"radius_decimal":d,]
//    then exactly solve's result fields: "status","flags"[,"n","n_decimal",
//    "enclosure","exact"]}
// G is the record's position in the whole (unsharded) dataset, i its index
// within its family: (seed, family, i) regenerates the inputs.  center and
// radius are absent for the unit sphere at the origin.  Every number is a
// JSON string of exact text (hex floats are exact; the decimals are the
// shortest that read back as the same double).  A record that could not be
// solved has "status":"error" and "message" instead of the result fields.
// CSV: the columns of dataset_csv_columns(), empty cells for absent fields.
// Schema 2 (the ellipsoid families, JSONL only): "schema":2, no "radius", the
// centre omitted when it is the origin, and after "l" (or "center") the
// member "axes": the three semi-axes as exact text (a hex float for a
// binary64 value, else the rational "p/q"), "axes_decimal" after the other
// decimals (shortest decimals; the rational text again for a non-double).
// A reader of schema 1 refuses such a record (its schema number).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "alhazen/types.hpp"
#include "datasets/families.hpp"
#include "formats/csv_writer.hpp"

namespace alhazen::datasets {

/// The dataset schema version written in every record and manifest.
inline constexpr int dataset_schema_version = 1;

/// The schema version of ellipsoid records (and of a dataset holding any).
inline constexpr int ellipsoid_schema_version = 2;

/// Where a record sits in a dataset.
struct RecordKey {
    std::uint64_t index = 0;         ///< global record number in the unsharded dataset
    Family family = Family::generic_near;
    std::uint64_t family_index = 0;  ///< index within the family (make_case's index)
};

/// A dataset record read back.
struct DatasetRecord {
    RecordKey key;
    DoubleQuery query;  ///< for an ellipsoid record: radius = the largest semi-axis's nearest double
    bool ellipsoid = false;  ///< schema 2: the body is the ellipsoid (query.center, axes)
    Point axes{Number(1.0), Number(1.0), Number(1.0)};
    bool error = false;  ///< "status":"error": the generator failed on this record
    /// reflects with the flag `undecided` (docs/ellipsoid.md §6): the status and flags are certified,
    /// N is not (n is NaN); verify checks the status and counts N as not compared
    bool undecided = false;
    std::string message;
    Classification classification;
    std::array<double, 3> n{};  ///< valid when classification.status == reflects
    bool has_enclosure = false;
    std::array<Enclosure, 3> enclosure{};
    bool exact = false;
};

/// Returns true when family `f` belongs to a record or manifest of schema `schema`: the ellipsoid
/// families (wgs84_*, ellipsoid_*) to schema 2, the sphere families to schema 1; otherwise false
/// with `error` naming the fields and the reason.
bool family_matches_schema(Family f, std::uint64_t schema, std::string& error);

/// Appends the JSONL record of `r` (plus '\n') to `out`; with `axes` the
/// schema-2 record of the ellipsoid (q.center, *axes).
void append_record_jsonl(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r,
                         const Point* axes = nullptr);

/// Appends a JSONL error record (plus '\n'): the inputs, "status":"error", "message".
void append_error_record_jsonl(std::string& out, const RecordKey& key, const DoubleQuery& q, std::string_view message,
                               const Point* axes = nullptr);

/// The CSV columns of a dataset, in order (schema, index, family,
/// family_index, s_x..radius, s_decimal_x..radius_decimal, then the result
/// columns of formats::result_csv_columns()).
const std::vector<std::string>& dataset_csv_columns();

/// Appends the CSV header row (plus '\n').
void append_csv_header(std::string& out);

/// Appends the CSV row of `r` (plus '\n').
void append_record_csv(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r);

/// Appends a CSV error row (plus '\n').
void append_error_record_csv(std::string& out, const RecordKey& key, const DoubleQuery& q, std::string_view message);

/// Parses one JSONL dataset record; returns false with the reason in `error`.
/// With `want_enclosure` false the enclosure is checked but not kept
/// (has_enclosure is still set): verify needs no enclosure texts.
/// Allocation-free in steady state for a record without escapes (when the
/// enclosure is not kept).
bool parse_record_jsonl(std::string_view line, DatasetRecord& out, std::string& error, bool want_enclosure = true);

/// Reads CSV dataset rows once the header has been seen.
class CsvRecordParser {
public:
    /// Accepts the header row; false (with the reason) when a needed column is missing.
    bool header(std::string_view line, std::string& error);
    /// Parses one data row.
    bool parse(std::string_view line, DatasetRecord& out, std::string& error) const;

private:
    std::vector<int> col_;  // position of each dataset column, -1 when absent
};

/// Returns true and in `out` the double a number string of a dataset
/// denotes (a C99 hex float or a decimal, correctly rounded by
/// parse_number in NumberMode::binary64, the same value as strtod; exact
/// for the hex floats written here; the sign of a zero kept); false when
/// the whole text is not a finite number of that form.
bool parse_double_text(std::string_view text, double& out);

}  // namespace alhazen::datasets
