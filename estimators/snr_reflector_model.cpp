#include "estimators/snr_reflector_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "numerics/arctangent.hpp"
#include "numerics/sincos_cycles.hpp"

namespace gpsatt {
namespace {

constexpr double kTwoPiOverLambda = 2.0 * std::numbers::pi / kL1WavelengthM;
constexpr std::size_t kPrnSlots = 64;
// |1 + w| below which a satellite is not corrected (a composite within 14 dB of a null).
constexpr double kNullAmplitude = 0.2;
// A fit needs at least so many samples in its window, a check as many since the last one.
constexpr int kMinFitSamples = 100;

// ln|1 + w| = ½ ln|1 + w|² (hypot's care against overflow is not needed at these sizes),
// floored at |1 + w| = 1e-3: a model that puts a null on a sample must not make its residual
// infinite.
double log_amplitude(std::complex<double> w) {
  return 0.5 * std::log(std::max(std::norm(1.0 + w), 1e-6));
}

// m e^{−j2πδ/λ}, reduced in cycles (numerics/sincos_cycles.hpp).
std::complex<double> phasor(double magnitude, double delta_m) {
  const SinCos e = sincos_cycles(delta_m / kL1WavelengthM);
  return {magnitude * e.cos, -magnitude * e.sin};
}

// std::lround's value, half away from zero, without its call (a plane's cell in antenna 2's
// cube takes three a cell; every cell index the ranking looks up comes from it): trunc(x) and x −
// trunc(x) are exact; −1, outside every cube, where lround's would not fit a cube's index or x is
// NaN (lround's LONG_MIN is outside too).
long nearest_index(double x) {
  if (!(std::abs(x) < 1e9)) return -1;
  const double t = std::trunc(x);
  const double f = x - t;
  return static_cast<long>(t) + (f >= 0.5 ? 1 : 0) - (f <= -0.5 ? 1 : 0);
}

// A bounded Nelder–Mead simplex in three dimensions. Written here rather than taken from a
// library (NLopt has one) because the fit needs a fixed evaluation budget per call, so that a
// refit's cost is bounded and the same on every machine, and it is 40 lines.
template <class F>
Eigen::Vector3d nelder_mead(const F& f, const Eigen::Vector3d& start, double step, int budget,
                            double tolerance) {
  std::array<Eigen::Vector3d, 4> x;
  std::array<double, 4> fx{};
  x[0] = start;
  for (int i = 0; i < 3; ++i) {
    x[static_cast<std::size_t>(i + 1)] = start;
    x[static_cast<std::size_t>(i + 1)](i) += step;
  }
  for (std::size_t i = 0; i < 4; ++i) fx[i] = f(x[i]);
  int evaluations = 4;
  while (evaluations < budget) {
    std::array<std::size_t, 4> order = {0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return fx[a] < fx[b] || (fx[a] == fx[b] && a < b);
    });
    const std::size_t best = order[0], worst = order[3], second = order[2];
    double size = 0.0;
    for (std::size_t i = 1; i < 4; ++i) size = std::max(size, (x[order[i]] - x[best]).norm());
    if (size < tolerance) break;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < 3; ++i) centroid += x[order[i]] / 3.0;
    const Eigen::Vector3d reflected = centroid + (centroid - x[worst]);
    const double fr = f(reflected);
    ++evaluations;
    if (fr < fx[best]) {
      const Eigen::Vector3d expanded = centroid + 2.0 * (centroid - x[worst]);
      const double fe = f(expanded);
      ++evaluations;
      if (fe < fr) {
        x[worst] = expanded;
        fx[worst] = fe;
      } else {
        x[worst] = reflected;
        fx[worst] = fr;
      }
    } else if (fr < fx[second]) {
      x[worst] = reflected;
      fx[worst] = fr;
    } else {
      const Eigen::Vector3d contracted = centroid + 0.5 * (x[worst] - centroid);
      const double fc = f(contracted);
      ++evaluations;
      if (fc < fx[worst]) {
        x[worst] = contracted;
        fx[worst] = fc;
      } else {  // shrink towards the best
        for (std::size_t i = 0; i < 4; ++i) {
          if (i == best) continue;
          x[i] = x[best] + 0.5 * (x[i] - x[best]);
          fx[i] = f(x[i]);
          ++evaluations;
        }
      }
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < 4; ++i)
    if (fx[i] < fx[best]) best = i;
  return x[best];
}

// At most `most` of the indices 0 … end − 1, evenly spread: one in each run of `stride`, at an
// offset that turns through the run by the golden ratio. The window holds one sample per
// satellite and interval, in the same order every interval, so a fixed offset would take the
// same satellites every time when the stride and their number share a factor.
void spread(std::size_t end, int most, std::vector<std::size_t>& out) {
  out.clear();
  const auto m = static_cast<std::size_t>(std::max(1, most));
  const std::size_t stride = std::max<std::size_t>(1, (end + m - 1) / m);
  for (std::size_t k = 0; k * stride < end; ++k) {
    // Its fractional part (exact, as std::fmod's, for a non-negative x; std::fmod takes 30 ns).
    const double x = 0.6180339887498949 * static_cast<double>(k);
    const double turn = x - std::floor(x);
    const std::size_t i = k * stride + static_cast<std::size_t>(turn * static_cast<double>(stride));
    out.push_back(std::min(i, end - 1));
  }
}

// A block of samples' separable phasors added to the first `slabs` x-slabs of an n³ cube, each
// sample as its x phasors times its residual, a_x (n values, `ax_*`), and the products of its y
// and z phasors, p_yz (n² values in the cube's (y, z) order, `yz_*`):
// cube(x, y, z) += a_x(x) p_yz(y, z), the samples in order. Each x-slab's n² cells are one
// contiguous loop, vectorised whole (rows of n = 17 along z alone made a 16-lane vector, a
// scalar remainder and the loop's overhead of every row), and stay in the L1 cache while the
// block's samples are added (the block's own products, 8 n² pairs, come from L2 at n = 25). Cloned
// for AVX-512 and AVX2 where the processor has them; each lane does the same operations as the
// scalar code and nothing is contracted into FMA (the build compiles with -ffp-contract=off), so
// every clone gives the same bits.
__attribute__((target_clones("avx512f", "avx2", "default"))) void add_to_cube(
    const float* __restrict ax_re, const float* __restrict ax_im, const float* __restrict yz_re,
    const float* __restrict yz_im, std::size_t samples, std::size_t slabs, std::size_t n,
    float* __restrict grid_re, float* __restrict grid_im) {
  const std::size_t row = n * n;
  for (std::size_t ix = 0; ix < slabs; ++ix) {
    float* gr = grid_re + ix * row;
    float* gi = grid_im + ix * row;
    for (std::size_t b = 0; b < samples; ++b) {
      const float ar = ax_re[b * n + ix];
      const float ai = ax_im[b * n + ix];
      const float* pr = yz_re + b * row;
      const float* pi = yz_im + b * row;
      for (std::size_t f = 0; f < row; ++f) {
        gr[f] += ar * pr[f] - ai * pi[f];
        gi[f] += ar * pi[f] + ai * pr[f];
      }
    }
  }
}

// A sample's y and z phasors' products in the cube's (y, z) order, p_yz(y, z) = p_y(y) p_z(z):
// n² a sample against its n³ additions to the cube, but left to the build's SSE vectors
// (matched_filter() is not cloned). Cloned like add_to_cube() (the same bits).
__attribute__((target_clones("avx512f", "avx2", "default"))) void outer_product(
    const float* __restrict y_re, const float* __restrict y_im, const float* __restrict z_re,
    const float* __restrict z_im, std::size_t n, float* __restrict out_re,
    float* __restrict out_im) {
  for (std::size_t iy = 0; iy < n; ++iy) {
    for (std::size_t iz = 0; iz < n; ++iz) {
      out_re[iy * n + iz] = y_re[iy] * z_re[iz] - y_im[iy] * z_im[iz];
      out_im[iy * n + iz] = y_re[iy] * z_im[iz] + y_im[iy] * z_re[iz];
    }
  }
}

}  // namespace

