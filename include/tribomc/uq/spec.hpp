// Plain descriptions of uncertain inputs and sampling designs, as a scene states them
// (DESIGN.md "Scene files": [uncertain.NAME], [correlation], [design], [design.target],
// [sensitivity], [regime]). The io room parses TOML into these; the uq room builds from them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tribomc::uq {

enum class DistKind { Uniform, Normal, TruncNormal, LogNormal, Beta, Triangular, Values };

/// One uncertain input. Which fields are used depends on kind:
///  uniform: lower, upper | normal: mean, std | truncnormal: mean, std, lower, upper
///  lognormal: mu, sigma (of ln X) | beta: alpha, beta, lower, upper
///  triangular: lower, mode, upper | values: values (equally likely)
struct DistributionSpec {
    std::string name;  // canonical parameter name (model.NAME) or test-model input (x1, x2, …)
    DistKind kind = DistKind::Uniform;
    double lower = 0.0, upper = 1.0, mean = 0.0, std = 1.0, mu = 0.0, sigma = 1.0;
    double alpha = 1.0, beta = 1.0, mode = 0.5;
    std::vector<double> values;
};

enum class DesignKind { MC, LHS, Sobol, Saltelli, Morris, Grid };

/// A sampling design ([design]); what each field means per kind is documented in uq/design.hpp.
struct DesignSpec {
    DesignKind kind = DesignKind::MC;
    long samples = 1024;     // base samples N (saltelli: N base rows → N(d+2) runs; grid: from points)
    std::uint64_t seed = 1;
    int replicates = 1;      // randomised QMC: independent scrambles (lhs, sobol, saltelli)
    int levels = 4;          // morris
    int trajectories = 10;   // morris
    std::vector<int> points; // grid: points per input (one or two inputs)
    std::vector<std::string> inputs;    // grid: the inputs swept (default: the first points.size())
    DesignKind base = DesignKind::Sobol; // saltelli: the 2d-dimensional base, Sobol or MC
};

struct CorrelationSpec {
    std::vector<std::string> inputs;
    std::vector<std::vector<double>> rank;  // target rank-correlation matrix (Iman–Conover)
    long block = 1024;                      // rows per Iman–Conover block (uq/correlation.hpp)
};

struct TargetSpec {
    bool enabled = false;
    std::string output;       // e.g. "p_max"
    double ci_halfwidth = 0;  // target half-width of the mean's CI
    double st_width = 0;      // or: target width of total-index CIs
    long budget = 0;          // max samples
};

struct SensitivitySpec {
    int bootstrap = 200;
    double level = 0.95;
    std::vector<std::string> outputs;  // empty: every scalar output
};

struct RegimeSpec {
    std::vector<std::string> inputs;  // two inputs
    std::vector<int> bins;            // bins per input
};

}  // namespace tribomc::uq
