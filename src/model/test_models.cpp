#include "tribomc/model/test_models.hpp"

#include "tribomc/model/errors.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace tribomc::model {

double ishigami(double x1, double x2, double x3, double a, double b) {
    const double s2 = std::sin(x2);
    const double x3sq = x3 * x3;
    return std::sin(x1) * (1.0 + b * x3sq * x3sq) + a * s2 * s2;
}

AnalyticIndices ishigami_indices(double a, double b) {
    if (!std::isfinite(a)) throw ConfigError("model.a", format_number(a), "a finite number");
    if (!std::isfinite(b)) throw ConfigError("model.b", format_number(b), "a finite number");
    constexpr double pi = std::numbers::pi;
    const double pi4 = pi * pi * pi * pi;
    const double pi8 = pi4 * pi4;
    const double c = 1.0 + b * pi4 / 5.0;
    const double V1 = 0.5 * c * c;                  // Var E[y | x1]
    const double V2 = a * a / 8.0;                  // Var E[y | x2]
    const double V13 = 8.0 * b * b * pi8 / 225.0;   // b²π⁸(1/18 − 1/50): interaction of x1 and x3
    const double V = V1 + V2 + V13;
    AnalyticIndices r;
    r.mean = a / 2.0;
    r.variance = V;
    r.S1 = {V1 / V, V2 / V, 0.0};
    r.ST = {(V1 + V13) / V, V2 / V, V13 / V};
    return r;
}

double gfunction(std::span<const double> x, std::span<const double> a) {
    if (x.size() != a.size())
        throw std::invalid_argument("gfunction: x has " + std::to_string(x.size()) + " entries, a has " +
                                    std::to_string(a.size()));
    double y = 1.0;
    for (std::size_t i = 0; i < x.size(); ++i) y *= (std::fabs(4.0 * x[i] - 2.0) + a[i]) / (1.0 + a[i]);
    return y;
}

static void check_g_coefficients(std::span<const double> a) {
    if (a.empty()) throw ConfigError("model.a", "[]", "a list of at least one coefficient a_i >= 0");
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!std::isfinite(a[i]) || a[i] < 0.0)
            throw ConfigError("model.a[" + std::to_string(i) + "]", format_number(a[i]), "finite a_i >= 0");
}

AnalyticIndices gfunction_indices(std::span<const double> a) {
    check_g_coefficients(a);
    const std::size_t d = a.size();
    std::vector<double> Vi(d);
    double prod = 1.0;
    for (std::size_t i = 0; i < d; ++i) {
        Vi[i] = 1.0 / (3.0 * (1.0 + a[i]) * (1.0 + a[i]));
        prod *= 1.0 + Vi[i];
    }
    const double V = prod - 1.0;
    AnalyticIndices r;
    r.mean = 1.0;
    r.variance = V;
    r.S1.resize(d);
    r.ST.resize(d);
    for (std::size_t i = 0; i < d; ++i) {
        r.S1[i] = Vi[i] / V;
        r.ST[i] = Vi[i] * (prod / (1.0 + Vi[i])) / V;  // V_i Π_{j≠i}(1 + V_j)
    }
    return r;
}

void validate_test_model(const Params& p) {
    switch (p.kind) {
        case ModelKind::Bush: return;
        case ModelKind::Ishigami: (void)ishigami_indices(p.a, p.b); return;
        case ModelKind::GFunction: check_g_coefficients(p.a_vec); return;
    }
}

std::vector<std::string> test_model_inputs(const Params& p) {
    std::size_t d = 0;
    if (p.kind == ModelKind::Ishigami) d = 3;
    if (p.kind == ModelKind::GFunction) d = p.a_vec.size();
    std::vector<std::string> names;
    for (std::size_t i = 1; i <= d; ++i) {
        std::string n = "x";  // (not "x" + to_string: g++ 12 emits a false -Wrestrict there)
        n += std::to_string(i);
        names.push_back(std::move(n));
    }
    return names;
}

double test_model_output(const Params& p, std::span<const double> x) {
    switch (p.kind) {
        case ModelKind::Ishigami:
            if (x.size() != 3)
                throw std::invalid_argument("ishigami needs 3 inputs, got " + std::to_string(x.size()));
            return ishigami(x[0], x[1], x[2], p.a, p.b);
        case ModelKind::GFunction: return gfunction(x, p.a_vec);
        case ModelKind::Bush: break;
    }
    throw std::invalid_argument("test_model_output: the bush model is not a test model");
}

AnalyticIndices test_model_indices(const Params& p) {
    switch (p.kind) {
        case ModelKind::Ishigami: return ishigami_indices(p.a, p.b);
        case ModelKind::GFunction: return gfunction_indices(p.a_vec);
        case ModelKind::Bush: break;
    }
    throw std::invalid_argument("test_model_indices: the bush model has no analytic indices");
}

}  // namespace tribomc::model
