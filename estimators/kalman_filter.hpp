// A linear discrete Kalman filter on fixed-size Eigen types, for a scalar measurement:
//   x(k+1) = F x(k) + G u(k) + w(k), w ~ N(0, Q);   y(k) = H x(k) + v(k), v ~ N(0, R).
// The update is in Joseph form, (I − K H) P (I − K H)ᵀ + K R Kᵀ, and P is symmetrised after
// every step, so it stays symmetric positive definite whatever the rounding. Optionally the
// gain is the steady-state one, from the discrete algebraic Riccati equation (solved by the
// doubling algorithm of estimators/riccati.hpp, checked, or RiccatiError). Innovations and their
// variance are kept.
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "estimators/riccati.hpp"

namespace gpsatt {

template <int N>
class LinearKalmanFilter {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  using Row = Eigen::Matrix<double, 1, N>;

  struct Model {
    Matrix F = Matrix::Identity();
    Vector G = Vector::Zero();  // input (known torque) to state
    Matrix Q = Matrix::Zero();
    Row H = Row::Zero();
    double R = 1.0;
  };

  LinearKalmanFilter(const Model& model, const Vector& x0, const Matrix& P0, bool steady_state)
      : model_(model), x_(x0), P_(P0), steady_state_(steady_state) {
    if (steady_state_) {
      const RiccatiSolution<N> dare = solve_filter_dare<N>(model_.F, model_.H, model_.Q, model_.R);
      steady_prior_ = dare.P;
      steady_gain_ = dare.K;
      steady_innovation_variance_ = dare.innovation_variance;
    }
  }

  // The state, set at the first measurement (the covariance stays the configured P0).
  void set_state(const Vector& x) { x_ = x; }

  void predict(double u) {
    x_ = model_.F * x_ + model_.G * u;
    P_ = model_.F * P_ * model_.F.transpose() + model_.Q;
    P_ = 0.5 * (P_ + P_.transpose()).eval();
  }

  // Returns false (and changes nothing) when the innovation fails the gate |ν| > gate·√S;
  // gate ≤ 0: no gate.
  bool update(double y, double gate = 0.0) {
    innovation_ = y - (model_.H * x_)(0, 0);
    Vector K;
    if (steady_state_) {
      innovation_variance_ = steady_innovation_variance_;
      K = steady_gain_;
    } else {
      innovation_variance_ = (model_.H * P_ * model_.H.transpose())(0, 0) + model_.R;
      K = P_ * model_.H.transpose() / innovation_variance_;
    }
    if (gate > 0.0 && std::abs(innovation_) > gate * std::sqrt(innovation_variance_)) return false;
    x_ += K * innovation_;
    const Matrix A = Matrix::Identity() - K * model_.H;
    P_ = A * P_ * A.transpose() + K * model_.R * K.transpose();
    P_ = 0.5 * (P_ + P_.transpose()).eval();
    return true;
  }

  const Vector& state() const { return x_; }
  const Matrix& covariance() const { return P_; }
  double innovation() const { return innovation_; }
  double innovation_variance() const { return innovation_variance_; }
  const Vector& steady_state_gain() const { return steady_gain_; }

  const Matrix& steady_state_prior() const { return steady_prior_; }

 private:
  Model model_;
  Vector x_;
  Matrix P_;
  bool steady_state_;
  Matrix steady_prior_ = Matrix::Zero();
  Vector steady_gain_ = Vector::Zero();
  double steady_innovation_variance_ = 0.0;
  double innovation_ = 0.0;
  double innovation_variance_ = 0.0;
};

}  // namespace gpsatt
