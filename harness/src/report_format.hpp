#pragma once
// Number formatting shared by the reports and tables: medians, fixed digits with "n/a", and
// JSON numbers that are null when undefined.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "timing.hpp"

namespace ades::harness {

/// NaN for no values.
inline double median(std::vector<double> v) {
  return percentile(std::move(v), 0.5);
}

/// "n/a" for a NaN or infinity.
inline std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

/// null for a NaN or infinity.
inline nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace ades::harness
