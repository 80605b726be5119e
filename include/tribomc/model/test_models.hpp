// Analytic test models for validating the sensitivity estimators (issue 5): the Ishigami function
// and the Sobol g-function, with their exact first-order (S1) and total (ST) Sobol indices.
// A scene selects them with model.kind = "ishigami" | "gfunction"; they run through the same
// ensemble path as the bush model and store one output, `y`.
#pragma once

#include "tribomc/model/params.hpp"

#include <span>
#include <string>
#include <vector>

namespace tribomc::model {

/// Exact moments and Sobol indices of a test model under its standard input distribution.
struct AnalyticIndices {
    double mean = 0.0;             // E[y]
    double variance = 0.0;         // Var[y]
    std::vector<double> S1;        // first-order indices, one per input
    std::vector<double> ST;        // total indices, one per input
};

/// Ishigami & Homma (1990): y = sin x1 + a sin² x2 + b x3⁴ sin x1, inputs x_i ~ U[−π, π].
/// Any finite x is accepted (the formula is smooth); a and b are any finite reals.
double ishigami(double x1, double x2, double x3, double a, double b);

/// Exact indices of the Ishigami function (Sobol' & Levitan 1999; Saltelli et al. 2008, §4.3):
///   V1 = (1 + bπ⁴/5)²/2, V2 = a²/8, V3 = 0, V13 = 8b²π⁸/225,
///   V = V1 + V2 + V13, S1 = (V1, V2, 0)/V, ST = (V1 + V13, V2, V13)/V, E[y] = a/2.
/// V > 0 for every (a, b) (V1 and V13 cannot vanish together). Throws ConfigError("model.a" /
/// "model.b") for non-finite values.
AnalyticIndices ishigami_indices(double a, double b);

/// Sobol' g-function: y = Π_i (|4x_i − 2| + a_i)/(1 + a_i), inputs x_i ~ U[0, 1], d = a.size().
/// x.size() must equal a.size() (std::invalid_argument otherwise: a programming error).
double gfunction(std::span<const double> x, std::span<const double> a);

/// Exact indices of the g-function (Saltelli et al. 2008, §3.6): with V_i = 1/(3(1 + a_i)²),
///   V = Π(1 + V_i) − 1, S1_i = V_i/V, ST_i = V_i Π_{j≠i}(1 + V_j)/V, E[y] = 1.
/// Throws ConfigError("model.a") when a is empty or some a_i is negative or not finite.
AnalyticIndices gfunction_indices(std::span<const double> a);

/// Validate a test model's parameters (a, b for ishigami; a_vec for gfunction); no-op for Bush.
/// Throws ConfigError naming "model.a" / "model.b".
void validate_test_model(const Params& p);

/// The input names of a test model: "x1", "x2", "x3" (ishigami) or "x1" … "xd" (gfunction, d =
/// a_vec.size()); empty for the bush model.
std::vector<std::string> test_model_inputs(const Params& p);

/// Evaluate a test model at x (ordered as test_model_inputs(p)). x.size() must match
/// (std::invalid_argument otherwise); throws std::invalid_argument for ModelKind::Bush.
double test_model_output(const Params& p, std::span<const double> x);

/// Exact indices of the test model p selects (throws std::invalid_argument for Bush).
AnalyticIndices test_model_indices(const Params& p);

}  // namespace tribomc::model
