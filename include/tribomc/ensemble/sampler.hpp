// The rows of a run's design: sample i's inputs as a pure function of (seed, design, i)
// (uq::Design, DESIGN.md "Data flow"), plus which rows count for /summary statistics.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"
#include "tribomc/uq/design.hpp"

namespace tribomc::ensemble {

class Sampler {
public:
    /// Builds the scene's design (throws ConfigError for a design that cannot take the inputs).
    explicit Sampler(const io::Scene& scene);
    std::int64_t rows() const { return design_->size(); }
    int d() const { return design_->dim(); }
    const std::vector<std::string>& names() const { return design_->names(); }
    /// Row i (0 ≤ i < rows()) into x[0..d).
    void row(std::int64_t i, double* x) const { design_->row(static_cast<long>(i), x); }
    /// False for rows that are not draws from the input distribution (Morris, Saltelli A_B^i).
    bool counts_for_summary(std::int64_t i) const { return design_->counts_for_summary(static_cast<long>(i)); }
    /// Every row counts (mc, lhs, sobol, grid): the post-pass can skip the per-row check.
    bool all_rows_count() const;
    std::string design_name() const { return uq::design_kind_name(design_->kind()); }
    const uq::Design& design() const { return *design_; }

private:
    std::unique_ptr<uq::Design> design_;
};

}  // namespace tribomc::ensemble