std::array<std::complex<double>, 2> ReflectorGeometry::bases(const Eigen::Vector3d& s, double gamma,
                                                             double point_weight) const {
  std::array<double, 2> magnitude{}, delta{};
  if (!arguments(s, gamma, point_weight, magnitude, delta)) return {};
  return {phasor(magnitude[0], delta[0]), phasor(magnitude[1], delta[1])};
}

namespace {
// phasor() over arrays, cloned for the wider vectors where the processor has them (the same
// operations in every lane, none fused: -ffp-contract=off; the same bits as one at a time).
__attribute__((target_clones("avx512f", "avx2", "default"))) void phasors(
    const double* __restrict magnitude, const double* __restrict delta_m, double* __restrict cycles,
    double* __restrict re, double* __restrict im, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) cycles[i] = delta_m[i] / kL1WavelengthM;
  sincos_cycles(cycles, im, re, n);  // sin into im, cos into re
  for (std::size_t i = 0; i < n; ++i) {
    const double sin = im[i];
    re[i] = magnitude[i] * re[i];
    im[i] = -magnitude[i] * sin;
  }
}

// atan2 over arrays (numerics/arctangent.hpp), cloned like phasors().
__attribute__((target_clones("avx512f", "avx2", "default"))) void arguments(
    const double* __restrict y, const double* __restrict x, double* __restrict out, std::size_t n) {
  arctangent2(y, x, out, n);
}
}  // namespace

void BasisBatch::finish(std::size_t count, std::size_t reflectors) {
  const std::size_t n = 2 * count * reflectors;
  phasors(magnitude_.data(), delta_.data(), cycles_.data(), re_.data(), im_.data(), n);
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t i = 0; i < reflectors; ++i) {
      const std::size_t slot = k * reflectors + i;
      bases_[k][i] =
          ray_[slot] ? std::array<std::complex<double>, 2>{{{re_[2 * slot], im_[2 * slot]},
                                                            {re_[2 * slot + 1], im_[2 * slot + 1]}}}
                     : std::array<std::complex<double>, 2>{};
    }
  }
}

ReflectorModel::ReflectorModel(const Eigen::Vector3d& baseline_body, double gain_roll_off_db)
    : antennas_{0.5 * baseline_body, -0.5 * baseline_body},
      gamma_(gain_roll_off_db * kLnAmplitudePerDb) {}

ReflectorGeometry ReflectorModel::geometry(const Reflector& r) const {
  ReflectorGeometry g;
  g.kind = r.kind;
  if (r.kind == Reflector::Kind::point) {
    for (std::size_t a = 0; a < 2; ++a) {
      g.q[a] = r.vector - antennas_[a];
      g.distance[a] = g.q[a].norm();
      g.valid = g.valid && g.distance[a] > 1e-3;
      g.gain_factor[a] = g.valid ? std::exp(gamma_ * g.q[a].z() / g.distance[a]) : 0.0;
    }
    return g;
  }
  const double image = r.vector.norm();
  if (!(image > 1e-3)) {
    g.valid = false;
    return g;
  }
  const Eigen::Vector3d n = -r.vector / image;
  g.q = {n, n};
  g.distance[0] = 0.5 * image;
  g.distance[1] = g.distance[0] - (antennas_[0] - antennas_[1]).dot(n);
  g.valid = g.distance[1] > 0.0;
  return g;
}

void ReflectorModel::set(const std::vector<Reflector>& reflectors,
                         const std::array<Eigen::Vector3d, 2>& trend) {
  reflectors_ = reflectors;
  geometry_.clear();
  any_point_ = false;
  for (const Reflector& r : reflectors_) {
    geometry_.push_back(geometry(r));
    any_point_ = any_point_ || r.kind == Reflector::Kind::point;
  }
  trend_ = trend;
}

std::array<std::complex<double>, 2> ReflectorModel::reflections(const Eigen::Vector3d& s) const {
  std::array<std::complex<double>, 2> w{};
  const double point_weight = any_point_ ? std::exp(-gamma_ * s.z()) : 0.0;
  for (std::size_t i = 0; i < reflectors_.size(); ++i) {
    const auto b = geometry_[i].bases(s, gamma_, point_weight);
    for (std::size_t a = 0; a < 2; ++a) w[a] += reflectors_[i].coefficient * b[a];
  }
  return w;
}

double ReflectorModel::trend(std::size_t a, double s_z) const {
  const double u = 1.0 - s_z;
  return trend_[a](0) + u * (trend_[a](1) + u * trend_[a](2));
}

// ---------------------------------------------------------------------------------------------

ReflectorFitter::ReflectorFitter(const ReflectorModelConfig& config,
                                 const ReflectorModel& prototype)
    : config_(config), prototype_(prototype), accumulators_(kPrnSlots) {
  if (config.max_reflectors < 1 ||
      config.max_reflectors > static_cast<int>(BasisBatch::kReflectors))
    throw std::invalid_argument("reflector model: max_reflectors outside 1 … 8");
  if (config.fit_samples < kMinFitSamples)
    throw std::invalid_argument("reflector model: fit_samples below a fit's least samples");
  const auto capacity = static_cast<std::size_t>(
      std::ceil(config.window_s / config.decimation_s) * kMaxTrackedSatellites + 16);
  ring_.resize(capacity);
  ordered_.reserve(capacity);
}

// The ring's next slot without a modulo (ring_start_ < size, ring_count_ ≤ size: at most one
// subtraction, where the modulo was a 64-bit division, two once the ring is full).
void ReflectorFitter::flush(Accumulator& a) {
  if (a.count == 0) return;
  const double n = a.count;
  const std::size_t size = ring_.size();
  const std::size_t next = ring_start_ + ring_count_;
  Sample& s = ring_[next >= size ? next - size : next];
  s.t_s = a.t_sum / n;
  s.s = a.s.normalized();
  s.y = {a.y[0] / n, a.y[1] / n};
  s.prn = a.prn;
  s.pass = a.pass;
  if (ring_count_ < size) {
    ++ring_count_;
  } else {
    ring_start_ = ring_start_ + 1 == size ? 0 : ring_start_ + 1;
  }
  a.count = 0;
  a.active = false;
}

// A chunk of samples' bases, every reflector's at both antennas (a point's e^{−γ s_z} computed
// once a sample).
void ReflectorFitter::sample_bases(const std::vector<ReflectorGeometry>& geometry,
                                   std::size_t first, std::size_t count) const {
  batch_.compute(geometry.data(), geometry.size(), prototype_.gamma(), count,
                 [&](std::size_t k) -> const Eigen::Vector3d& { return ordered_[first + k].s; });
}

// One sample's regressor row for antenna a from its bases: per reflector (Re q, −Im q),
// q = b / z, then the trend's 1, u, u² (u = 1 − s_z) in antenna a's columns; z = 1 + Σ c b at
// the coefficients given (the Jacobian of ln|z| there), or 1 (the linear model ln|z| ≈ Re w).
// Returns z.
std::complex<double> ReflectorFitter::regressors(const Bases& b, std::size_t reflectors,
                                                 const std::vector<Reflector>* at, std::size_t a,
                                                 const Sample& s, Eigen::VectorXd& x) const {
  const auto r = static_cast<Eigen::Index>(reflectors);
  std::complex<double> w(0.0, 0.0);
  if (at != nullptr) {
    for (std::size_t i = 0; i < reflectors; ++i) w += (*at)[i].coefficient * b[i][a];
  }
  const std::complex<double> z = 1.0 + w;
  x.setZero();
  for (Eigen::Index i = 0; i < r; ++i) {
    const std::complex<double> q = b[static_cast<std::size_t>(i)][a] / z;
    x(2 * i) = q.real();
    x(2 * i + 1) = -q.imag();
  }
  const double u = 1.0 - s.s.z();
  const Eigen::Index t = 2 * r + 3 * static_cast<Eigen::Index>(a);
  x(t) = 1.0;
  x(t + 1) = u;
  x(t + 2) = u * u;
  return z;
}

