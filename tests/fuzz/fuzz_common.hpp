// Helpers shared by the fuzz targets (docs/hardening.md, "Fuzzing"): an
// oracle failure prints the target and the failed condition and aborts (so
// libFuzzer writes the reproducer), and a byte source that hands a buffer
// out in chunks whose sizes come from the fuzzer input (so chunk boundaries
// anywhere in a line are exercised).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace alhazen_fuzz {

[[noreturn]] inline void fail(const char* target, const char* what, const std::string& detail = "") {
    std::fprintf(stderr, "%s oracle failed: %s %s\n", target, what, detail.c_str());
    std::abort();
}

/// A LineReader::Fill-compatible source over `text`: call k returns at most
/// sizes[k % sizes.size()] bytes (0 entries count as 1); sizes empty = all at once.
struct ChunkedSource {
    std::string_view text;
    std::vector<std::size_t> sizes;
    std::size_t pos = 0, call = 0;
    long operator()(char* buf, std::size_t n) {
        if (pos >= text.size()) return 0;
        std::size_t want = n;
        if (!sizes.empty()) want = std::min(n, std::max<std::size_t>(1, sizes[call++ % sizes.size()]));
        want = std::min(want, text.size() - pos);
        std::memcpy(buf, text.data() + pos, want);
        pos += want;
        return static_cast<long>(want);
    }
};

/// Splits fuzzer data: the first byte chooses up to 8 chunk sizes (from the
/// next bytes); the rest is the text.
inline void split_input(const std::uint8_t* data, std::size_t size, std::vector<std::size_t>& sizes, std::string_view& text) {
    sizes.clear();
    std::size_t i = 0;
    if (size > 0) {
        std::size_t k = data[0] % 9;
        i = 1;
        for (std::size_t j = 0; j < k && i < size; ++j, ++i) sizes.push_back(static_cast<std::size_t>(data[i]) + 1);
    }
    text = std::string_view(reinterpret_cast<const char*>(data) + i, size - i);
}

}  // namespace alhazen_fuzz
