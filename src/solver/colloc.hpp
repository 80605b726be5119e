// Gauss–Lobatto collocation tables on [0, 1] for the heat-coupled collocation step (internal
// header; solve.cpp "collocation path"). With n nodes σ_0 = 0 < … < σ_{n−1} = 1 the collocation
// polynomial u of degree n through y0 with u'(σ_k) = f_k (Lobatto IIIA) is u(σ_i) = y0 + h·Σ_k
// A_ik·f_k; its nodal order is 2n − 2, its stage order n. The flux on the step is the Lagrange
// interpolant through the node fluxes, and the heat modes respond to it exactly (coupling.hpp
// thermal_affine), so the coupled system is collocated without splitting.
#pragma once

#include <vector>

namespace tribomc::solver::detail {

struct LobattoTable {
    int n = 0;
    std::vector<double> sigma;  // n nodes, ascending, sigma[0] = 0, sigma[n-1] = 1
    std::vector<double> L;      // ℓ_k(σ) = Σ_m L[k·n + m]·σ^m (Lagrange basis over the nodes)
    std::vector<double> A;      // A[i·n + k] = ∫_0^{σ_i} ℓ_k
    std::vector<double> b;      // b[k] = ∫_0^1 ℓ_k (the Lobatto weights; A's last row)
    std::vector<double> bhat;   // interpolatory weights without node n − 2: exact to degree n − 2
    // The step in s = √((τ − τ_a)/h) (the first step after an event, where the solution has terms
    // (τ − τ_a)^{k+1/2}): nodes at τ-fractions σ_i², and dy/ds = 2s·h·f, so the node weights are
    // A·diag(2σ) and bhat·diag(2σ).
    std::vector<double> sigma2;  // σ_i²
    std::vector<double> w2;      // 2σ_k
    std::vector<double> Asq;     // A[i·n + k]·2σ_k
    std::vector<double> bhatsq;  // bhat[k]·2σ_k
    // A and Asq transposed (At[k·n + i] = A[i·n + k]): the fixed-point update runs over the nodes i
    // innermost, contiguous (vectorised).
    std::vector<double> At, Asqt;
    // The interpolant through every node but n − 2, at node n − 2: Σ_k lomit[k]·f_k (lomit[n−2] = 0).
    // f_{n−2} minus it measures the interpolant's highest term (the flux polynomial's error).
    std::vector<double> lomit;
    explicit LobattoTable(int nodes);
};

/// The table for n nodes (3 ≤ n ≤ 12), built once per thread.
const LobattoTable& lobatto(int nodes);

}  // namespace tribomc::solver::detail
