// Counter-based randomness for the designs: every random number a design uses is a pure function
// of (seed, stream, counter), so any rank can compute any sample's inputs without shared state
// (DESIGN.md "Sample i's inputs depend only on (seed, design, i)").
//
// - Philox4x64-10 (Random123, Salmon et al., SC'11) keyed by (seed, stream) gives four 64-bit
//   words per counter; `u01` turns one into a uniform in (0,1) with 53-bit resolution.
// - `FeistelPermutation` is a keyed bijection of {0, …, n−1} (a random permutation whose i-th
//   element costs O(1) to compute), used for Latin hypercube strata.
// - `hash64` is a fast integer mixer for Owen scrambling, where one hash per digit is needed.
#pragma once

#include <array>
#include <cstdint>

namespace tribomc::uq {

/// Purposes of the random streams: a design never reuses another purpose's numbers.
enum class Stream : std::uint32_t {
    MC = 1,           // plain Monte Carlo coordinates
    LHSPerm = 2,      // Latin hypercube: per-dimension permutation keys
    LHSJitter = 3,    // Latin hypercube: position inside the stratum
    SobolScramble = 4,// Owen scrambling keys
    Morris = 5,       // Morris trajectories: base point, orientation, order
    ImanConover = 6,  // Iman–Conover score permutations
    SaltelliMC = 7,   // Monte Carlo base of a Saltelli design
};

/// Philox4x64-10 keyed by (seed, stream, replicate). The key's second word packs the stream
/// (high 32 bits) and the replicate (low 32 bits), so replicate r of a design uses a key derived
/// from (seed, r) and streams of different purposes never overlap.
class Philox {
public:
    Philox(std::uint64_t seed, Stream stream, std::uint32_t replicate = 0);
    /// The four 64-bit outputs at counter (c0, c1, c2, c3).
    std::array<std::uint64_t, 4> operator()(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2 = 0,
                                            std::uint64_t c3 = 0) const;
    /// One uniform in (0,1): word (j mod 4) of the block at counter (c0, j / 4, c2, 0).
    double uniform(std::uint64_t c0, std::uint64_t j, std::uint64_t c2 = 0) const;

private:
    std::array<std::uint64_t, 2> key_;
};

/// A 64-bit word to a double in the open interval (0,1) with 53-bit resolution: the top 53 bits
/// k give k·2⁻⁵³, except k = 0, which gives 2⁻⁵⁴. Every value is exact, the largest is 1 − 2⁻⁵³,
/// so quantile maps never see 0 or 1. (Random123's u01fixedpt open-open map has 52 bits only.)
inline double u01(std::uint64_t w) {
    const std::uint64_t k = w >> 11;
    return k == 0 ? 0x1p-54 : static_cast<double>(k) * 0x1p-53;
}

/// A 53-bit integer k (0 ≤ k < 2⁵³) to (0,1) by the same rule as u01.
inline double u01_from53(std::uint64_t k) { return k == 0 ? 0x1p-54 : static_cast<double>(k) * 0x1p-53; }

/// A uniform integer in [0, n) from a 64-bit word (Lemire's multiply-shift; bias < n/2⁶⁴).
__extension__ typedef unsigned __int128 uint128_t;  // g++/clang builtin, quiet under -Wpedantic
inline std::uint64_t bounded(std::uint64_t w, std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<uint128_t>(w) * n) >> 64);
}

/// A 64-bit finaliser (the SplitMix64 mixer, Steele, Lea & Flood 2014): a bijection whose output
/// bits each depend on all input bits. Hand-written because Owen scrambling needs ~30 hashes per
/// coordinate and a Philox block per digit would dominate the cost of a row; statistical, not
/// cryptographic, quality is what scrambling needs.
inline std::uint64_t mix64(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
inline std::uint64_t hash64(std::uint64_t a, std::uint64_t b) { return mix64(a ^ mix64(b)); }
inline std::uint64_t hash64(std::uint64_t a, std::uint64_t b, std::uint64_t c) { return mix64(hash64(a, b) ^ mix64(c + 0x632be59bd9b4e019ULL)); }

/// A keyed pseudo-random permutation of {0, …, n−1}: a balanced Feistel network on the smallest
/// even number of bits 2h with 2^(2h) ≥ n, Philox as the round function, and cycle walking to stay
/// inside [0, n) (Black & Rogaway 2002). Each evaluation costs a few Philox calls on average
/// (the walk's domain is at most 4n, so the expected number of passes is below 4).
class FeistelPermutation {
public:
    /// n ≥ 1; the permutation is determined by (seed, stream, replicate, tweak).
    FeistelPermutation(std::uint64_t n, std::uint64_t seed, Stream stream, std::uint32_t replicate,
                       std::uint64_t tweak);
    std::uint64_t operator()(std::uint64_t x) const;
    std::uint64_t size() const { return n_; }

private:
    std::uint64_t once(std::uint64_t x) const;
    std::uint64_t n_;
    int half_bits_;
    std::uint64_t mask_;
    std::uint64_t tweak_;
    Philox round_;
    static constexpr int kRounds = 6;
};

}  // namespace tribomc::uq
