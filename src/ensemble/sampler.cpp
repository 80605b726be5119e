#include "tribomc/ensemble/sampler.hpp"

#include "tribomc/model/errors.hpp"
#include "tribomc/uq/distributions.hpp"
#include "tribomc/uq/rng.hpp"

namespace tribomc::ensemble {

// TEMPORARY adapter (ensemble room): plain Monte Carlo rows, u_ij from Philox(seed, MC) at counter
// (i, j) mapped through each input's quantile, until the designs room's Design class lands; then
// this forwards to it (every design kind) and the rows change accordingly.
struct Sampler::Impl {
    std::vector<uq::Distribution> dists;
    uq::Philox rng;
    uq::DesignKind kind;
    Impl(const io::Scene& s) : rng(s.design.seed, uq::Stream::MC), kind(s.design.kind) {
        for (const auto& u : s.uncertain) dists.emplace_back(u);
    }
};

Sampler::Sampler(const io::Scene& s) : impl_(std::make_unique<Impl>(s)), names_(s.input_names()) {
    if (s.design.kind != uq::DesignKind::MC)
        throw ConfigError("design.kind", "(not mc)", "mc (other designs arrive with the designs room)");
    rows_ = static_cast<std::int64_t>(io::planned_runs(s));
}

Sampler::~Sampler() = default;

void Sampler::row(std::int64_t i, double* x) const {
    for (std::size_t j = 0; j < impl_->dists.size(); ++j)
        x[j] = impl_->dists[j].quantile(impl_->rng.uniform(static_cast<std::uint64_t>(i), j));
}

std::string Sampler::design_name() const {
    static const char* names[] = {"mc", "lhs", "sobol", "saltelli", "morris", "grid"};
    return names[static_cast<int>(impl_->kind)];
}

}  // namespace tribomc::ensemble
