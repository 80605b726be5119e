// Iman–Conover rank correlation applied per block of rows.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "tribomc/model/errors.hpp"
#include "tribomc/uq/correlation.hpp"
#include "tribomc/uq/design.hpp"

using namespace tribomc;
using namespace tribomc::uq;

namespace {

// Spearman's ρ of continuous samples (no ties): Pearson correlation of the ranks.
double spearman_rho(const std::vector<double>& x, const std::vector<double>& y) {
    auto ranks = [](const std::vector<double>& v) {
        std::vector<std::size_t> idx(v.size());
        std::iota(idx.begin(), idx.end(), 0);
        std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
        std::vector<double> r(v.size());
        for (std::size_t q = 0; q < idx.size(); ++q) r[idx[q]] = static_cast<double>(q);
        return r;
    };
    const auto rx = ranks(x), ry = ranks(y);
    const double m = 0.5 * static_cast<double>(x.size() - 1);
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxy += (rx[i] - m) * (ry[i] - m);
        sxx += (rx[i] - m) * (rx[i] - m);
    }
    return sxy / sxx;
}

DistributionSpec input(std::string name, DistKind kind) {
    DistributionSpec s;
    s.name = std::move(name);
    s.kind = kind;
    return s;
}

std::vector<DistributionSpec> four_inputs() {
    std::vector<DistributionSpec> v = {input("k", DistKind::TruncNormal), input("eps", DistKind::Uniform),
                                       input("kw", DistKind::LogNormal), input("x0", DistKind::Uniform)};
    v[0].mean = 0.95;
    v[0].std = 0.03;
    v[0].lower = 0.0;
    v[0].upper = 1.0;
    v[1].lower = 0.0;
    v[1].upper = 0.02;
    v[2].mu = std::log(0.01);
    v[2].sigma = 0.5;
    v[3].lower = -1.0;
    v[3].upper = 1.0;
    return v;
}

CorrelationSpec three_way() {
    CorrelationSpec c;
    c.inputs = {"k", "kw", "eps"};
    c.rank = {{1.0, 0.7, -0.3}, {0.7, 1.0, 0.2}, {-0.3, 0.2, 1.0}};
    return c;
}

std::string corr_error(const CorrelationSpec& c, DesignKind kind = DesignKind::MC, long samples = 4096) {
    DesignSpec s;
    s.kind = kind;
    s.samples = samples;
    try {
        Design d(s, four_inputs(), &c);
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()).rfind(e.key(), 0) == 0);
        return e.key();
    }
    return "";
}

}  // namespace

TEST_CASE("Iman-Conover reaches the target Spearman correlation within 0.005 in every 1024-row block",
          "[correlation]") {
    for (DesignKind kind : {DesignKind::MC, DesignKind::LHS, DesignKind::Sobol}) {
        DesignSpec s;
        s.kind = kind;
        s.samples = 4096;
        s.seed = 11;
        const CorrelationSpec c = three_way();
        const Design des(s, four_inputs(), &c);
        const Design plain(s, four_inputs());
        std::vector<double> x(4), y(4);
        double worst = 0;
        for (long b = 0; b < 4; ++b) {
            std::vector<std::vector<double>> cols(4), plain_cols(4);
            for (long i = b * 1024; i < (b + 1) * 1024; ++i) {
                des.row(i, x.data());
                plain.row(i, y.data());
                for (int j = 0; j < 4; ++j) {
                    cols[static_cast<std::size_t>(j)].push_back(x[static_cast<std::size_t>(j)]);
                    plain_cols[static_cast<std::size_t>(j)].push_back(y[static_cast<std::size_t>(j)]);
                }
                CHECK(x[3] == y[3]);  // an uncorrelated input is untouched
            }
            // targets: (k, kw) 0.7, (k, eps) −0.3, (kw, eps) 0.2 — columns k = 0, eps = 1, kw = 2
            const double r_k_kw = spearman_rho(cols[0], cols[2]), r_k_eps = spearman_rho(cols[0], cols[1]),
                         r_kw_eps = spearman_rho(cols[2], cols[1]);
            worst = std::max({worst, std::fabs(r_k_kw - 0.7), std::fabs(r_k_eps + 0.3), std::fabs(r_kw_eps - 0.2)});
            INFO(design_kind_name(kind) << " block " << b << ": " << r_k_kw << " " << r_k_eps << " " << r_kw_eps);
            CHECK(r_k_kw == Approx(0.7).margin(0.005));
            CHECK(r_k_eps == Approx(-0.3).margin(0.005));
            CHECK(r_kw_eps == Approx(0.2).margin(0.005));
            // without the correlation the inputs are independent
            CHECK(std::fabs(spearman_rho(plain_cols[0], plain_cols[2])) < 0.12);
            // marginals unchanged: each column of the block holds the same values as without it
            for (int j = 0; j < 3; ++j) {
                auto a = cols[static_cast<std::size_t>(j)], p = plain_cols[static_cast<std::size_t>(j)];
                std::sort(a.begin(), a.end());
                std::sort(p.begin(), p.end());
                CHECK(a == p);
            }
        }
        WARN(design_kind_name(kind) << ": largest |Spearman - target| over 4 blocks of 1024: " << worst);
    }
}

