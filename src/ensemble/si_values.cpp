// Per-sample values in SI (si_values.hpp).
#include "tribomc/ensemble/si_values.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tribomc/io/h5.hpp"
#include "tribomc/io/physical_h5.hpp"
#include "tribomc/model/physical.hpp"

namespace tribomc::ensemble {

std::vector<double> scalar_si_column(hid_t f, const io::Scene& s, const std::string& name, std::int64_t N) {
    if (!s.physical) throw std::invalid_argument("scalar_si_column: the scene has no [physical] table");
    constexpr std::int64_t B = 1 << 14;  // rows per block: the column and one block of scales in memory
    std::vector<double> v(static_cast<std::size_t>(N));
    io::Handle ds = io::open_dataset(f, "samples/" + name);
    for (std::int64_t r = 0; r < N; r += B) {
        const std::int64_t n = std::min(B, N - r);
        io::read_rows(ds, H5T_NATIVE_DOUBLE, r, n, v.data() + r);
        const std::vector<model::Scales> sc = io::sample_scales_h5(f, s, r, n);
        for (std::int64_t j = 0; j < n; ++j)
            v[static_cast<std::size_t>(r + j)] *= model::result_unit(name, sc[static_cast<std::size_t>(j)]).factor;
    }
    return v;
}

std::vector<double> exceed_indicator(std::span<const double> values, std::span<const std::int8_t> status,
                                     const solver::ExceedLimit& limit) {
    std::vector<double> y(values.size());
    for (std::size_t i = 0; i < y.size(); ++i)
        y[i] = status[i] != 0 || std::isnan(values[i]) ? NAN : (values[i] > limit.value ? 1.0 : 0.0);
    return y;
}

}  // namespace tribomc::ensemble
