// Certified dataset generation (docs/datasets.md, "generate").
//
// Record numbering: with F chosen families and `count` records per family,
// the dataset has T = F * count records; record G (0 <= G < T) is record
// i = G mod count of family number G / count (families in canonical order),
// i.e. make_case(family, seed, i).  Shard K of N holds the records
// [floor((K-1) T / N), floor(K T / N)), and in CSV only shard 1 carries the
// header row, so the N shards concatenate byte for byte to the unsharded
// output.  Memory is bounded: records are produced in batches of
// `batch_records`, solved and formatted by worker threads into per-chunk
// buffers, and written in order while the next batch is computed.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "datasets/families.hpp"

namespace alhazen::datasets {

enum class DataFormat { jsonl, csv };

/// Returns "jsonl" or "csv".
const char* to_string(DataFormat f) noexcept;

/// What to generate.
struct GenerateOptions {
    std::uint64_t seed = 1;
    std::uint64_t count = 1000;     ///< records per family
    std::vector<Family> families;   ///< canonical order; empty means all
    DataFormat format = DataFormat::jsonl;
    std::uint64_t shard_k = 1;      ///< 1-based shard number
    std::uint64_t shard_n = 1;      ///< number of shards
    SolveOptions solve{};           ///< bits; enclosures are always written
    Path path = Path::certified;    ///< certified (default) or exact
    unsigned threads = 0;           ///< 0: all cores
    std::size_t batch_records = 8192;
};

/// Counts per family in the generated part.
struct FamilyCounts {
    Family family = Family::generic_near;
    std::uint64_t first_index = 0;  ///< global index of the family's first record in this part
    std::uint64_t records = 0;
    std::uint64_t reflects = 0, shadowed = 0, invalid = 0, errors = 0;
};

/// What a generation run produced.
struct GenerateSummary {
    std::uint64_t total_records = 0;  ///< T, of the whole dataset
    std::uint64_t first = 0, end = 0; ///< this shard's global range [first, end)
    std::uint64_t bytes = 0;          ///< bytes written
    std::uint64_t checksum = 0;       ///< XXH3-64 of the bytes written (checksum.hpp; `xxhsum -H3`)
    std::vector<FamilyCounts> families;
    CertifiedStats stats;
    std::uint64_t errors = 0;
    double seconds = 0;
    double solve_seconds = 0, format_seconds = 0;  ///< CPU seconds of the workers (case generation counts as solving)
    bool write_failed = false;
};

/// Returns the global record range [first, end) of shard k of n for T records.
void shard_range(std::uint64_t total, std::uint64_t k, std::uint64_t n, std::uint64_t& first, std::uint64_t& end);

/// Progress callback: records done so far and the part's record count.
using ProgressFn = std::function<void(std::uint64_t done, std::uint64_t total)>;

/// Generates the records of shard opt.shard_k/opt.shard_n and writes them to
/// `out` in order, returning counts and the XXH3-64 checksum of exactly
/// the bytes written (hashed as they are written, never re-read); every record carries the certified answer (the answer
/// of opt.path).  Throws std::invalid_argument on inconsistent options.
GenerateSummary generate(const GenerateOptions& opt, std::FILE* out, const ProgressFn& progress = {});

}  // namespace alhazen::datasets