bool ReflectorFitter::solve(const std::vector<Reflector>& reflectors, std::size_t begin,
                            std::size_t end, std::vector<Reflector>* coefficients_out,
                            std::array<Eigen::Vector3d, 2>* trend_out, double* rss) const {
  const auto r = static_cast<Eigen::Index>(reflectors.size());
  const Eigen::Index m = 2 * r + 6;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd right = Eigen::VectorXd::Zero(m);
  double yy = 0.0;
  std::vector<ReflectorGeometry> geometry;
  geometry.reserve(reflectors.size());
  for (const Reflector& f : reflectors) geometry.push_back(prototype_.geometry(f));
  Eigen::VectorXd x(m);
  for (std::size_t first = begin; first < end; first += BasisBatch::kDirections) {
    const std::size_t count = std::min(BasisBatch::kDirections, end - first);
    sample_bases(geometry, first, count);
    for (std::size_t k = 0; k < count; ++k) {
      const Sample& s = ordered_[first + k];
      for (std::size_t a = 0; a < 2; ++a) {
        regressors(batch_[k], geometry.size(), nullptr, a, s, x);
        normal.selfadjointView<Eigen::Lower>().rankUpdate(x);
        right += x * s.y[a];
        yy += s.y[a] * s.y[a];
      }
    }
  }
  normal.triangularView<Eigen::Upper>() = normal.transpose();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  // Near-singular systems (two reflectors alike, a basis empty over the window) are rejected:
  // LDLT reports success on them with coefficients of 1e14.
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
  const Eigen::VectorXd c = ldlt.solve(right);
  if (!c.allFinite()) return false;
  if (rss) *rss = std::max(0.0, yy - c.dot(right));
  if (coefficients_out) {
    *coefficients_out = reflectors;
    for (Eigen::Index i = 0; i < r; ++i)
      (*coefficients_out)[static_cast<std::size_t>(i)].coefficient = {c(2 * i), c(2 * i + 1)};
  }
  if (trend_out) {
    for (std::size_t a = 0; a < 2; ++a)
      (*trend_out)[a] = c.segment<3>(2 * r + 3 * static_cast<Eigen::Index>(a));
  }
  return true;
}

// The coefficients and the trend for the exact model, y = trend + ln|1 + w|, by Gauss–Newton
// from the linear solution (ln|1 + w| ≈ Re w is the first term of its series; at |w| = 0.4 the
// next, −Re w²/2, is 0.7 dB, and the exact model's troughs are deeper than its crests):
// ∂ ln|1 + w| / ∂(Re c, Im c) = (Re q, −Im q), q = b / (1 + w). False when singular.
bool ReflectorFitter::polish(std::vector<Reflector>& reflectors,
                             std::array<Eigen::Vector3d, 2>& trend, std::size_t end,
                             int iterations) const {
  const auto r = static_cast<Eigen::Index>(reflectors.size());
  const Eigen::Index m = 2 * r + 6;
  std::vector<ReflectorGeometry> geometry;
  geometry.reserve(reflectors.size());
  for (const Reflector& f : reflectors) geometry.push_back(prototype_.geometry(f));
  Eigen::MatrixXd normal(m, m);
  Eigen::VectorXd right(m), x(m);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    normal.setZero();
    right.setZero();
    for (std::size_t first = 0; first < end; first += BasisBatch::kDirections) {
      const std::size_t count = std::min(BasisBatch::kDirections, end - first);
      sample_bases(geometry, first, count);
      for (std::size_t k = 0; k < count; ++k) {
        const Sample& s = ordered_[first + k];
        const double u = 1.0 - s.s.z();
        for (std::size_t a = 0; a < 2; ++a) {
          const std::complex<double> z =
              regressors(batch_[k], geometry.size(), &reflectors, a, s, x);
          if (!(std::norm(z) > 1e-6)) return false;
          const double e =
              s.y[a] - (trend[a](0) + u * (trend[a](1) + u * trend[a](2))) - std::log(std::abs(z));
          normal.selfadjointView<Eigen::Lower>().rankUpdate(x);
          right += x * e;
        }
      }
    }
    normal.triangularView<Eigen::Upper>() = normal.transpose();
    Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
    const Eigen::VectorXd step = ldlt.solve(right);
    if (!step.allFinite()) return false;
    for (Eigen::Index i = 0; i < r; ++i)
      reflectors[static_cast<std::size_t>(i)].coefficient +=
          std::complex<double>(step(2 * i), step(2 * i + 1));
    for (std::size_t a = 0; a < 2; ++a)
      trend[a] += step.segment<3>(2 * r + 3 * static_cast<Eigen::Index>(a));
  }
  return true;
}

