// The stabilising solution of the filter-form discrete algebraic Riccati equation (DARE)
//   P = F P Fᵀ − F P Hᵀ (H P Hᵀ + R)⁻¹ H P Fᵀ + Q,      K = P Hᵀ (H P Hᵀ + R)⁻¹,
// the prior covariance and gain of a stationary Kalman filter with a scalar measurement.
//
// Method: the structure-preserving doubling algorithm (SDA; Chu, Fan, Lin, Linear Algebra
// Appl. 396, 2005) on the dual (control-form) equation with A = Fᵀ, G = Hᵀ R⁻¹ H:
//   Aₖ₊₁ = Aₖ (I + Gₖ Hₖ)⁻¹ Aₖ,  Gₖ₊₁ = Gₖ + Aₖ (I + Gₖ Hₖ)⁻¹ Gₖ Aₖᵀ,
//   Hₖ₊₁ = Hₖ + Aₖᵀ Hₖ (I + Gₖ Hₖ)⁻¹ Aₖ,                  Hₖ → P.
// Each step doubles the horizon of the Riccati recursion, so a closed loop with poles at
// 1 − ε converges in about log₂(1/ε) + 6 steps (the multipath kinematic filter at 1e-9 deg
// of process noise, ε = 5.8e-10: 37), where the recursion itself needs ~1/ε steps (the
// fixed-point iteration this replaces stopped at its cap and returned a gain 33 times too
// small at 1e-7 deg per step). Aₖ is a power of the closed loop, and squaring doubles its
// relative rounding error every step (2ᵏ ε_mach after k steps), so the doubling runs in long
// double (x87 extended, ε_mach 1.1e-19): over the tested range (tests/estimators/
// test_riccati.cpp) the gains agree with a 60-digit solution to 2.3e-11 at worst. The result
// is checked, not trusted: the Riccati residual in long double and the closed loop
// F (I − K H) strictly inside the unit circle, or an error.
//
// Why our own: Eigen has no Riccati solver, and SLICOT (SB02OD) is not packaged for Debian;
// the filters here have at most three states, where the SDA is a dozen lines.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace gpsatt {

// No stabilising solution (an unobservable unstable mode, Q or R out of range), or the
// doubling did not converge: the message says which, with the residual reached.
class RiccatiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <int N>
struct RiccatiSolution {
  Eigen::Matrix<double, N, N> P;     // the stationary prior covariance
  Eigen::Matrix<double, N, 1> K;     // the stationary gain
  double innovation_variance = 0.0;  // H P Hᵀ + R
  double relative_residual = 0.0;    // ‖residual(P)‖ / ‖P‖, evaluated in long double
  double closed_loop_radius = 0.0;   // spectral radius of F (I − K H)
  int doublings = 0;                 // SDA steps taken (horizon 2^doublings samples)
};

// Throws RiccatiError unless the doubling converges to a stabilising solution whose relative
// residual is at most `tolerance`.
template <int N>
RiccatiSolution<N> solve_filter_dare(const Eigen::Matrix<double, N, N>& F,
                                     const Eigen::Matrix<double, 1, N>& H,
                                     const Eigen::Matrix<double, N, N>& Q, double R,
                                     double tolerance = 1e-12) {
  using L = long double;
  // The accuracy above needs x87 extended precision (64-bit mantissa) or better (quad).
  static_assert(std::numeric_limits<L>::digits >= 64, "long double must be extended precision");
  using MatL = Eigen::Matrix<L, N, N>;
  using RowL = Eigen::Matrix<L, 1, N>;
  if (!(R > 0.0) || !std::isfinite(R) || !Q.allFinite() || !F.allFinite() || !H.allFinite()) {
    throw RiccatiError("the Riccati equation needs R > 0 and finite F, H, Q");
  }
  const MatL I = MatL::Identity();
  const MatL Fl = F.template cast<L>();
  const RowL Hl = H.template cast<L>();
  const MatL Ql = (0.5 * (Q + Q.transpose())).template cast<L>();
  const L Rl = static_cast<L>(R);

  MatL A = Fl.transpose();
  MatL G = Hl.transpose() * Hl / Rl;
  MatL X = Ql;
  RiccatiSolution<N> out;
  bool converged = false;
  constexpr int kMaxDoublings = 128;  // a horizon of 2^128 samples: past any double's reach
  for (int k = 0; k < kMaxDoublings; ++k) {
    const Eigen::PartialPivLU<MatL> lu(I + G * X);  // I + G X is invertible for G, X ≥ 0
    const MatL W = lu.solve(A);                     // (I + G X)⁻¹ A
    const MatL V = lu.solve(G);                     // (I + G X)⁻¹ G
    MatL X_next = X + A.transpose() * X * W;
    MatL G_next = G + A * V * A.transpose();
    A = A * W;
    X_next = L(0.5) * (X_next + X_next.transpose()).eval();
    G = L(0.5) * (G_next + G_next.transpose()).eval();
    const L change = (X_next - X).norm();
    X = X_next;
    out.doublings = k + 1;
    if (!X.allFinite()) break;
    // Converged once a doubling changes nothing at long double's precision and the closed
    // loop's power Aₖ has died away.
    if (change <= L(4) * std::numeric_limits<L>::epsilon() * X.norm() &&
        A.norm() <= std::numeric_limits<L>::epsilon()) {
      converged = true;
      break;
    }
  }
  const L S = (Hl * X * Hl.transpose())(0, 0) + Rl;
  const Eigen::Matrix<L, N, 1> Kl = X * Hl.transpose() / S;
  const MatL residual =
      Fl * X * Fl.transpose() - Fl * X * Hl.transpose() * Hl * X * Fl.transpose() / S + Ql - X;
  const L scale = std::max(X.norm(), Ql.norm());
  out.P = X.template cast<double>();
  out.K = Kl.template cast<double>();
  out.innovation_variance = static_cast<double>(S);
  out.relative_residual = scale > 0 ? static_cast<double>(residual.norm() / scale)
                                    : static_cast<double>(residual.norm());
  const Eigen::Matrix<double, N, N> closed_loop =
      F * (Eigen::Matrix<double, N, N>::Identity() - out.K * H);
  out.closed_loop_radius = closed_loop.eigenvalues().cwiseAbs().maxCoeff();

  const auto describe = [&] {
    char text[200];
    std::snprintf(text, sizeof text,
                  "after %d doublings: relative residual %.3g, closed-loop "
                  "spectral radius %.17g",
                  out.doublings, out.relative_residual, out.closed_loop_radius);
    return std::string(text);
  };
  if (!converged || !out.P.allFinite()) {
    throw RiccatiError("the steady-state Riccati equation did not converge " + describe() +
                       " (an unobservable unstable mode, or noise out of double's range)");
  }
  if (!(out.relative_residual <= tolerance)) {
    throw RiccatiError("the steady-state Riccati solution fails its residual check " + describe());
  }
  if (!(out.closed_loop_radius < 1.0)) {
    throw RiccatiError("the steady-state Riccati solution is not stabilising " + describe());
  }
  return out;
}

}  // namespace gpsatt
