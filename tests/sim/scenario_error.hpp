// The message a scenario's text (with its --set) is refused with, or "no error".
#pragma once

#include <string>
#include <vector>

#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt::test {

inline std::string error_of(const std::string& yaml,
                            const std::vector<std::string>& overrides = {}) {
  try {
    load_scenario_text(yaml, "s.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace gpsatt::test
