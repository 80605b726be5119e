#include "colloc.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace tribomc::solver::detail {

namespace {

// Monomial coefficients (length n) of the Lagrange basis polynomial of node k over `nodes`,
// skipping node `skip` as well (skip < 0: none), in long double.
std::vector<long double> lagrange(const std::vector<long double>& x, int k, int skip) {
    const int n = static_cast<int>(x.size());
    std::vector<long double> c(static_cast<std::size_t>(n), 0.0L);
    c[0] = 1.0L;
    int deg = 0;
    long double den = 1.0L;
    for (int j = 0; j < n; ++j) {
        if (j == k || j == skip) continue;
        // c ← c·(σ − x_j)
        for (int m = deg + 1; m > 0; --m) c[static_cast<std::size_t>(m)] = c[static_cast<std::size_t>(m - 1)] - x[static_cast<std::size_t>(j)] * c[static_cast<std::size_t>(m)];
        c[0] = -x[static_cast<std::size_t>(j)] * c[0];
        ++deg;
        den *= x[static_cast<std::size_t>(k)] - x[static_cast<std::size_t>(j)];
    }
    for (auto& v : c) v /= den;
    return c;
}

}  // namespace

LobattoTable::LobattoTable(int nodes) : n(nodes) {
    if (n < 3 || n > 12) throw std::invalid_argument("lobatto: nodes = " + std::to_string(n) + " (allowed 3..12)");
    const int N = n - 1;
    // Gauss–Lobatto points on [−1, 1]: ±1 and the roots of P'_N, by Newton on x·P_N − P_{N−1}
    // from the Chebyshev–Lobatto points (the usual iteration, e.g. Trefethen's lglnodes).
    std::vector<long double> x(static_cast<std::size_t>(n));
    const long double pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < n; ++i) {
        long double xi = std::cos(pi * i / N), old = 2.0L;
        for (int it = 0; it < 100 && std::fabs(xi - old) > 1e-19L; ++it) {
            old = xi;
            long double p0 = 1.0L, p1 = xi;
            for (int k = 2; k <= N; ++k) {
                const long double p2 = ((2 * k - 1) * xi * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            xi = old - (xi * p1 - p0) / (N * p1);
        }
        x[static_cast<std::size_t>(i)] = xi;
    }
    std::vector<long double> s(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) s[static_cast<std::size_t>(i)] = (1.0L - x[static_cast<std::size_t>(i)]) / 2.0L;  // ascending
    s[0] = 0.0L;
    s[static_cast<std::size_t>(N)] = 1.0L;
    sigma.assign(s.begin(), s.end());
    L.assign(static_cast<std::size_t>(n * n), 0.0);
    A.assign(static_cast<std::size_t>(n * n), 0.0);
    b.assign(static_cast<std::size_t>(n), 0.0);
    bhat.assign(static_cast<std::size_t>(n), 0.0);
    lomit.assign(static_cast<std::size_t>(n), 0.0);
    for (int k = 0; k < n; ++k) {
        const auto c = lagrange(s, k, -1);
        for (int m = 0; m < n; ++m) L[static_cast<std::size_t>(k * n + m)] = static_cast<double>(c[static_cast<std::size_t>(m)]);
        for (int i = 0; i < n; ++i) {
            long double acc = 0.0L, pw = s[static_cast<std::size_t>(i)];
            for (int m = 0; m < n; ++m, pw *= s[static_cast<std::size_t>(i)]) acc += c[static_cast<std::size_t>(m)] * pw / (m + 1);
            A[static_cast<std::size_t>(i * n + k)] = static_cast<double>(acc);
        }
        long double bk = 0.0L;
        for (int m = 0; m < n; ++m) bk += c[static_cast<std::size_t>(m)] / (m + 1);
        b[static_cast<std::size_t>(k)] = static_cast<double>(bk);
        if (k != n - 2) {
            const auto ch = lagrange(s, k, n - 2);
            long double v = 0.0L;
            for (int m = n; m-- > 0;) v = v * s[static_cast<std::size_t>(n - 2)] + ch[static_cast<std::size_t>(m)];
            lomit[static_cast<std::size_t>(k)] = static_cast<double>(v);
            long double bh = 0.0L;
            for (int m = 0; m < n; ++m) bh += ch[static_cast<std::size_t>(m)] / (m + 1);
            bhat[static_cast<std::size_t>(k)] = static_cast<double>(bh);
        }
    }
    sigma2.resize(static_cast<std::size_t>(n));
    w2.resize(static_cast<std::size_t>(n));
    Asq.resize(static_cast<std::size_t>(n * n));
    bhatsq.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        const long double sk = s[static_cast<std::size_t>(k)];
        sigma2[static_cast<std::size_t>(k)] = static_cast<double>(sk * sk);
        w2[static_cast<std::size_t>(k)] = static_cast<double>(2.0L * sk);
        bhatsq[static_cast<std::size_t>(k)] = static_cast<double>(2.0L * sk * bhat[static_cast<std::size_t>(k)]);
        for (int i = 0; i < n; ++i)
            Asq[static_cast<std::size_t>(i * n + k)] = static_cast<double>(2.0L * sk * A[static_cast<std::size_t>(i * n + k)]);
    }
    At.resize(static_cast<std::size_t>(n * n));
    Asqt.resize(static_cast<std::size_t>(n * n));
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) {
            At[static_cast<std::size_t>(k * n + i)] = A[static_cast<std::size_t>(i * n + k)];
            Asqt[static_cast<std::size_t>(k * n + i)] = Asq[static_cast<std::size_t>(i * n + k)];
        }
}

const LobattoTable& lobatto(int nodes) {
    thread_local std::array<std::unique_ptr<LobattoTable>, 13> tables;
    auto& t = tables.at(static_cast<std::size_t>(nodes < 0 || nodes > 12 ? 0 : nodes));
    if (!t) t = std::make_unique<LobattoTable>(nodes);
    return *t;
}

}  // namespace tribomc::solver::detail