namespace {

// Over the samples `each` visits: Σ(y − trend − ln|1 + w|)², what the model leaves, and
// Σ(y − trend)², the de-trended variance (the model's own trend).
struct Residuals {
  double left = 0.0, variance = 0.0;
};
// The samples are taken in chunks, each chunk's bases computed in one batch; the sums in the
// samples' order.
template <typename Visit>
Residuals residuals(const ReflectorModel& model, BasisBatch& batch, Visit each) {
  Residuals r;
  constexpr std::size_t chunk = BasisBatch::kDirections;
  std::array<const Eigen::Vector3d*, chunk> s{};
  std::array<const std::array<double, 2>*, chunk> y{};
  std::array<std::array<std::complex<double>, 2>, chunk> w{};
  std::size_t count = 0;
  const auto flush = [&]() {
    model.reflections(
        count, [&](std::size_t k) -> const Eigen::Vector3d& { return *s[k]; }, batch, w.data());
    for (std::size_t k = 0; k < count; ++k) {
      for (std::size_t a = 0; a < 2; ++a) {
        const double d = (*y[k])[a] - model.trend(a, s[k]->z());
        const double e = d - log_amplitude(w[k][a]);
        r.variance += d * d;
        r.left += e * e;
      }
    }
    count = 0;
  };
  each([&](const Eigen::Vector3d& direction, const std::array<double, 2>& value) {
    s[count] = &direction;
    y[count] = &value;
    if (++count == chunk) flush();
  });
  flush();
  return r;
}

// 1 − Σ(y − trend − ln|1 + w|)² / Σ(y − trend)² over the samples `each` visits.
template <typename Visit>
double explained_share(const ReflectorModel& model, BasisBatch& batch, Visit each) {
  const Residuals r = residuals(model, batch, each);
  return r.variance > 0.0 ? 1.0 - r.left / r.variance : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double ReflectorFitter::sum_of_squares(const ReflectorModel& model, std::size_t begin,
                                       std::size_t end) const {
  return residuals(model, batch_,
                   [&](const auto& add) {
                     for (std::size_t k = begin; k < end; ++k) add(ordered_[k].s, ordered_[k].y);
                   })
      .left;
}

double ReflectorFitter::explained_after(const ReflectorModel& model, double t_s,
                                        int* samples) const {
  std::size_t count = 0;
  each_sample([&](const Sample& s) { count += s.t_s > t_s ? 1 : 0; });
  // At most fit_samples of them, spread.
  spread(count, config_.fit_samples, thinned_);
  const double share = explained_share(model, batch_, [&](const auto& add) {
    std::size_t seen = 0, next = 0;
    each_sample([&](const Sample& s) {
      if (!(s.t_s > t_s) || next == thinned_.size() || seen++ != thinned_[next]) return;
      add(s.s, s.y);
      ++next;
    });
  });
  if (samples != nullptr) *samples = static_cast<int>(count);
  return share;
}

double ReflectorFitter::held_out_explained(const ReflectorModel& model) const {
  return explained_share(model, batch_, [&](const auto& add) {
    for (std::size_t k = holdout_begin_; k < holdout_end_; ++k) add(ordered_[k].s, ordered_[k].y);
  });
}

// The matched filter over a cube of v (centre c, step h, n cells a side):
// F_a(v) = Σ_k e_ak e^{−γ s_z} e^{−j2π v·s_k / λ}, e the C/N0 the fitted model leaves, summed
// coherently within each segment of samples and as powers |F_a|² over the segments. v is a
// point's p − r_a or a plane's image d_a. The phasors are separable in v's axes, so each sample
// costs one complex product per cell.
// The residuals are real, so F_a(−v) is the conjugate of F_a(v) and its power the same: on a
// cube centred at zero only the slabs x ≤ 0 are summed and the others mirrored (half the cost).
void ReflectorFitter::matched_filter(std::size_t a, const Eigen::Vector3d& center, double step,
                                     int n_side, const std::vector<std::size_t>& segment_starts,
                                     std::vector<float>& power) {
  const auto n = static_cast<std::size_t>(n_side);
  const std::size_t cells = n * n * n;
  const double half = 0.5 * static_cast<double>(n_side - 1);
  const bool mirrored = center.isZero(0.0) && n_side % 2 == 1;
  const std::size_t slabs = mirrored ? n / 2 + 1 : n;  // the x ≤ 0 slabs, the centre's included
  power.assign(cells, 0.0F);
  // The sums only where they are computed (on a mirrored cube a little over half of it).
  const std::size_t summed = slabs * n * n;
  grid_re_.resize(summed);
  grid_im_.resize(summed);
  for (std::size_t i = 0; i < 3; ++i) {
    axis_re_[i].resize(n);
    axis_im_[i].resize(n);
  }
  block_ax_re_.resize(kCubeBlock * n);
  block_ax_im_.resize(kCubeBlock * n);
  block_yz_re_.resize(kCubeBlock * n * n);
  block_yz_im_.resize(kCubeBlock * n * n);
  // e^{−j2π x s_i / λ} at x = c_i + (m − half) h: each sample's phasor at the first cell, m = 0,
  // and its turn per step, axis by axis (e^{−j2π x_i s_i / λ} at x the corner, then x = h);
  // kept for the calls after it with the same corner or step (both antennas' coarse cubes,
  // every fine cube's step), which find them the same bits.
  const auto count = selected_.size();
  const auto phasors = [&](const Eigen::Vector3d& x, std::vector<std::complex<double>>& out) {
    out.resize(3 * count);
    for (std::size_t q = 0; q < count; ++q)
      for (Eigen::Index i = 0; i < 3; ++i)
        out[3 * q + static_cast<std::size_t>(i)] =
            std::polar(1.0, -kTwoPiOverLambda * x(i) * ordered_[selected_[q]].s(i));
  };
  const Eigen::Vector3d corner = center.array() - half * step;
  if (!(corner == first_corner_) || first_.size() != 3 * count) {
    first_corner_ = corner;
    phasors(corner, first_);
  }
  if (!(step == turn_step_) || turn_.size() != 3 * count) {
    turn_step_ = step;
    phasors(Eigen::Vector3d::Constant(step), turn_);
  }
  for (std::size_t g = 0; g + 1 < segment_starts.size(); ++g) {
    std::fill(grid_re_.begin(), grid_re_.end(), 0.0F);
    std::fill(grid_im_.begin(), grid_im_.end(), 0.0F);
    std::size_t held = 0;  // samples in the block
    for (std::size_t q = segment_starts[g]; q < segment_starts[g + 1]; ++q) {
      for (std::size_t i = 0; i < 3; ++i) {
        std::complex<double> p = first_[3 * q + i];
        const std::complex<double> r = turn_[3 * q + i];
        for (std::size_t m = 0; m < n; ++m) {
          axis_re_[i][m] = static_cast<float>(p.real());
          axis_im_[i][m] = static_cast<float>(p.imag());
          p *= r;
        }
      }
      const auto scale = static_cast<float>(residual_[a][q]);
      float* ax_re = block_ax_re_.data() + held * n;
      float* ax_im = block_ax_im_.data() + held * n;
      for (std::size_t m = 0; m < n; ++m) {
        ax_re[m] = scale * axis_re_[0][m];
        ax_im[m] = scale * axis_im_[0][m];
      }
      float* yz_re = block_yz_re_.data() + held * n * n;
      float* yz_im = block_yz_im_.data() + held * n * n;
      outer_product(axis_re_[1].data(), axis_im_[1].data(), axis_re_[2].data(), axis_im_[2].data(),
                    n, yz_re, yz_im);
      if (++held == kCubeBlock || q + 1 == segment_starts[g + 1]) {
        add_to_cube(block_ax_re_.data(), block_ax_im_.data(), block_yz_re_.data(),
                    block_yz_im_.data(), held, slabs, n, grid_re_.data(), grid_im_.data());
        held = 0;
      }
    }
    for (std::size_t c = 0; c < summed; ++c)
      power[c] += grid_re_[c] * grid_re_[c] + grid_im_[c] * grid_im_[c];
  }
  if (mirrored) {
    for (std::size_t c = (n / 2 + 1) * n * n; c < cells; ++c) power[c] = power[cells - 1 - c];
  }
}

// The best candidate on two antennas' power grids: a point at p scores P_1(p − r_1) +
// P_2(p − r_2), a plane with antenna 1's image d_1 = −2 h_1 n scores P_1(d_1) + P_2(d_2),
// d_2 = d_1 + 2 (b·n) n. `kinds`: 1 points, 2 planes, 3 both. Of each kind the `count` best, in
// order, each more than two steps from those before it (so many separate peaks, not one peak's
// cells); the points first.
std::vector<ReflectorFitter::Candidate> ReflectorFitter::best_candidates(
    const ReflectorModel& fitted, const std::array<Eigen::Vector3d, 2>& center, double step,
    const std::array<int, 2>& n_side, int kinds, std::size_t count) {
  const Eigen::Vector3d b = fitted.antennas()[0] - fitted.antennas()[1];
  const auto lookup = [&](std::size_t a, const Eigen::Vector3d& v, double& out) {
    const double half = 0.5 * static_cast<double>(n_side[a] - 1);
    const auto n = static_cast<std::size_t>(n_side[a]);
    std::size_t cell = 0;
    for (Eigen::Index i = 0; i < 3; ++i) {
      const long m = nearest_index((v(i) - center[a](i)) / step + half);
      if (m < 0 || m >= n_side[a]) return false;
      cell = cell * n + static_cast<std::size_t>(m);
    }
    out = power_[a][cell];
    return true;
  };
  const auto n = static_cast<std::size_t>(n_side[0]);
  const double half = 0.5 * static_cast<double>(n_side[0] - 1);
  // Antenna 1's cube cell (ix, iy, iz) → v_1, each coordinate from its own index.
  const auto coordinate = [&](Eigen::Index i, std::size_t index) {
    return center[0](i) + step * (static_cast<double>(index) - half);
  };
  // A point's cell in antenna 2's cube, v_1 + b, is the same lookup axis by axis: each axis's
  // index from its own coordinate (lookup()'s operations, once an axis and index instead of
  // three divisions a cell; −1: outside).
  std::array<std::vector<long>, 3>& shifted = point_cells_;
  if ((kinds & 1) != 0) {
    const double half_2 = 0.5 * static_cast<double>(n_side[1] - 1);
    for (Eigen::Index i = 0; i < 3; ++i) {
      auto& axis = shifted[static_cast<std::size_t>(i)];
      axis.resize(n);
      for (std::size_t m = 0; m < n; ++m) {
        const long c = nearest_index((coordinate(i, m) + b(i) - center[1](i)) / step + half_2);
        axis[m] = c < 0 || c >= n_side[1] ? -1 : c;
      }
    }
  }
  const auto n_2 = static_cast<std::size_t>(n_side[1]);
  // Both kinds in one pass over the cells. Each kind's list keeps its best kKeep once it has
  // reached 4 kKeep cells (nth_element; the lowest kept is then the cutoff no later cell below
  // enters by): the same best kKeep, in the same order once sorted, as the whole cube's, in
  // 64 kB a kind instead of 250 kB at the coarse stage (whose first touch took 1.8 ms of the
  // day's first search). `prune` false: every cell.
  // Equal scores (they occur, among planes) in the cells' order: the order std::partial_sort's
  // or std::nth_element's algorithm leaves them in is the library's, not the standard's, and
  // not the same for a pruned list and the whole cube.
  const auto higher = [](const Scored& x, const Scored& y) {
    return x.score > y.score || (x.score == y.score && x.cell < y.cell);
  };
  constexpr std::size_t kKeep = 1024;
  std::array<bool, 2> pruned{};
  const auto score_cells = [&](bool prune) {
    constexpr Scored none{-std::numeric_limits<double>::infinity(), 0};
    std::array<Scored, 2> cutoff = {none, none};
    pruned = {false, false};
    const auto keep = [&](std::size_t kind, double score, std::uint32_t index) {
      const Scored scored{score, index};
      if (pruned[kind] && !higher(scored, cutoff[kind])) return;
      std::vector<Scored>& list = scored_[kind];
      list.push_back(scored);
      if (prune && list.size() == 4 * kKeep) {
        std::nth_element(list.begin(), list.begin() + static_cast<std::ptrdiff_t>(kKeep - 1),
                         list.end(), higher);
        list.resize(kKeep);
        cutoff[kind] = list.back();
        pruned[kind] = true;
      }
    };
    for (auto& list : scored_) list.clear();
    std::size_t cell = 0;
    for (std::size_t ix = 0; ix < n; ++ix) {
      for (std::size_t iy = 0; iy < n; ++iy) {
        for (std::size_t iz = 0; iz < n; ++iz, ++cell) {
          const Eigen::Vector3d v1(coordinate(0, ix), coordinate(1, iy), coordinate(2, iz));
          const double length = v1.norm();
          // Nearer than a quarter metre the fringe is as slow as the trend.
          if (length < 0.25) continue;
          const double p1 = power_[0][cell];
          if (!std::isfinite(p1)) continue;
          const auto index = static_cast<std::uint32_t>(cell);
          if ((kinds & 1) != 0 && shifted[0][ix] >= 0 && shifted[1][iy] >= 0 &&
              shifted[2][iz] >= 0) {
            const double p2 = power_[1][(static_cast<std::size_t>(shifted[0][ix]) * n_2 +
                                         static_cast<std::size_t>(shifted[1][iy])) *
                                            n_2 +
                                        static_cast<std::size_t>(shifted[2][iz])];
            if (std::isfinite(p2)) keep(0, p1 + p2, index);
          }
          if ((kinds & 2) == 0) continue;
          const Eigen::Vector3d normal = -v1 / length;
          const double bn = b.dot(normal);
          if (0.5 * length - bn <= 0.0) continue;  // antenna 2 behind the plane
          double p2 = 0.0;
          if (lookup(1, v1 + 2.0 * bn * normal, p2) && std::isfinite(p2)) keep(1, p1 + p2, index);
        }
      }
    }
  };
  // Each kind's best in order of score: the first few hundred sorted (a peak's neighbours come
  // first), more only if those hold too few separate peaks; when a pruned list's best kKeep hold
  // too few, every cell is scored again and kept.
  std::vector<Candidate> best;
  for (const bool prune : {true, false}) {
    score_cells(prune);
    best.clear();
    bool enough = true;
    for (std::size_t kind = 0; kind < 2; ++kind) {
      if ((kinds & (1 << kind)) == 0) continue;
      std::vector<Scored>& list = scored_[kind];
      const std::size_t first = best.size();
      // Past its best kKeep a pruned list is not the cube's order (cells below a cutoff
      // dropped, others kept).
      const std::size_t usable = pruned[kind] ? kKeep : list.size();
      std::size_t sorted = 0;
      for (std::size_t k = 0; k < usable && best.size() - first < count; ++k) {
        if (k == sorted) {
          sorted = std::min(usable, std::max<std::size_t>(256, 4 * sorted));
          std::partial_sort(list.begin() + static_cast<std::ptrdiff_t>(k),
                            list.begin() + static_cast<std::ptrdiff_t>(sorted), list.end(), higher);
        }
        const std::size_t c = list[k].cell;
        const Eigen::Vector3d v1(coordinate(0, c / (n * n)), coordinate(1, c / n % n),
                                 coordinate(2, c % n));
        const Candidate candidate{
            true, list[k].score,
            kind == 0 ? Reflector{Reflector::Kind::point, v1 + fitted.antennas()[0], {0.0, 0.0}}
                      : Reflector{Reflector::Kind::plane, v1, {0.0, 0.0}}};
        bool separate = true;
        for (std::size_t j = first; j < best.size(); ++j)
          separate = separate &&
                     (best[j].reflector.vector - candidate.reflector.vector).norm() > 2.0 * step;
        if (separate) best.push_back(candidate);
      }
      enough = enough && (best.size() - first >= count || !pruned[kind]);
    }
    if (enough) break;
  }
  return best;
}

// The search for one more reflector in two stages: the segments' powers summed over the whole
// extent on the coarse grid (a pass's segment is coherent at that step, the whole sky would not
// be), then, around the `candidates` best points and best planes, the whole window coherently
// on a grid a fifth as fine; the strongest.
bool ReflectorFitter::discover(const ReflectorModel& fitted, std::size_t end,
                               Reflector& candidate) {
  // The samples: at most discovery_samples, spread, grouped by satellite pass in time order,
  // cut into segments.
  spread(end, config_.discovery_samples, selected_);
  // The matched filter's phasors are the previous search's samples' until it computes them anew.
  first_corner_.setConstant(std::numeric_limits<double>::quiet_NaN());
  turn_step_ = std::numeric_limits<double>::quiet_NaN();
  std::stable_sort(selected_.begin(), selected_.end(), [&](std::size_t x, std::size_t y) {
    const Sample& a = ordered_[x];
    const Sample& b = ordered_[y];
    return a.prn != b.prn ? a.prn < b.prn : a.pass < b.pass;
  });
  std::vector<std::size_t> segments{0};
  for (std::size_t q = 1; q < selected_.size(); ++q) {
    const Sample& a = ordered_[selected_[q - 1]];
    const Sample& b = ordered_[selected_[q]];
    if (a.prn != b.prn || a.pass != b.pass ||
        q - segments.back() >= static_cast<std::size_t>(config_.segment_samples))
      segments.push_back(q);
  }
  segments.push_back(selected_.size());
  for (std::size_t a = 0; a < 2; ++a) residual_[a].resize(selected_.size());
  for (std::size_t q = 0; q < selected_.size(); ++q) {
    const Sample& s = ordered_[selected_[q]];
    const auto w = fitted.reflections(s.s);
    const double weight = std::exp(-fitted.gamma() * s.s.z());
    for (std::size_t a = 0; a < 2; ++a)
      residual_[a][q] = weight * (s.y[a] - fitted.trend(a, s.s.z()) - log_amplitude(w[a]));
  }
  const int coarse = 2 * static_cast<int>(std::lround(config_.extent_m / config_.grid_step_m)) + 1;
  for (std::size_t a = 0; a < 2; ++a)
    matched_filter(a, Eigen::Vector3d::Zero(), config_.grid_step_m, coarse, segments, power_[a]);
  const std::vector<Candidate> coarse_best = best_candidates(
      fitted, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, config_.grid_step_m,
      {coarse, coarse}, 3, static_cast<std::size_t>(config_.candidates));
  // The fine stage: ±1.6 coarse steps at a fifth of one, coherent over the window; antenna 2's
  // cube centred where the candidate puts it: a point's d_2 is d_1 + b, antenna 1's cube
  // shifted, a plane's is not d_1 shifted, so its cube is a little larger.
  // A fifth of the coarse step (5 cm) is about a quarter of the wavelength: the candidate is
  // within half of it of the peak, inside the simplex's first step (λ/4) that refines it.
  const std::vector<std::size_t> whole{0, selected_.size()};
  const double step = 0.2 * config_.grid_step_m;
  const int fine = 17;
  const Eigen::Vector3d b = fitted.antennas()[0] - fitted.antennas()[1];
  Candidate best;
  for (const Candidate& c : coarse_best) {
    const bool point = c.reflector.kind == Reflector::Kind::point;
    std::array<Eigen::Vector3d, 2> center;
    if (point) {
      center = {c.reflector.vector - fitted.antennas()[0],
                c.reflector.vector - fitted.antennas()[1]};
    } else {
      const Eigen::Vector3d normal = -c.reflector.vector.normalized();
      center = {c.reflector.vector, c.reflector.vector + 2.0 * b.dot(normal) * normal};
    }
    const std::array<int, 2> sides = {fine, point ? fine : fine + 4};
    for (std::size_t a = 0; a < 2; ++a)
      matched_filter(a, center[a], step, sides[a], whole, power_[a]);
    const auto f = best_candidates(fitted, center, step, sides, point ? 1 : 2, 1);
    if (!f.empty() && f.front().score > best.score) best = f.front();
  }
  if (!best.found) return false;
  candidate = best.reflector;
  return true;
}

// The simplex's objective is solve()'s sum of squares with one reflector's position varied, on
// at most refine_samples of the training window (spread: 150 least squares over the
// whole window were a third of a fit's time).
// The other reflectors' columns and the trend's do not change between its evaluations, so their
// rows and their block of the normal equations are formed once, and each evaluation forms only
// the varied reflector's two columns against them: one basis per sample and antenna instead of
// one per reflector, and 2 (2r + 4) products instead of the whole (2r + 6)² update.
void ReflectorFitter::refine(std::vector<Reflector>& reflectors, std::size_t index,
                             std::size_t end) {
  const std::size_t r = reflectors.size();
  const std::size_t held = 2 * (r - 1) + 6;
  const auto h = static_cast<Eigen::Index>(held);
  const double gamma = prototype_.gamma();
  std::vector<ReflectorGeometry> others;
  for (std::size_t i = 0; i < r; ++i)
    if (i != index) others.push_back(prototype_.geometry(reflectors[i]));
  spread(end, config_.refine_samples, refine_index_);
  const std::size_t used = refine_index_.size();
  held_rows_.assign(2 * used * held, 0.0);
  point_weight_.resize(used);
  Eigen::MatrixXd held_normal = Eigen::MatrixXd::Zero(h, h);
  Eigen::VectorXd held_right = Eigen::VectorXd::Zero(h);
  double yy = 0.0;
  for (std::size_t k = 0; k < used; ++k)
    point_weight_[k] = std::exp(-gamma * ordered_[refine_index_[k]].s.z());
  // The bases of geometry[0 … n − 1] at the used samples, a batch at a time, in order: sample
  // k's are computed with the batch k starts.
  const auto bases_at = [&](const ReflectorGeometry* geometry, std::size_t n,
                            std::size_t k) -> const BasisBatch::Bases& {
    const std::size_t chunk = k % BasisBatch::kDirections;
    if (chunk == 0) {
      batch_.compute(
          geometry, n, gamma, std::min(BasisBatch::kDirections, used - k),
          [&](std::size_t j) -> const Eigen::Vector3d& { return ordered_[refine_index_[k + j]].s; },
          [&](std::size_t j) { return point_weight_[k + j]; });
    }
    return batch_[chunk];
  };
  for (std::size_t k = 0; k < used; ++k) {
    const Sample& s = ordered_[refine_index_[k]];
    const double u = 1.0 - s.s.z();
    const BasisBatch::Bases& bases = bases_at(others.data(), others.size(), k);
    for (std::size_t i = 0; i < others.size(); ++i) {
      const auto& b = bases[i];
      for (std::size_t a = 0; a < 2; ++a) {
        double* row = held_rows_.data() + (2 * k + a) * held;
        row[2 * i] = b[a].real();
        row[2 * i + 1] = -b[a].imag();
      }
    }
    for (std::size_t a = 0; a < 2; ++a) {
      double* row = held_rows_.data() + (2 * k + a) * held;
      const std::size_t t = 2 * (r - 1) + 3 * a;
      row[t] = 1.0;
      row[t + 1] = u;
      row[t + 2] = u * u;
      const Eigen::Map<const Eigen::VectorXd> x(row, h);
      held_normal.selfadjointView<Eigen::Lower>().rankUpdate(x);
      held_right += x * s.y[a];
      yy += s.y[a] * s.y[a];
    }
  }
  held_normal.triangularView<Eigen::Upper>() = held_normal.transpose();
  const Eigen::Index m = h + 2;
  Eigen::MatrixXd normal(m, m);
  Eigen::VectorXd right(m);
  normal.topLeftCorner(h, h) = held_normal;
  right.head(h) = held_right;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(m);
  std::vector<double> cross(2 * held);
  Reflector trial = reflectors[index];
  const auto objective = [&](const Eigen::Vector3d& v) {
    trial.vector = v;
    const ReflectorGeometry g = prototype_.geometry(trial);
    if (!g.valid) return std::numeric_limits<double>::infinity();
    std::fill(cross.begin(), cross.end(), 0.0);
    double c00 = 0.0, c01 = 0.0, c11 = 0.0, r0 = 0.0, r1 = 0.0;
    for (std::size_t k = 0; k < used; ++k) {
      const Sample& s = ordered_[refine_index_[k]];
      const auto& bases = bases_at(&g, 1, k)[0];
      for (std::size_t a = 0; a < 2; ++a) {
        const double u0 = bases[a].real(), u1 = -bases[a].imag();
        if (u0 == 0.0 && u1 == 0.0) continue;  // a plane the satellite is behind
        const double* row = held_rows_.data() + (2 * k + a) * held;
        for (std::size_t c = 0; c < held; ++c) {
          cross[c] += row[c] * u0;
          cross[held + c] += row[c] * u1;
        }
        c00 += u0 * u0;
        c01 += u0 * u1;
        c11 += u1 * u1;
        r0 += u0 * s.y[a];
        r1 += u1 * s.y[a];
      }
    }
    for (std::size_t c = 0; c < held; ++c) {
      const auto cc = static_cast<Eigen::Index>(c);
      normal(h, cc) = normal(cc, h) = cross[c];
      normal(h + 1, cc) = normal(cc, h + 1) = cross[held + c];
    }
    normal(h, h) = c00;
    normal(h, h + 1) = normal(h + 1, h) = c01;
    normal(h + 1, h + 1) = c11;
    right(h) = r0;
    right(h + 1) = r1;
    ldlt.compute(normal);
    // As in solve(): near-singular systems are rejected.
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12))
      return std::numeric_limits<double>::infinity();
    const Eigen::VectorXd c = ldlt.solve(right);
    if (!c.allFinite()) return std::numeric_limits<double>::infinity();
    const double out = std::max(0.0, yy - c.dot(right));
    return out;
  };
  reflectors[index].vector =
      nelder_mead(objective, reflectors[index].vector, 0.25 * kL1WavelengthM, 150, 2e-3);
}

