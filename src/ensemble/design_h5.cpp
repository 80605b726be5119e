#include "tribomc/ensemble/design_h5.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "tribomc/io/h5.hpp"
#include "tribomc/uq/design.hpp"

namespace tribomc::ensemble {

namespace {

constexpr long kBlock = 1 << 16;

// The Saltelli block enum: A = 0, B = 1, A_B^<input k> = 2 + k (the row's offset within its
// base index, uq/design.hpp), named by the input.
io::Handle block_enum(const uq::Design& d) {
    io::Handle t(H5Tenum_create(H5T_NATIVE_INT8), io::Handle::Kind::Datatype, "H5Tenum_create");
    auto add = [&](const std::string& name, int v) {
        const auto x = static_cast<std::int8_t>(v);
        io::check(H5Tenum_insert(t, name.c_str(), &x), "H5Tenum_insert " + name);
    };
    add("A", 0);
    add("B", 1);
    for (int k = 0; k < d.dim(); ++k) add("A_B^" + d.names()[static_cast<std::size_t>(k)], 2 + k);
    return t;
}

void write_saltelli(hid_t f, const uq::Design& d) {
    const auto N = static_cast<hsize_t>(d.size());
    io::Handle et = block_enum(d);
    io::Handle block = io::create_dataset(f, "design/block", et, {N}, nullptr);
    io::Handle base = io::create_dataset(f, "design/base", H5T_STD_I64LE, {N}, nullptr);
    io::Handle rep = io::create_dataset(f, "design/replicate", H5T_STD_I32LE, {N}, nullptr);
    io::Handle input = io::create_dataset(f, "design/input", H5T_STD_I32LE, {N}, nullptr);
    std::vector<std::int8_t> b;
    std::vector<std::int64_t> j;
    std::vector<std::int32_t> r, k;
    for (long i0 = 0; i0 < d.size(); i0 += kBlock) {
        const long n = std::min(kBlock, d.size() - i0);
        b.resize(static_cast<std::size_t>(n));
        j.resize(b.size());
        r.resize(b.size());
        k.resize(b.size());
        for (long i = 0; i < n; ++i) {
            const uq::SaltelliRow s = d.saltelli(i0 + i);
            const auto u = static_cast<std::size_t>(i);
            b[u] = static_cast<std::int8_t>(s.block == uq::SaltelliBlock::A ? 0 : s.block == uq::SaltelliBlock::B ? 1 : 2 + s.input);
            j[u] = s.base;
            r[u] = s.replicate;
            k[u] = s.input;
        }
        io::write_rows(block, et, i0, n, b.data());
        io::write_rows(base, H5T_NATIVE_INT64, i0, n, j.data());
        io::write_rows(rep, H5T_NATIVE_INT32, i0, n, r.data());
        io::write_rows(input, H5T_NATIVE_INT32, i0, n, k.data());
    }
}

void write_morris(hid_t f, const uq::Design& d) {
    const auto N = static_cast<hsize_t>(d.size());
    io::Handle traj = io::create_dataset(f, "design/trajectory", H5T_STD_I64LE, {N}, nullptr);
    io::Handle step = io::create_dataset(f, "design/step", H5T_STD_I32LE, {N}, nullptr);
    io::Handle input = io::create_dataset(f, "design/input", H5T_STD_I32LE, {N}, nullptr);
    io::Handle delta = io::create_dataset(f, "design/delta", H5T_IEEE_F64LE, {N}, nullptr);
    std::vector<std::int64_t> t;
    std::vector<std::int32_t> s, k;
    std::vector<double> dl;
    for (long i0 = 0; i0 < d.size(); i0 += kBlock) {
        const long n = std::min(kBlock, d.size() - i0);
        t.resize(static_cast<std::size_t>(n));
        s.resize(t.size());
        k.resize(t.size());
        dl.resize(t.size());
        for (long i = 0; i < n; ++i) {
            const uq::MorrisStep m = d.morris(i0 + i);
            const auto u = static_cast<std::size_t>(i);
            t[u] = m.trajectory;
            s[u] = m.step;
            k[u] = m.input;
            dl[u] = m.delta;
        }
        io::write_rows(traj, H5T_NATIVE_INT64, i0, n, t.data());
        io::write_rows(step, H5T_NATIVE_INT32, i0, n, s.data());
        io::write_rows(input, H5T_NATIVE_INT32, i0, n, k.data());
        io::write_rows(delta, H5T_NATIVE_DOUBLE, i0, n, dl.data());
    }
}

}  // namespace

void write_design_h5(hid_t file, const uq::Design& design) {
    if (design.kind() == uq::DesignKind::Saltelli) write_saltelli(file, design);
    else if (design.kind() == uq::DesignKind::Morris) write_morris(file, design);
}

}  // namespace tribomc::ensemble
