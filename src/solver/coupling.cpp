#include "tribomc/solver/coupling.hpp"

#include <limits>

namespace tribomc::solver {

double Coupling::max_step() const { return std::numeric_limits<double>::infinity(); }

namespace {

/// Heat off: p = h_U(τ) − u^w, with u^w an ODE state only when wear is on (Archard, eq. 12:
/// du^w/dτ = k^w·|ω1 − v|·p). No Bessel roots, no modal state (DESIGN.md "Effects").
class LoadWearCoupling final : public Coupling {
public:
    LoadWearCoupling(const model::Params& p, bool wear) : h_(p.h_U), kw_(p.kw), wear_(wear) {}
    int size() const override { return wear_ ? 1 : 0; }
    void initial(double* z) const override {
        if (wear_) z[0] = 0.0;
    }
    double contact(double t, const double* z, double) const override { return h_(t) - (wear_ ? z[0] : 0.0); }
    void rhs(double, const double*, double, double p, double s, double* dz) const override {
        if (wear_) dz[0] = kw_ * s * p;
    }
    double theta(double, const double*, double, double) const override { return 0.0; }
    double wear(const double* z) const override { return wear_ ? z[0] : 0.0; }
    std::vector<double> breakpoints() const override { return h_.breakpoints(); }

private:
    model::LoadHistory h_;
    double kw_;
    bool wear_;
};

}  // namespace

std::unique_ptr<Coupling> make_coupling(const model::Params& p, const model::Effects& e, const SolverOptions& o) {
    if (e.heat) return make_heat_coupling(p, e, o);
    return std::make_unique<LoadWearCoupling>(p, e.wear);
}

}  // namespace tribomc::solver