ReflectorFitReport ReflectorFitter::fit(double t_s, ReflectorModel& model) {
  ReflectorFitReport report;
  report.t_s = t_s;
  holdout_begin_ = holdout_end_ = 0;
  ordered_.clear();
  each_sample([&](const Sample& s) {
    if (s.t_s >= t_s - config_.window_s) ordered_.push_back(s);
  });
  std::sort(ordered_.begin(), ordered_.end(),
            [](const Sample& a, const Sample& b) { return a.t_s < b.t_s; });
  report.samples = static_cast<int>(ordered_.size());
  // At most fit_samples of the window, spread, in time order (the indices increase: kept in
  // place).
  if (ordered_.size() > static_cast<std::size_t>(config_.fit_samples)) {
    spread(ordered_.size(), config_.fit_samples, thinned_);
    for (std::size_t k = 0; k < thinned_.size(); ++k) ordered_[k] = ordered_[thinned_[k]];
    ordered_.resize(thinned_.size());
  }
  const std::size_t total = ordered_.size();
  if (total < static_cast<std::size_t>(kMinFitSamples)) return report;  // thinned or not
  const auto split =
      static_cast<std::size_t>(static_cast<double>(total) * (1.0 - config_.holdout_share));
  if (split >= total) return report;
  holdout_begin_ = split;
  holdout_end_ = total;

  // The trend alone: the variance the reflectors are to explain, in training and held out.
  ReflectorModel trend_only = prototype_;
  std::array<Eigen::Vector3d, 2> trend{};
  double rss_trend = 0.0;
  if (!solve({}, 0, split, nullptr, &trend, &rss_trend) || !(rss_trend > 0.0)) return report;
  trend_only.set({}, trend);
  const double validation_trend = sum_of_squares(trend_only, split, total);

  // Warm start from the published model's geometry, each reflector refined with the others.
  std::vector<Reflector> reflectors = model.reflectors();
  for (std::size_t i = 0; i < reflectors.size(); ++i) refine(reflectors, i, split);
  // Nested models, each with one more reflector, and their held-out scores.
  std::vector<std::vector<Reflector>> nested;
  std::vector<std::array<Eigen::Vector3d, 2>> nested_trend;
  std::vector<double> nested_training;
  double rss = rss_trend;
  std::vector<Reflector> fitted_coefficients;
  {
    std::vector<Reflector> prefix;
    for (const Reflector& r : reflectors) {
      prefix.push_back(r);
      double prefix_rss = 0.0;
      if (!solve(prefix, 0, split, &fitted_coefficients, &trend, &prefix_rss)) {
        prefix.pop_back();
        break;
      }
      nested.push_back(fitted_coefficients);
      nested_trend.push_back(trend);
      nested_training.push_back(prefix_rss);
      rss = prefix_rss;
    }
    reflectors = prefix;
  }
  // The search for more, unless the last one found nothing with as many reflectors (at least
  // one: with none, a model that explains nothing cannot show what it lacks) and the model
  // explains as much now: a reflector that appeared since, or that only the sky of this window
  // shows, explaining a share v of the de-trended variance, would lower the model's share S by
  // S v, so it is searched for again when v > search_margin (min_gain, by default, the least a
  // search keeps). However long ago the last search was: a search again once the window has
  // renewed (at LEO the full fit after the checks in a row, every 13 h) finds nothing in any of
  // 20 seeds × 24 h of the three SNR scenarios, and every run's metrics are the same bits
  // without it (measured with the coarse grid at 0.15 m).
  const bool search = !(config_.search_margin >= 0.0 && searched_none_ &&
                        searched_reflectors_ > 0 && reflectors.size() == searched_reflectors_ &&
                        1.0 - rss / rss_trend >= searched_share_ * (1.0 - config_.search_margin));
  searched_none_ = searched_none_ && !search;
  while (search && static_cast<int>(reflectors.size()) < config_.max_reflectors) {
    report.searched = true;
    ReflectorModel current = prototype_;
    current.set(nested.empty() ? std::vector<Reflector>{} : nested.back(),
                nested.empty() ? trend_only.trend() : nested_trend.back());
    Reflector candidate;
    double next_rss = 0.0;
    bool kept = discover(current, split, candidate);
    if (kept) {
      reflectors.push_back(candidate);
      refine(reflectors, reflectors.size() - 1, split);
      kept = solve(reflectors, 0, split, &fitted_coefficients, &trend, &next_rss) &&
             rss - next_rss >= config_.min_gain * rss_trend;
      if (!kept) reflectors.pop_back();
    }
    if (!kept) {
      searched_none_ = true;
      searched_reflectors_ = reflectors.size();
      searched_share_ = 1.0 - rss / rss_trend;
      break;
    }
    rss = next_rss;
    nested.push_back(fitted_coefficients);
    nested_trend.push_back(trend);
    nested_training.push_back(next_rss);
  }
  // The publish gate: the nested model that explains most of the held-out C/N0.
  std::size_t chosen = nested.size();
  double best = 0.0;
  for (std::size_t k = 0; k < nested.size(); ++k) {
    bool bounded = true;
    for (const Reflector& r : nested[k])
      bounded = bounded && std::abs(r.coefficient) <= config_.max_coefficient;
    if (!bounded) continue;
    ReflectorModel candidate = prototype_;
    candidate.set(nested[k], nested_trend[k]);
    const double explained = 1.0 - sum_of_squares(candidate, split, total) / validation_trend;
    if (explained > best) {
      best = explained;
      chosen = k;
    }
  }
  report.validation_explained = best;
  // Not published: the model in use is retracted when it no longer explains the held-out part.
  const auto held_out_share = [&](const ReflectorModel& m) {
    return validation_trend > 0.0 ? 1.0 - sum_of_squares(m, split, total) / validation_trend : 0.0;
  };
  const auto keep_or_retract = [&]() {
    if (!model.empty() && !(held_out_share(model) >= config_.min_validation))
      model.set({}, trend_only.trend());
  };
  if (chosen == nested.size() || !(best >= config_.min_validation)) {
    if (chosen < nested.size()) {
      report.reflectors = static_cast<int>(chosen + 1);
      report.training_explained = 1.0 - nested_training[chosen] / rss_trend;
    }
    keep_or_retract();
    return report;
  }
  report.reflectors = static_cast<int>(chosen + 1);
  report.training_explained = 1.0 - nested_training[chosen] / rss_trend;
  // The chosen geometry with its coefficients from the fit's samples (the held-out ones
  // included), refined on the exact model where that lowers their sum of squares; published when no
  // coefficient is out of bounds and the result still explains the held-out share.
  std::vector<Reflector> geometry(nested[chosen].begin(), nested[chosen].end());
  std::array<Eigen::Vector3d, 2> whole_trend{};
  if (!solve(geometry, 0, total, &fitted_coefficients, &whole_trend, nullptr)) {
    keep_or_retract();
    return report;
  }
  ReflectorModel next = prototype_;
  next.set(fitted_coefficients, whole_trend);
  {
    std::vector<Reflector> polished = fitted_coefficients;
    std::array<Eigen::Vector3d, 2> polished_trend = whole_trend;
    ReflectorModel exact = prototype_;
    if (polish(polished, polished_trend, total, 3)) {
      exact.set(polished, polished_trend);
      if (sum_of_squares(exact, 0, total) < sum_of_squares(next, 0, total)) next = exact;
    }
  }
  bool bounded = true;
  for (const Reflector& r : next.reflectors())
    bounded = bounded && std::abs(r.coefficient) <= config_.max_coefficient;
  if (!bounded || !(held_out_share(next) >= config_.min_validation)) {
    keep_or_retract();
    return report;
  }
  model = next;
  report.published = true;
  return report;
}

