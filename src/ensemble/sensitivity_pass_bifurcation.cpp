// The bifurcation diagram of a one-input grid design: impact speeds of the settled motion against
// the swept input (docs/sensitivity.md "/bifurcation").
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tribomc/ensemble/sensitivity_pass.hpp"
#include "tribomc/solver/result.hpp"

namespace tribomc::ensemble {

std::vector<double> settled_impact_speeds(std::span<const double> tau, std::span<const int> kind,
                                          std::span<const double> v_before, double t_from) {
    if (tau.size() != kind.size() || tau.size() != v_before.size())
        throw std::invalid_argument("settled_impact_speeds: arrays differ in length");
    std::vector<double> v;
    for (std::size_t e = 0; e < tau.size(); ++e)
        if (kind[e] == static_cast<int>(solver::EventKind::Impact) && tau[e] >= t_from && std::isfinite(v_before[e]))
            v.push_back(std::fabs(v_before[e]));
    if (v.size() > static_cast<std::size_t>(kBifurcationMaxImpacts))
        v.erase(v.begin(), v.end() - kBifurcationMaxImpacts);
    return v;
}

namespace {

/// The events of one sample as columns, when the file stores per-sample event logs in CSR form
/// (ensemble/events.hpp: /events/offsets (N + 1), /events/tau, /events/kind (an enum over int8),
/// /events/v_before, /events/dropped (N)). Returns false when the file has no such logs.
struct EventLogs {
    bool present = false;
    std::vector<std::int64_t> offsets, dropped;
    io::Handle tau, kind, v_before, kind_type;
    bool open(hid_t f, std::int64_t n) {
        if (!io::exists(f, "events/offsets") || !io::exists(f, "events/tau") || !io::exists(f, "events/kind") ||
            !io::exists(f, "events/v_before"))
            return false;
        offsets = io::read_int64s(f, "events/offsets");
        if (static_cast<std::int64_t>(offsets.size()) != n + 1) return false;
        if (io::exists(f, "events/dropped")) dropped = io::read_int64s(f, "events/dropped");
        tau = io::open_dataset(f, "events/tau");
        kind = io::open_dataset(f, "events/kind");
        v_before = io::open_dataset(f, "events/v_before");
        // The kinds are an HDF5 enum: read them through its native form (an int8 enum), which
        // HDF5 converts to by name; an enum does not convert to a plain integer type.
        io::Handle ft(H5Dget_type(kind), io::Handle::Kind::Datatype, "H5Dget_type events/kind");
        kind_type = io::Handle(H5Tget_native_type(ft, H5T_DIR_ASCEND), io::Handle::Kind::Datatype, "H5Tget_native_type");
        if (H5Tget_size(kind_type) != 1) throw std::runtime_error("bifurcation: /events/kind is not a one-byte enum");
        present = true;
        return true;
    }
    bool truncated(std::int64_t s) const {
        return static_cast<std::size_t>(s) < dropped.size() && dropped[static_cast<std::size_t>(s)] > 0;
    }
    void read(std::int64_t s, std::vector<double>& t, std::vector<int>& k, std::vector<double>& v) const {
        const std::int64_t b = offsets[static_cast<std::size_t>(s)], e = offsets[static_cast<std::size_t>(s) + 1];
        const std::int64_t n = std::max<std::int64_t>(e - b, 0);
        t.resize(static_cast<std::size_t>(n));
        k.resize(static_cast<std::size_t>(n));
        v.resize(static_cast<std::size_t>(n));
        if (n == 0) return;
        io::read_rows(tau, H5T_NATIVE_DOUBLE, b, n, t.data());
        std::vector<std::int8_t> k8(static_cast<std::size_t>(n));
        io::read_rows(kind, kind_type, b, n, k8.data());
        k.assign(k8.begin(), k8.end());
        io::read_rows(v_before, H5T_NATIVE_DOUBLE, b, n, v.data());
    }
};

}  // namespace

Bifurcation bifurcation(hid_t f, const Layout& L, const io::Scene& scene, const uq::Design& design,
                        const std::vector<double>& X, const std::vector<std::int8_t>& status,
                        const std::vector<std::int8_t>& orbit) {
    if (design.kind() != uq::DesignKind::Grid || design.grid_inputs().size() != 1)
        throw std::invalid_argument("bifurcation: needs a grid design over one input");
    const int col = design.grid_inputs().front();
    const std::size_t d = static_cast<std::size_t>(L.d());
    Bifurcation b;
    b.input = L.inputs.at(static_cast<std::size_t>(col));
    const double horizon = scene.problem.solver.horizon;
    const double window = scene.problem.classify.window > 0 ? scene.problem.classify.window : 0.3 * horizon;
    const double t_from = horizon - window;
    EventLogs logs;
    logs.open(f, L.n);
    std::vector<double> vmax;
    if (!logs.present) vmax = io::read_doubles(f, "samples/v_impact_max");
    b.source = logs.present ? "events" : "v_impact_max";
    b.offsets.push_back(0);
    std::vector<double> t, v;
    std::vector<int> k;
    for (std::int64_t s = 0; s < L.n; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        if (status[i] < 0) continue;  // not run
        b.values.push_back(X[i * d + static_cast<std::size_t>(col)]);
        b.orbit.push_back(status[i] == 1 ? static_cast<int>(solver::OrbitClass::failed) : orbit.at(i));
        if (status[i] == 0) {
            if (logs.present && logs.truncated(s)) {
                ++b.truncated;  // the stored log (the first events) stops before the settled window
            } else if (logs.present) {
                logs.read(s, t, k, v);
                const auto sp = settled_impact_speeds(t, k, v, t_from);
                b.v_impact.insert(b.v_impact.end(), sp.begin(), sp.end());
            } else if (std::isfinite(vmax[i])) {
                b.v_impact.push_back(vmax[i]);
            }
        }
        b.offsets.push_back(static_cast<std::int64_t>(b.v_impact.size()));
    }
    return b;
}

}  // namespace tribomc::ensemble
