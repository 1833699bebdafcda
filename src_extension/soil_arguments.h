// SPDX-License-Identifier: GPL-2.0-or-later
// Numbers from LIGGGHTS command arguments: the whole argument or nothing, so that "0.1x", "" or
// "inf" are input errors, never a silent 0.1, 0 or infinity. Each fix words its own error (the
// keyword and its valid range).
#ifndef SOIL_ARGUMENTS_H
#define SOIL_ARGUMENTS_H

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace soilargs {

// True, with value set, if text is one finite number.
inline bool readNumber(const char *text, double &value)
{
  char *end = nullptr;
  const double parsed = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(parsed)) return false;
  value = parsed;
  return true;
}

// True, with value set, if text is one integer in [lowest, highest].
inline bool readInteger(const char *text, long lowest, long highest, long &value)
{
  char *end = nullptr;
  errno = 0;
  const long parsed = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || parsed < lowest || parsed > highest) return false;
  value = parsed;
  return true;
}

}  // namespace soilargs

#endif