// ---------------------------------------------------------------------------------------------

double AngleTracker::update(double t_s, double angle_rad) {
  const double dt = t_s - t_s_;
  if (!started_ || !(memory_s_ > 0.0) || !(dt > 0.0) || dt > 10.0 * memory_s_) {
    started_ = true;
    t_s_ = t_s;
    angle_ = angle_rad;
    rate_ = 0.0;
    return angle_;
  }
  if (dt != zeta_dt_) {  // the same interval every epoch, mostly
    zeta_dt_ = dt;
    zeta_ = std::exp(-dt / memory_s_);
  }
  const double zeta = zeta_;
  const double predicted = angle_ + rate_ * dt;
  // Within ±π, std::remainder returns its argument (exactly: the nearest multiple of 2π is 0,
  // a tie at π going to the even one, 0); glibc's sets and restores the floating-point
  // environment on every call.
  const double change = angle_rad - predicted;
  const double residual = std::abs(change) <= std::numbers::pi
                              ? change
                              : std::remainder(change, 2.0 * std::numbers::pi);
  angle_ = predicted + (1.0 - zeta * zeta) * residual;
  rate_ += (1.0 - zeta) * (1.0 - zeta) * residual / dt;
  t_s_ = t_s;
  return angle_;
}

double AngleTracker::predict(double t_s, double fallback) const {
  const double dt = t_s - t_s_;
  if (!started_ || !(memory_s_ > 0.0) || dt < 0.0 || dt > 10.0 * memory_s_) return fallback;
  return angle_ + rate_ * dt;
}

