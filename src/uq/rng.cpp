#include "tribomc/uq/rng.hpp"

#include <Random123/philox.h>

namespace tribomc::uq {

Philox::Philox(std::uint64_t seed, Stream stream, std::uint32_t replicate)
    : key_{seed, (static_cast<std::uint64_t>(stream) << 32) | replicate} {}

std::array<std::uint64_t, 4> Philox::operator()(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2,
                                                std::uint64_t c3) const {
    r123::Philox4x64 g;
    r123::Philox4x64::ctr_type c = {{c0, c1, c2, c3}};
    r123::Philox4x64::key_type k = {{key_[0], key_[1]}};
    const auto r = g(c, k);
    return {r.v[0], r.v[1], r.v[2], r.v[3]};
}

double Philox::uniform(std::uint64_t c0, std::uint64_t j, std::uint64_t c2) const {
    return u01((*this)(c0, j / 4, c2)[j % 4]);
}

FeistelPermutation::FeistelPermutation(std::uint64_t n, std::uint64_t seed, Stream stream, std::uint32_t replicate,
                                       std::uint64_t tweak)
    : n_(n), tweak_(tweak), round_(seed, stream, replicate) {
    int bits = 0;
    while (bits < 64 && (std::uint64_t{1} << bits) < n) ++bits;
    if (bits < 2) bits = 2;  // at least one bit per half
    half_bits_ = (bits + 1) / 2;
    mask_ = (std::uint64_t{1} << half_bits_) - 1;
}

std::uint64_t FeistelPermutation::once(std::uint64_t x) const {
    std::uint64_t left = x >> half_bits_, right = x & mask_;
    for (int r = 0; r < kRounds; ++r) {
        const std::uint64_t f = round_(right, tweak_, static_cast<std::uint64_t>(r))[0] & mask_;
        const std::uint64_t next = left ^ f;
        left = right;
        right = next;
    }
    return (left << half_bits_) | right;
}

std::uint64_t FeistelPermutation::operator()(std::uint64_t x) const {
    if (n_ <= 1) return 0;
    // Cycle walking: the Feistel network permutes [0, 4^h); iterating it from x ∈ [0, n) until the
    // value falls back into [0, n) restricts it to a permutation of [0, n).
    std::uint64_t y = once(x);
    while (y >= n_) y = once(y);
    return y;
}

}  // namespace tribomc::uq
