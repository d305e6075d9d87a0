// Data-file checksums (checksum.hpp; docs/datasets.md, "Checksum").
// XXH3-64 is libxxhash's own code, compiled into this file (XXH_INLINE_ALL:
// its functions become static here, so no symbol clashes with a program
// that links another xxHash); nothing of xxHash appears in a header.
// Degenerate cases: n = 0 is valid (the empty input's hash); a State is
// allocated once per stream, never per update.
#define XXH_INLINE_ALL
#include <xxhash.h>

#include "datasets/checksum.hpp"

#include <cstdio>

namespace alhazen::datasets {

struct Xxh3Stream::State {
    XXH3_state_t s;
};

Xxh3Stream::Xxh3Stream() : state_(std::make_unique<State>()) { reset(); }
Xxh3Stream::~Xxh3Stream() = default;
Xxh3Stream::Xxh3Stream(Xxh3Stream&&) noexcept = default;
Xxh3Stream& Xxh3Stream::operator=(Xxh3Stream&&) noexcept = default;

void Xxh3Stream::reset() noexcept { (void)XXH3_64bits_reset(&state_->s); }

void Xxh3Stream::update(const char* data, std::size_t n) noexcept {
    if (n) (void)XXH3_64bits_update(&state_->s, data, n);
}

std::uint64_t Xxh3Stream::digest() const noexcept { return XXH3_64bits_digest(&state_->s); }

std::uint64_t xxh3_64(const char* data, std::size_t n) noexcept { return XXH3_64bits(data, n); }

std::uint64_t fnv1a_update(std::uint64_t h, const char* data, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
        h ^= static_cast<unsigned char>(data[i]);
        h *= 0x100000001b3ULL;
    }
    return h;
}

std::string hex16(std::uint64_t v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return buf;
}

}  // namespace alhazen::datasets