// ---------------------------------------------------------------------------------------------

ReflectorCompensator::ReflectorCompensator(const ReflectorModelConfig& config,
                                           const Eigen::Vector3d& baseline_body)
    : config_(config),
      model_(baseline_body, config.gain_roll_off_db),
      fitter_(config, model_),
      gates_(kPrnSlots),
      gate_floor_(std::pow(config.gate_floor_db * kLnAmplitudePerDb, 2)) {
  fits_.reserve(64);
}

// A scheduled refit replaced by a check of the model in use on the samples since the last fit
// or check (a held-out test of its own: none of them was fitted; at least as many as a fit
// needs): the model kept when it explains them as well as its fit's held-out samples, less the
// margin, and at least `min_validation`. (A published model's coefficients were refitted on the
// fit's samples, the held-out ones included, so that reference is an in-sample share: checks
// fail sooner, not later.) Only after a fit on a full window: the fits before it, on fewer
// samples, may not yet have found or validated every reflector that more of the sky would show.
// A refit with fewer than max_reflectors searches the ±extent_m cube for one more (the matched
// filter; not while a search found none and the model explains as much: search_margin); a
// check evaluates the model once per sample, on at most fit_samples of them.
// A fit's or check's report, with the model in use after it, into the list.
void ReflectorCompensator::record(ReflectorFitReport report) {
  const auto& r = model_.reflectors();
  report.model_reflectors = static_cast<int>(std::min(r.size(), report.model.size()));
  std::copy_n(r.begin(), report.model_reflectors, report.model.begin());
  fits_.push_back(report);
}

