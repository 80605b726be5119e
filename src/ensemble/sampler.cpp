#include "tribomc/ensemble/sampler.hpp"

namespace tribomc::ensemble {

Sampler::Sampler(const io::Scene& s)
    : design_(std::make_unique<uq::Design>(s.design, s.uncertain, s.correlation ? &*s.correlation : nullptr)) {}

bool Sampler::all_rows_count() const {
    const auto k = design_->kind();
    return k != uq::DesignKind::Saltelli && k != uq::DesignKind::Morris;
}

}  // namespace tribomc::ensemble
