// Reading the attitude filters of a scenario: raw_attitude and estimators.
#pragma once

#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

// Reads `raw_attitude` and `estimators` from the top-level map, after the spacecraft and the
// GPS sections (the raw attitude's default source and the filters' inertia depend on them).
void read_estimators(MapReader& top, Scenario& s);

}  // namespace gpsatt
