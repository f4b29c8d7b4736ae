// The scenario's keys, declared once (sim/io/key_table.hpp): the loader takes every default,
// range and choice from this table, `gpsatt keys` prints it (scenarios/REFERENCE.md), and
// `gpsatt tune` writes tuned.yaml with its key names and units.
#pragma once

#include <string>
#include <vector>

#include "estimators/attitude_filters.hpp"
#include "sim/io/key_table.hpp"

namespace gpsatt {

const KeyTable& scenario_keys();

// The key of a filter type's tunable process noise (estimators[].process_noise_std_deg for
// the kinematic filters, estimators[].process_noise_std_nm for the dynamical ones); its scale
// turns the key's unit into AttitudeFilterConfig's.
const KeySpec& process_noise_key(FilterType type);

// The GPS sections' groups of the table (keys_gps.cpp).
std::vector<KeyGroup> gps_key_groups();

// The reference as scenarios/REFERENCE.md holds it.
std::string scenario_reference_markdown();

}  // namespace gpsatt
