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
#include <vector>

#include "datasets/checksum.hpp"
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

/// One shard of a whole-dataset manifest (its "shards" items, written by
/// combine_shard_manifests): the shard's records [first_index, end_index)
/// are the bytes [offset, offset + bytes) of the whole data file.
struct ShardEntry {
    std::uint64_t k = 0, n = 0;
    std::uint64_t first_index = 0, end_index = 0;
    std::uint64_t offset = 0, bytes = 0, records = 0;
    std::string data_file;       ///< the shard's own file name (informative)
    std::string checksum_value;  ///< XXH3-64 of the shard's bytes, 16 lowercase hex digits
};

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
    std::vector<ShardEntry> shards;  ///< a whole-dataset manifest's shards (empty: none listed)
};

/// Returns true when `text` is a manifest this version can check (schema
/// dataset_schema_version, manifest_version 1 with checksum algorithm
/// fnv1a64 or 2 with xxh3_64, every needed field present and well typed);
/// otherwise false with `error` naming the field.  An optional "shards"
/// array (version 2 only) must chain: items k = 1..n in order with the same
/// n, record ranges from first_index to end_index without gap or overlap,
/// byte ranges from offset 0 each starting where the previous ended, their
/// bytes and records summing to the manifest's.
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
    /// With ranges: the facts of each byte range [offset, offset + bytes) of
    /// the file read as its shard's file (XXH3-64; records minus the CSV
    /// header for k = 1); a range the file does not reach has what it got.
    std::vector<DataFacts> ranges;
};

/// Returns true with the facts of data file `path` read as `format` of shard
/// `shard_k`, its checksum by `algorithm` ("xxh3_64" or "fnv1a64"), and
/// those of every range of `ranges` (when not null), every byte also fed to
/// `also` (when not null: one hash of several files in turn), in one pass in
/// bounded memory; false with `error` naming the path.
bool compute_data_facts(const std::string& path, const std::string& format, std::uint64_t shard_k,
                        const std::string& algorithm, DataFacts& out, std::string& error,
                        const std::vector<ShardEntry>* ranges = nullptr, Xxh3Stream* also = nullptr);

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
/// the file and the reason.  A manifest with "shards" also gets one line
/// per shard ("shard K/N bytes [A, B) records [a, b) checksum ... ok|MISMATCH")
/// and a FAIL names every shard whose range differs.
ManifestVerdict check_manifest(const std::string& manifest, std::string data, std::string& report, std::string& error);

/// The outcome of combine_shard_manifests.
enum class CombineVerdict {
    written,   ///< every shard's bytes match its manifest; `manifest_out` holds the whole manifest
    mismatch,  ///< some shard's bytes differ from its manifest (the report names it)
    unusable   ///< a manifest or data file could not be read, or the manifests do not chain (see error)
};

/// Returns the verdict of combining the shard manifests `manifests` (files,
/// any order) into one whole-dataset manifest (docs/datasets.md, "Shards"):
/// they must be version 2 manifests of one run split in n shards (same
/// schema, tool version, output format version, format, seed, count per
/// family, bits, path, total records, families and n), every k = 1..n
/// exactly once, record ranges chaining from 0 to the total.  The data are
/// read once: `whole` (the concatenation, cut at the shards' byte counts)
/// or, when `whole` is empty, each shard's data file next to its manifest in
/// shard order; every shard's bytes, records and XXH3 must match its
/// manifest.  On `written`, `manifest_out` is the unsharded run's manifest
/// (shard 1/1; counts summed; checksum = the XXH3-64 of the concatenation,
/// what `xxhsum -H3 WHOLE` prints; data_file `data_file`) with a "shards"
/// array listing each shard's k, n, record range, data file, byte offset,
/// bytes, records and XXH3.  `report` has one line per shard and one for the
/// whole; `error` (unusable) names the manifest or file and the reason.
CombineVerdict combine_shard_manifests(const std::vector<std::string>& manifests, const std::string& whole,
                                       const std::string& data_file, std::string& manifest_out, std::string& report,
                                       std::string& error);

}  // namespace alhazen::datasets
