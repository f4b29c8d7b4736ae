// The tables of gpsatt paper, each from the files its studies wrote under `out`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "sim/studies/paper_entry.hpp"

namespace gpsatt::paper {

// The differential phase and the LS attitude (the paper's Figs. 2, 10, 11, 12).
Table phase_table(const std::filesystem::path& out, const std::string& span,
                  const std::string& seed);
// The look-up table (the paper's Figs. 13, 14).
Table lut_table(const std::filesystem::path& out, const std::string& span, const std::string& seed);
// The simple and multipath filters, kinematic or dynamical.
Table filter_table(const std::filesystem::path& out, bool dynamical, std::int64_t runs,
                   const std::string& span, const std::string& seed);
// SNR compensation (the paper's Figs. 16, 17).
Table snr_table(const std::filesystem::path& out, const std::string& span, const std::string& seed);
// The inertia-mismatch sweep.
Table inertia_table(const std::filesystem::path& out, std::int64_t runs);

}  // namespace gpsatt::paper
