// SPDX-License-Identifier: GPL-2.0-or-later
//
// Command-line helpers shared by soil-blade and soil-tool.
#pragma once

#include <string>

namespace soil_cli {

// Splits "--name=VALUE" into flag "--name" and value "VALUE"; true if the value was inline.
inline bool splitInlineValue(std::string& flag, std::string& value) {
  const std::size_t equals = flag.find('=');
  if (flag.rfind("--", 0) != 0 || equals == std::string::npos) return false;
  value = flag.substr(equals + 1);
  flag.resize(equals);
  return true;
}

inline bool isHelp(const std::string& flag) { return flag == "--help" || flag == "-h"; }

}  // namespace soil_cli