TEST_CASE("Correlated rows are reproducible in any call order and across blocks", "[correlation]") {
    DesignSpec s;
    s.kind = DesignKind::LHS;
    s.samples = 1000;  // blocks of 64: 15 blocks, the last one of 104 rows
    s.replicates = 2;
    CorrelationSpec c = three_way();
    c.block = 64;
    const Design a(s, four_inputs(), &c);
    std::vector<double> ref(static_cast<std::size_t>(a.size() * 4));
    for (long i = 0; i < a.size(); ++i) a.row(i, ref.data() + i * 4);
    const Design b(s, four_inputs(), &c);
    std::vector<double> x(4);
    long mismatches = 0;
    for (long q = 0; q < b.size(); ++q) {
        const long i = (q * 7919) % b.size();  // jumps between blocks and replicates
        b.row(i, x.data());
        for (int j = 0; j < 4; ++j) mismatches += x[static_cast<std::size_t>(j)] != ref[static_cast<std::size_t>(i * 4 + j)];
    }
    CHECK(mismatches == 0);
    // LHS stratification survives the rearrangement (it permutes within a column)
    std::vector<double> u(4);
    for (int j = 0; j < 4; ++j) {
        std::vector<int> count(1000, 0);
        for (long n = 0; n < 1000; ++n) {
            b.unit_row(1000 + n, u.data());
            count[static_cast<std::size_t>(std::floor(u[static_cast<std::size_t>(j)] * 1000))]++;
        }
        CHECK(std::count(count.begin(), count.end(), 1) == 1000);
    }
    RankCorrelation rc(c, {"k", "eps", "kw", "x0"}, DesignKind::LHS);
    CHECK(rc.blocks(1000) == 15);
    CHECK(rc.block_of(999, 1000) == 14);
    CHECK(rc.block_rows(14, 1000) == 104);
    CHECK(rc.block_rows(0, 1000) == 64);
    CHECK(rc.blocks(10) == 1);
    CHECK(rc.score_target()(0, 1) == Approx(2.0 * std::sin(std::numbers::pi * 0.7 / 6.0)));
}

TEST_CASE("Every correlation validation error names its key", "[correlation][validation]") {
    CHECK(corr_error(three_way()).empty());
    CorrelationSpec c = three_way();
    c.rank[0][1] = 0.6;  // not symmetric
    CHECK(corr_error(c) == "correlation.rank");
    c = three_way();
    c.rank[1][1] = 0.9;
    CHECK(corr_error(c) == "correlation.rank");
    c = three_way();
    c.rank = {{1.0, 0.9, 0.9}, {0.9, 1.0, -0.9}, {0.9, -0.9, 1.0}};  // symmetric, unit diagonal, not PD
    CHECK(corr_error(c) == "correlation.rank");
    c = three_way();
    c.rank[0][2] = c.rank[2][0] = 1.5;
    CHECK(corr_error(c) == "correlation.rank");
    c = three_way();
    c.rank.pop_back();
    CHECK(corr_error(c) == "correlation.rank");
    c = three_way();
    c.rank[2].push_back(0.0);
    CHECK(corr_error(c) == "correlation.rank");
    c = three_way();
    c.inputs[1] = std::string("gamma1");  // not uncertain here (a temporary: GCC 12 -Wrestrict false positive)
    CHECK(corr_error(c) == "correlation.inputs");
    c = three_way();
    c.inputs[2] = std::string("k");
    CHECK(corr_error(c) == "correlation.inputs");
    c.inputs = {"k"};
    c.rank = {{1.0}};
    CHECK(corr_error(c) == "correlation.inputs");
    c = three_way();
    c.block = 8;
    CHECK(corr_error(c) == "correlation.block");
    CHECK(corr_error(three_way(), DesignKind::Saltelli, 64) == "correlation");
    CHECK(corr_error(three_way(), DesignKind::Morris) == "correlation");
    CHECK(corr_error(three_way(), DesignKind::MC, 4) == "design.samples");  // fewer rows than k + 2
    try {
        DesignSpec s;
        s.kind = DesignKind::Saltelli;
        s.samples = 64;
        const CorrelationSpec cc = three_way();
        Design d(s, four_inputs(), &cc);
        FAIL("no error");
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()).find("saltelli") != std::string::npos);
    }
}
