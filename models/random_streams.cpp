#include "models/random_streams.hpp"

#include <cmath>
#include <numbers>

namespace gpsatt {
namespace {

constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t hash = 0xCBF29CE484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001B3ULL;
  }
  return hash;
}

}  // namespace

std::uint64_t derive_stream_seed(StreamKey key, std::string_view source) {
  std::uint64_t h = splitmix64(key.seed);
  h = splitmix64(h ^ key.run_index);
  return splitmix64(h ^ fnv1a64(source));
}

RandomStream::RandomStream(StreamKey key, std::string_view source)
    : engine_(derive_stream_seed(key, source)) {}

const RandomStream::Ziggurat& RandomStream::ziggurat() {
  // Built once, immutable afterwards (a function-local static: thread-safe initialisation).
  static const Ziggurat table = [] {
    Ziggurat z;
    constexpr std::size_t n = Ziggurat::kLayers;
    const double r = Ziggurat::kR;
    const auto f = [](double x) { return std::exp(-0.5 * x * x); };
    // The area of each layer: the base rectangle R f(R) plus the tail ∫_R^∞ f.
    const double v =
        r * f(r) + std::sqrt(std::numbers::pi / 2.0) * std::erfc(r / std::numbers::sqrt2);
    z.x[0] = v / f(r);
    z.x[1] = r;
    for (std::size_t k = 1; k + 1 < n; ++k) {
      z.x[k + 1] = std::sqrt(-2.0 * std::log(f(z.x[k]) + v / z.x[k]));
    }
    z.x[n] = 0.0;
    for (std::size_t k = 0; k <= n; ++k) z.f[k] = f(z.x[k]);
    return z;
  }();
  return table;
}

double RandomStream::normal_edge(std::size_t layer, double x, bool negative) {
  const Ziggurat& z = *zig_;
  for (;;) {
    if (layer == 0) {
      // The tail beyond R (Marsaglia 1964): x = R + a with a = −ln(u1)/R, accepted when
      // −2 ln(u2) > a². 1 − u keeps the logarithms finite.
      double a, b;
      do {
        a = -std::log(1.0 - uniform()) / Ziggurat::kR;
        b = -std::log(1.0 - uniform());
      } while (2.0 * b < a * a);
      x = Ziggurat::kR + a;
      return negative ? -x : x;
    }
    // The wedge between the layer's core and its full width: accept under the curve.
    if (z.f[layer] + uniform() * (z.f[layer + 1] - z.f[layer]) < std::exp(-0.5 * x * x)) {
      return negative ? -x : x;
    }
    // Rejected: a new draw from the start.
    const std::uint64_t r = engine_();
    layer = r & 0xFF;
    negative = (r & 0x100) != 0;
    x = unit(r) * z.x[layer];
    if (x < z.x[layer + 1]) return negative ? -x : x;
  }
}

}  // namespace gpsatt