bool ReflectorCompensator::confirm(double t_s) {
  if (model_.empty() || confirmations_ >= config_.max_confirmations ||
      last_fit_s_ - start_s_ < config_.window_s || !std::isfinite(reference_explained_))
    return false;
  ReflectorFitReport report;
  report.t_s = t_s;
  report.validation_explained = fitter_.explained_after(model_, last_check_s_, &report.samples);
  if (report.samples < kMinFitSamples ||
      !(report.validation_explained >=
        std::max(reference_explained_ - config_.confirm_margin, config_.min_validation)))
    return false;
  report.confirmed = true;
  report.reflectors = static_cast<int>(model_.reflectors().size());
  record(report);
  ++confirmations_;
  last_check_s_ = t_s;
  return true;
}

int ReflectorCompensator::update(double t_s, const GpsMeasurements& gps,
                                 const std::array<Eigen::Vector3d, kMaxTrackedSatellites>& s_body,
                                 const std::array<bool, kMaxTrackedSatellites>& used,
                                 std::array<ReflectorPrediction, kMaxTrackedSatellites>& out) {
  if (!started_) {
    started_ = true;
    // Fits at first_fit_s × 1, 2, 4, … from the start, then every refit_interval_s.
    start_s_ = t_s;
    next_fit_s_ = t_s + config_.first_fit_s;
    interval_s_ = 0.5 * config_.first_fit_s;
  }
  if (t_s >= next_fit_s_ && !confirm(t_s)) {
    // On the samples before this epoch; its corrections are the first to use the result. The
    // satellites' gates carry on: the new model passed the held-out gate, and closing every
    // gate at each refit would stop the corrections for a time constant every two hours.
    // (A model that fits both antennas' C/N0 with the phase of the wrong sign would need its
    // mirror at both antennas at once, which a shared coefficient does not give.)
    record(fitter_.fit(t_s, model_));
    confirmations_ = 0;
    last_fit_s_ = last_check_s_ = t_s;
    // What the model in use explains of the fit's held-out samples, with its own trend: the
    // share the checks that may replace the next refits hold it to.
    reference_explained_ = model_.empty() ? std::numeric_limits<double>::quiet_NaN()
                                          : fitter_.held_out_explained(model_);
  }
  if (t_s >= next_fit_s_) {  // a fit or a check done
    interval_s_ = std::min(2.0 * interval_s_, config_.refit_interval_s);
    while (next_fit_s_ <= t_s) next_fit_s_ += interval_s_;
  }
  // Every satellite's reflections at once (the bases in one batch).
  if (!model_.empty()) {
    model_.reflections(
        static_cast<std::size_t>(gps.count),
        [&](std::size_t k) -> const Eigen::Vector3d& { return s_body[k]; }, batch_, w_.data());
  }
  // Three passes over the satellites, so that the logarithms and the gates' divisions of
  // different satellites are not one chain: each satellite's sample, gate interval, powers and
  // C/N0 deviation; the logarithms; the gates, and the products whose arguments are the
  // corrections. A gate is read in the first pass and written in the third: one observation a
  // PRN an epoch, as the receiver model (a channel a PRN) and the RINEX reader (which refuses a
  // satellite twice in an epoch) give.
  std::size_t gated = 0;
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const GpsObservation& o = gps.observations[jj];
    const std::array<double, 2> y = {o.cn0_dbhz[0] * kLnAmplitudePerDb,
                                     o.cn0_dbhz[1] * kLnAmplitudePerDb};
    const Eigen::Vector3d& s = s_body[jj];
    fitter_.add(t_s, o.prn, o.pass, s, y);
    ReflectorPrediction& p = out[jj];
    p = ReflectorPrediction{};
    if (model_.empty() || o.prn < 0 || static_cast<std::size_t>(o.prn) >= kPrnSlots) continue;
    Gate& g = gates_[static_cast<std::size_t>(o.prn)];
    if (!g.tracking || g.pass != o.pass || t_s - g.last_t_s > 10.0 * config_.decimation_s) {
      g = Gate{};
      g.tracking = true;
      g.pass = o.pass;
      g.last_t_s = t_s;
    }
    const auto& w = w_[jj];
    const std::array<double, 2> power = {std::norm(1.0 + w[0]), std::norm(1.0 + w[1])};
    // Near a composite's null the model (and the receiver's tracking) is least to be trusted.
    constexpr double null_power = kNullAmplitude * kNullAmplitude;
    p.modelled = true;
    if (!(power[0] > null_power && power[1] > null_power)) continue;
    // From zero: the share grows with the evidence, (1 − e^{−t/τ}) of the powers against the
    // constant floor, so a pass's gate opens once its C/N0 has borne the prediction out.
    const double dt = g.samples == 0 ? 1.0 : std::max(t_s - g.last_t_s, 0.0);
    if (dt != weight_dt_) {  // the same interval for every satellite, most epochs
      weight_dt_ = dt;
      weight_ = -std::expm1(-dt / config_.gate_time_constant_s);
    }
    Gated& e = gated_[gated++];
    e.index = jj;
    e.weight = weight_;
    for (std::size_t a = 0; a < 2; ++a) {
      p.deviation[a] = y[a] - model_.trend(a, s.z());
      e.power[a] = power[a];
    }
  }
  for (std::size_t m = 0; m < gated; ++m) {
    ReflectorPrediction& p = out[gated_[m].index];
    for (std::size_t a = 0; a < 2; ++a) p.model[a] = 0.5 * std::log(gated_[m].power[a]);
  }
  int corrected = 0;
  for (std::size_t m = 0; m < gated; ++m) {
    const std::size_t jj = gated_[m].index;
    const GpsObservation& o = gps.observations[jj];
    ReflectorPrediction& p = out[jj];
    Gate& g = gates_[static_cast<std::size_t>(o.prn)];
    const double weight = gated_[m].weight;
    // Both antennas' powers together: a model wrong at one antenna leaves its residual there.
    // (The smaller of the two antennas' shares closed the facility's gates on 11 % of the
    // observations, against 3 %, for 50 % of the multipath removed against 60 %; seed 1, 24 h.)
    for (std::size_t a = 0; a < 2; ++a) {
      const double deviation = p.deviation[a];
      const double reflected = p.model[a];  // ln|1 + w|, above the null
      g.raw[a] += weight * (deviation * deviation - g.raw[a]);
      g.residual[a] += weight * ((deviation - reflected) * (deviation - reflected) - g.residual[a]);
      g.predicted[a] += weight * (reflected * reflected - g.predicted[a]);
    }
    const double share = (g.raw[0] + g.raw[1] - g.residual[0] - g.residual[1]) /
                         (g.predicted[0] + g.predicted[1] + 2.0 * gate_floor_);
    g.last_t_s = t_s;
    ++g.samples;
    p.gate_explained = share;
    p.abstained =
        g.samples < config_.gate_min_samples || !(p.gate_explained >= config_.gate_min_explained);
    if (p.abstained || !used[jj]) continue;
    // The differential phase error of z_a = 1 + w_a: arg(z_1 z̄_2), below for all at once.
    const std::complex<double> product = (1.0 + w_[jj][0]) * std::conj(1.0 + w_[jj][1]);
    const auto c = static_cast<std::size_t>(corrected);
    product_re_[c] = product.real();
    product_im_[c] = product.imag();
    corrected_index_[c] = jj;
    ++corrected;
  }
  const auto count = static_cast<std::size_t>(corrected);
  arguments(product_im_.data(), product_re_.data(), argument_.data(), count);
  for (std::size_t c = 0; c < count; ++c)
    out[corrected_index_[c]].correction_cycles = argument_[c] / (2.0 * std::numbers::pi);
  return corrected;
}

}  // namespace gpsatt
