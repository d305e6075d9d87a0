// The dataset manifest (docs/datasets.md, "Manifest"), both sides in one
// room: writing it for `alhazen generate` (manifest_json) and checking a
// data file against it for `alhazen verify --check-manifest`
// (check_manifest: reading the manifest, recomputing the data file's bytes,
// record count and checksum, and the report).
// Degenerate cases: a manifest that is not a regular file (a directory, a
// device, a FIFO) or is longer than manifest_size_limit, malformed JSON, an
// unknown schema version (only dataset_schema_version is accepted), an
// unknown manifest_version (1 and 2 are read), a checksum algorithm that is
// not its version's ("fnv1a64" in version 1, "xxh3_64" in version 2),
// missing or mistyped fields: each an error naming the field or the reason.  A data file that is a
// directory or a device is an error; a FIFO is read as a stream.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "datasets/generate.hpp"

namespace alhazen::datasets {

/// The manifest version written (docs/datasets.md, "Manifest"): 2 = XXH3-64
/// checksum.  Version 1 (no "manifest_version" field, FNV-1a 64) is read.
inline constexpr int manifest_version = 2;

/// Returns the manifest JSON (one object, pretty-printed, trailing newline)
/// describing a run: manifest version, schema, tool version, format, seed,
/// count, bits, path, shard, families with counts, bytes, checksum (XXH3-64),
/// certified-path counters.
std::string manifest_json(const GenerateOptions& opt, const GenerateSummary& s, const std::string& data_file);

/// The longest manifest read, in bytes.
inline constexpr std::size_t manifest_size_limit = std::size_t{16} << 20;

/// What --check-manifest needs from a manifest.
struct ManifestInfo {
    std::uint64_t version = 1;       ///< "manifest_version" (absent: 1)
    std::uint64_t schema = 0;
    std::string format;              ///< "jsonl" or "csv"
    std::string data_file;           ///< may be empty
    std::uint64_t shard_k = 0;       ///< 1-based shard number
    std::uint64_t shard_n = 0;       ///< number of shards (0: not stated)
    std::uint64_t first_index = 0, end_index = 0;  ///< global record range (when shard_n != 0)
    std::uint64_t bytes = 0, records = 0;
    std::string checksum_algorithm;  ///< "xxh3_64" (version 2) or "fnv1a64" (version 1)
    std::string checksum_value;      ///< 16 lowercase hex digits
};

/// Returns true when `text` is a manifest this version can check (schema
/// dataset_schema_version, manifest_version 1 with checksum algorithm
/// fnv1a64 or 2 with xxh3_64, every needed field present and well typed);
/// otherwise false with `error` naming the field.
bool parse_manifest(std::string_view text, ManifestInfo& out, std::string& error);

/// Returns "" when `path` can be read as an input file: a regular file, or
/// (when `allow_stream`) a FIFO or "-"; otherwise the reason, e.g. "'x' is a
/// directory", "'z' is a character device, not a data file".
std::string input_file_problem(const std::string& path, bool allow_stream);

/// Returns true with the whole of the regular file `path` in `out` when it is
/// at most `limit` bytes; otherwise false with `error` naming the path.
bool read_small_file(const std::string& path, std::size_t limit, std::string& out, std::string& error);

/// A data file's facts as the manifest states them.
struct DataFacts {
    std::uint64_t bytes = 0;
    std::uint64_t records = 0;  ///< non-blank lines, minus the CSV header of shard 1
    std::string checksum;       ///< of `algorithm`, 16 lowercase hex digits
};

/// Returns true with the facts of data file `path` read as `format` of shard
/// `shard_k`, its checksum by `algorithm` ("xxh3_64" or "fnv1a64"), in one
/// pass in bounded memory; false with `error` naming the path.
bool compute_data_facts(const std::string& path, const std::string& format, std::uint64_t shard_k,
                        const std::string& algorithm, DataFacts& out, std::string& error);

/// The verdict of check_manifest.
enum class ManifestVerdict {
    pass,      ///< bytes, records and checksum all match
    mismatch,  ///< the data file differs from its manifest (the report says where)
    unusable   ///< the manifest or the data file could not be read or checked (see error)
};

/// Returns the verdict of checking data file `data` (when empty: the
/// manifest's data_file, taken from the manifest's directory) against the
/// manifest file `manifest`; for pass and mismatch `report` holds the lines
/// "data FILE (shard K/N, records [A, B))", "bytes|records|checksum
/// manifest X  file Y  ok|MISMATCH", "algorithm ..." and "result: PASS" or
/// "result: FAIL (FIELDS differ ...)" naming the fields; for unusable `error` is the whole message, naming
/// the file and the reason.
ManifestVerdict check_manifest(const std::string& manifest, std::string data, std::string& report, std::string& error);

}  // namespace alhazen::datasets
