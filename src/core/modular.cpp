// alhazen core — modular rational-root tests (see modular.hpp for the argument).
#include "core/modular.hpp"

namespace alhazen::core {

std::uint64_t powmod(std::uint64_t b, std::uint64_t e, std::uint64_t m) noexcept {
    std::uint64_t r = 1 % m;
    b %= m;
    while (e) {
        if (e & 1) r = (r * b) % m;
        b = (b * b) % m;
        e >>= 1;
    }
    return r;
}

bool no_root_mod(const std::uint64_t* c, std::size_t n, std::uint64_t p) noexcept {
    if (n == 0 || c[n - 1] == 0) return false;
    for (std::uint64_t y = 0; y < p; ++y) {
        std::uint64_t acc = c[n - 1];
        for (std::size_t k = n - 1; k-- > 0;) acc = (acc * y + c[k]) % p;
        if (acc == 0) return false;
    }
    return true;
}

bool no_rational_root_mod(const ZPoly& f) {
    constexpr std::size_t max_coefficients = 8;
    if (f.empty() || f.size() > max_coefficients) return false;
    for (unsigned p : small_primes) {
        std::uint64_t c[max_coefficients];
        for (std::size_t i = 0; i < f.size(); ++i) c[i] = mpz_fdiv_ui(f[i].get_mpz_t(), p);
        if (no_root_mod(c, f.size(), p)) return true;
    }
    return false;
}

}  // namespace alhazen::core
