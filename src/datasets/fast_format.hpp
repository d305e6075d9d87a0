// Allocation-free formatting of dataset records (docs/datasets.md,
// "Throughput").  The formats component's writer builds each field as a
// std::string and prints hex floats with snprintf("%a"); at the dataset
// rates that costs several microseconds a record.  This writer produces the
// SAME bytes (tests/datasets/test_records.cpp checks byte equality against
// append_record_jsonl, which uses formats::append_result_fields, and the hex
// form against snprintf("%a") on random bit patterns including subnormals,
// zeros and extremes) by writing into one buffer:
//  - hex floats: glibc's %a form, "[-]0x1.<hex, trailing zeros dropped>p<+|->E",
//    zero "0x0p+0", subnormals "0x0.<13 hex digits, trailing zeros dropped>p-1022";
//  - shortest decimals: std::to_chars (the same call formats uses);
//  - infinities "Infinity" / "-Infinity" and NaN "NaN" in both forms, as
//    formats::hex_double / shortest_decimal write them (docs/cli.md,
//    "Infinities"; before, +inf came out as "0x1p+1024", which looks finite);
//  - strings: only texts that need no JSON escaping are written directly
//    (printable ASCII other than '"' and '\\'); any other text, and records
//    with an algebraic description, go through the formats writer.
#pragma once

#include <string>

#include "datasets/dataset_record.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::datasets {

/// Writes `d` in glibc's "%a" form at `p` (at most 32 chars; an infinity as
/// "Infinity" / "-Infinity", NaN as "NaN"); returns the end.
char* write_hex_double(char* p, double d) noexcept;

/// Writes the shortest round-trip decimal of `d` at `p` (at most 32 chars;
/// an infinity as "Infinity" / "-Infinity", NaN as "NaN"); returns the end.
char* write_shortest_decimal(char* p, double d) noexcept;

/// Returns true when `s` can be put between JSON quotes without escaping.
bool json_plain(std::string_view s) noexcept;

/// Appends exactly the bytes append_record_jsonl(out, key, q, r) appends.
void append_record_jsonl_fast(std::string& out, const RecordKey& key, const DoubleQuery& q, const Result& r);

}  // namespace alhazen::datasets
