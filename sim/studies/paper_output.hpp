// gpsatt paper's tables as shown: text for the terminal, report.md, paper.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/studies/paper.hpp"
#include "sim/studies/paper_entry.hpp"

namespace gpsatt::paper {

std::string text_tables(const std::vector<Table>& tables);
std::string markdown(const std::vector<Table>& tables, const PaperOptions& o, double wall_s);
nlohmann::ordered_json json_tables(const std::vector<Table>& tables, const PaperOptions& o);

}  // namespace gpsatt::paper
