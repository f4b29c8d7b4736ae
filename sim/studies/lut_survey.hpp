// The look-up table's survey: the simulated survey day(s) at the known attitude, or recorded
// runs, cut into satellite passes and built into tables (estimators/lut_builder.hpp).
#pragma once

#include <string>
#include <vector>

#include "estimators/multipath_table.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/studies/lut.hpp"

namespace gpsatt::lut {

inline constexpr double kDaySeconds = 86400.0;

// The command's scenario with its overrides and `extra` after them.
LoadedScenario load(const LutCommandOptions& o, const std::vector<std::string>& extra);
// Refuses a scenario a table cannot be applied in: no GPS chain, a 3-D solution.
void require_table_scenario(const Scenario& s, const std::string& path);
// Refuses a scenario that cannot survey: the above, or the attitude unknown to the software.
void require_survey_scenario(const Scenario& s, const std::string& path);

struct BuiltTables {
  std::vector<double> cells;
  std::vector<MultipathTable> tables;
  long samples = 0, passes = 0, dropped = 0;
};

// The tables of each cell size from the survey the options ask for (simulated, or --from runs).
BuiltTables build_tables(const LutCommandOptions& o, const LoadedScenario& base,
                         const std::vector<double>& cells);

}  // namespace gpsatt::lut
