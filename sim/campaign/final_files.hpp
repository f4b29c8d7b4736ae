// A campaign's final files, made from its complete journal alone.
#pragma once

#include <filesystem>
#include <string>

#include "sim/campaign/definition.hpp"
#include "sim/campaign/journal.hpp"

namespace gpsatt::campaign {

// runs.csv, summary.json and failures.csv from a complete journal, sorted by run index; returns
// the table printed.
std::string write_final_files(const Definition& d, const Journal& journal,
                              const std::filesystem::path& folder);
// A CSV field, quoted where it must be.
std::string csv_field(const std::string& text);

}  // namespace gpsatt::campaign
