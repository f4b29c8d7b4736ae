// A linear discrete Kalman filter on fixed-size Eigen types, for a scalar measurement:
//   x(k+1) = F x(k) + G u(k) + w(k), w ~ N(0, Q);   y(k) = H x(k) + v(k), v ~ N(0, R).
// The update is in Joseph form, (I − K H) P (I − K H)ᵀ + K R Kᵀ, and P is symmetrised after
// every step, so it stays symmetric positive definite whatever the rounding. Optionally the
// gain is the steady-state one, from the discrete algebraic Riccati equation (solved by
// iterating the Riccati recursion to convergence). Innovations and their variance are kept.
#pragma once

#include <Eigen/Dense>
#include <cmath>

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
      steady_prior_ = riccati_prior(model_);
      const double s = (model_.H * steady_prior_ * model_.H.transpose())(0, 0) + model_.R;
      steady_gain_ = steady_prior_ * model_.H.transpose() / s;
      steady_innovation_variance_ = s;
    }
  }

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

  // The prior covariance P⁻ of the stationary filter: P = F (P − P Hᵀ (H P Hᵀ + R)⁻¹ H P) Fᵀ + Q,
  // iterated from Q to convergence.
  static Matrix riccati_prior(const Model& m) {
    Matrix P = m.Q + Matrix::Identity() * 1e-12;
    for (int i = 0; i < 200000; ++i) {
      const double s = (m.H * P * m.H.transpose())(0, 0) + m.R;
      const Matrix posterior = P - P * m.H.transpose() * m.H * P / s;
      Matrix next = m.F * posterior * m.F.transpose() + m.Q;
      next = 0.5 * (next + next.transpose()).eval();
      const double change = (next - P).norm();
      P = next;
      if (change <= 1e-15 * P.norm()) break;
    }
    return P;
  }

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
