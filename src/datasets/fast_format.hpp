// Allocation-free formatting of dataset records (docs/datasets.md,
// "Throughput").  The formats component's writer builds each field as a
// std::string; at the dataset rates that costs microseconds a record.  This writer produces the
// SAME bytes (tests/datasets/test_records.cpp checks byte equality against
// append_record_jsonl, which uses formats::append_result_fields, and the hex
// form against snprintf("%a") on random bit patterns including subnormals,
// zeros and extremes) by writing into one buffer:
//  - hex floats and shortest decimals: core::write_hex_double and
//    core::write_shortest_decimal (core/number_text.hpp), the same module
//    formats::hex_double / shortest_decimal use (infinities "Infinity" /
//    "-Infinity" and NaN "NaN" in both forms, docs/cli.md, "Infinities");
//  - strings: only texts that need no JSON escaping are written directly
//    (printable ASCII other than '"' and '\\'); any other text, and records
//    with an algebraic description, go through the formats writer.
#pragma once

#include <string>

#include "core/number_text.hpp"
#include "datasets/dataset_record.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::datasets {

// The number texts come from the one module, core/number_text.hpp.
using core::write_hex_double;
using core::write_shortest_decimal;

/// Returns true when `s` can be put between JSON quotes without escaping.
bool json_plain(std::string_view s) noexcept;

/// Appends exactly the bytes append_record_jsonl(out, key, q, r) appends.
void append_record_jsonl_fast(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r);

/// Appends exactly the bytes append_record_csv(out, key, q, r) appends: the
/// input cells written here, the result cells by the formats component's
/// buffer writer (formats::append_result_csv_cells, solve's CSV row).
void append_record_csv_fast(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r);

}  // namespace alhazen::datasets
