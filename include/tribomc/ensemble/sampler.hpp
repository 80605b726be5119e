// The rows of a run's design: sample i's inputs as a pure function of (seed, design, i).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"

namespace tribomc::ensemble {

class Sampler {
public:
    explicit Sampler(const io::Scene& scene);
    ~Sampler();
    /// Rows the design asks for (io::planned_runs).
    std::int64_t rows() const { return rows_; }
    int d() const { return static_cast<int>(names_.size()); }
    const std::vector<std::string>& names() const { return names_; }
    /// Row i (0 ≤ i < rows()) into x[0..d).
    void row(std::int64_t i, double* x) const;
    std::string design_name() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::int64_t rows_ = 0;
    std::vector<std::string> names_;
};

}  // namespace tribomc::ensemble
