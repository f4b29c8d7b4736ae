#include "models/random_streams.hpp"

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

}  // namespace gpsatt
