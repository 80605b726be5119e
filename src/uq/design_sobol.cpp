// The Sobol' sequence with random access and Owen scrambling (see uq/design.hpp for why), and
// the Saltelli row bookkeeping.
#include <gsl/gsl_qrng.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tribomc/uq/design.hpp"
#include "tribomc/uq/rng.hpp"

namespace tribomc::uq {

SobolSequence::SobolSequence(int dim, std::uint64_t max_points) : dim_(dim), bits_(0) {
    if (dim < 1 || dim > kMaxDim)
        throw std::invalid_argument("SobolSequence: dimension " + std::to_string(dim) + " outside 1..40");
    while (bits_ < kMaxBits && (std::uint64_t{1} << bits_) < max_points) ++bits_;
    if ((std::uint64_t{1} << bits_) < max_points)
        throw std::invalid_argument("SobolSequence: more than 2^30 points requested");
    v_.assign(static_cast<std::size_t>(bits_) * static_cast<std::size_t>(dim_), 0u);
    if (bits_ == 0) return;
    // Read GSL's direction numbers off its own sequence. GSL's c-th call (c = 0, 1, …) XORs
    // v_ℓ into the previous output, ℓ = the number of trailing one bits of c; so v_k is the XOR
    // of the outputs at c = 2^k − 1 and 2^k − 2. The outputs are numerators / 2^30, exact in a
    // double. Only GSL's public interface is used; the cost is 2^(bits−1) steps, once.
    gsl_qrng* q = gsl_qrng_alloc(gsl_qrng_sobol, static_cast<unsigned>(dim_));
    if (!q) throw std::runtime_error("gsl_qrng_alloc(gsl_qrng_sobol) failed");
    std::vector<double> x(static_cast<std::size_t>(dim_));
    std::vector<std::uint32_t> prev(static_cast<std::size_t>(dim_), 0u), cur(prev);
    const std::uint64_t calls = std::uint64_t{1} << (bits_ - 1);
    int k = 0;
    for (std::uint64_t c = 0; c < calls; ++c) {
        if (gsl_qrng_get(q, x.data()) != 0) {
            gsl_qrng_free(q);
            throw std::runtime_error("gsl_qrng_get(sobol) failed");
        }
        for (int j = 0; j < dim_; ++j)
            cur[static_cast<std::size_t>(j)] = static_cast<std::uint32_t>(std::ldexp(x[static_cast<std::size_t>(j)], kMaxBits));
        if (c + 1 == (std::uint64_t{1} << k)) {  // c = 2^k − 1
            for (int j = 0; j < dim_; ++j)
                v_[static_cast<std::size_t>(k * dim_ + j)] = cur[static_cast<std::size_t>(j)] ^ prev[static_cast<std::size_t>(j)];
            ++k;
        }
        prev.swap(cur);
    }
    gsl_qrng_free(q);
}

std::uint32_t SobolSequence::raw(std::uint64_t n, int j) const {
    std::uint64_t g = n ^ (n >> 1);  // Gray code: GSL's order
    std::uint32_t x = 0;
    for (int k = 0; g != 0; ++k, g >>= 1)
        if (g & 1u) x ^= v_[static_cast<std::size_t>(k * dim_ + j)];
    return x;
}

void SobolSequence::unscrambled(std::uint64_t n, double* u) const {
    for (int j = 0; j < dim_; ++j) u[j] = std::ldexp(static_cast<double>(raw(n, j)), -kMaxBits);
}

std::uint64_t SobolSequence::scramble_key(std::uint64_t seed, int replicate, int j) {
    const Philox p(seed, Stream::SobolScramble, static_cast<std::uint32_t>(replicate));
    return p(static_cast<std::uint64_t>(j), 0)[0];
}

std::uint64_t SobolSequence::owen53(std::uint32_t x30, std::uint64_t key) {
    std::uint64_t y = 0;
    for (int t = 0; t < kMaxBits; ++t) {
        const std::uint64_t prefix = t == 0 ? 0 : (x30 >> (kMaxBits - t));  // the t digits above digit t
        const std::uint64_t flip = hash64(key, (static_cast<std::uint64_t>(t) << 32) | prefix) >> 63;
        const std::uint64_t digit = (x30 >> (kMaxBits - 1 - t)) & 1u;
        y = (y << 1) | (digit ^ flip);
    }
    // Below the 30 digits the unscrambled point has only zeros; nested scrambling turns them into
    // independent random digits that depend on the whole 30-digit prefix.
    const std::uint64_t low = hash64(key, (std::uint64_t{kMaxBits} << 32) | x30) >> 41;  // 23 bits
    return (y << 23) | low;
}

double SobolSequence::scrambled(std::uint64_t n, int j, std::uint64_t key) const {
    return u01_from53(owen53(raw(n, j), key));
}

// ---- Saltelli rows ------------------------------------------------------------------------------

long saltelli_runs(long N, int d, int replicates) { return N * (d + 2) * replicates; }

SaltelliRow saltelli_row(long i, long N, int d) {
    SaltelliRow r;
    const long per = d + 2;
    const long base_all = i / per;  // r·N + j
    const int b = static_cast<int>(i % per);
    r.replicate = static_cast<int>(base_all / N);
    r.base = base_all % N;
    r.block = b == 0 ? SaltelliBlock::A : b == 1 ? SaltelliBlock::B : SaltelliBlock::AB;
    r.input = b >= 2 ? b - 2 : -1;
    return r;
}

long saltelli_index(const SaltelliRow& r, long N, int d) {
    const long b = r.block == SaltelliBlock::A ? 0 : r.block == SaltelliBlock::B ? 1 : 2 + r.input;
    return (static_cast<long>(r.replicate) * N + r.base) * (d + 2) + b;
}

}  // namespace tribomc::uq
