// An enum's names, written once as a table beside the enum: to_string reads it, and the
// scenario loader takes its choices (and their order in messages) from it.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace gpsatt {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E, std::size_t N>
constexpr const char* name_of(const std::array<EnumName<E>, N>& names, E value) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

}  // namespace gpsatt
