// The data-file checksums of the dataset manifest (docs/datasets.md,
// "Checksum"): XXH3-64 (manifest version 2) and FNV-1a 64 (manifest
// version 1, read for old datasets).
//
// XXH3-64 is xxHash's XXH3_64bits with seed 0 and the default secret, taken
// from Debian's libxxhash-dev (header-only use, XXH_INLINE_ALL in
// checksum.cpp: no link dependency for the installed library).  Its value
// printed as 16 lowercase hex digits, most significant first, is exactly what
// `xxhsum -H3 FILE` (xxHash 0.8.1) prints after "XXH3 (FILE) = ".  It is a
// fast integrity check against accidental change (truncation, a bad copy, a
// flipped bit), not tamper evidence: anyone can forge a file with a given
// XXH3 (SHA-256 would resist that, at ~10x the CPU cost; a manifest stored
// beside its data file protects nothing against a forger anyway).
// XXH3 streaming states do not combine: the checksum of a concatenation is
// not a function of the parts' checksums, so every writer hashes its bytes
// in output order (docs/datasets.md says what this means for shards).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace alhazen::datasets {

/// Streaming XXH3-64 (seed 0): update() with consecutive pieces of the data
/// in any sizes; digest() the hash of everything so far (may be called
/// again after more updates).
class Xxh3Stream {
public:
    Xxh3Stream();
    ~Xxh3Stream();
    Xxh3Stream(Xxh3Stream&&) noexcept;
    Xxh3Stream& operator=(Xxh3Stream&&) noexcept;
    Xxh3Stream(const Xxh3Stream&) = delete;
    Xxh3Stream& operator=(const Xxh3Stream&) = delete;

    void reset() noexcept;
    void update(const char* data, std::size_t n) noexcept;
    std::uint64_t digest() const noexcept;

private:
    struct State;
    std::unique_ptr<State> state_;
};

/// Returns the XXH3-64 (seed 0) of `n` bytes at `data` in one call.
std::uint64_t xxh3_64(const char* data, std::size_t n) noexcept;

/// FNV-1a 64 (Fowler, Noll, Vo; offset basis 14695981039346656037, prime
/// 1099511628211): returns the hash of `n` more bytes continuing from `h`
/// (start with fnv1a_init).
inline constexpr std::uint64_t fnv1a_init = 0xcbf29ce484222325ULL;
std::uint64_t fnv1a_update(std::uint64_t h, const char* data, std::size_t n) noexcept;

/// Returns `v` as 16 lowercase hex digits, most significant first (the form
/// of the manifest and of xxhsum).
std::string hex16(std::uint64_t v);

}  // namespace alhazen::datasets
