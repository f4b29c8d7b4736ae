// Independent random streams, one per (scenario seed, run index, source name).
//
// Each stochastic source owns its stream, so adding a source never changes the draws of the
// others, and a run is reproduced by its seed alone whatever the thread or process count.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string_view>

namespace gpsatt {

struct StreamKey {
  std::uint64_t seed = 0;
  std::uint64_t run_index = 0;
};

// Seed of the stream for `source`: SplitMix64 finalisers over the seed, the run index and a
// 64-bit FNV-1a hash of the name (a fixed, documented mix, independent of std::hash).
std::uint64_t derive_stream_seed(StreamKey key, std::string_view source);

class RandomStream {
 public:
  RandomStream(StreamKey key, std::string_view source);

  // Standard normal draw, by the ziggurat method of Marsaglia and Tsang (2000) with 256
  // layers. Written here rather than std::normal_distribution for two reasons: the standard
  // leaves that distribution's algorithm to the library (libstdc++ and libc++ give different
  // draws), and a run must replay bit for bit from its scenario alone; and the polar method
  // behind it costs a logarithm per pair, the largest single cost of a GPS epoch, where the
  // ziggurat's fast path (98.8 % of draws) is one engine call, a multiply and a compare.
  double normal() {
    const std::uint64_t r = engine_();
    const std::size_t layer = r & 0xFF;
    const double x = unit(r) * zig_->x[layer];
    if (x < zig_->x[layer + 1]) return (r & 0x100) != 0 ? -x : x;
    return normal_edge(layer, x, (r & 0x100) != 0);
  }
  // Uniform on [0, 1): the top 53 bits of one engine draw.
  double uniform() { return unit(engine_()); }

  // The ziggurat's layers: x[0] = V / f(R) (the base layer with the tail, as wide as its
  // area over its height), x[1] = R, f(x[k+1]) = f(x[k]) + V / x[k], x[256] = 0, for
  // f(x) = exp(−x²/2); every layer has the same area V.
  struct Ziggurat {
    static constexpr std::size_t kLayers = 256;
    static constexpr double kR = 3.6541528853610088;  // where the tail starts
    std::array<double, kLayers + 1> x{};
    std::array<double, kLayers + 1> f{};  // f(x[k])
  };
  static const Ziggurat& ziggurat();

 private:
  static double unit(std::uint64_t r) { return static_cast<double>(r >> 11) * 0x1.0p-53; }
  // The rare draws outside a layer's core: the tail beyond R (layer 0) or a wedge.
  double normal_edge(std::size_t layer, double x, bool negative);

  std::mt19937_64 engine_;
  const Ziggurat* zig_ = &ziggurat();
};

}  // namespace gpsatt
