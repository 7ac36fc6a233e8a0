#pragma once
// JSON of the sign scores, one shape for metrics.json and the sign studies' tables.
#include <nlohmann/json.hpp>

#include "ades/ground_truth/sign_scoring.hpp"
#include "report_format.hpp"

namespace ades::harness {

/// {"gt", "tp", "fn", "fp", "tpr", "miss_rate", "fp_per_frame", "precision"}; rates null when
/// undefined.
inline nlohmann::json signShapeJson(const ground_truth::SignShapeTotals& t) {
  return {{"gt", t.gt},
          {"tp", t.tp},
          {"fn", t.fn},
          {"fp", t.fp},
          {"tpr", num(t.tpr())},
          {"miss_rate", num(t.missRate())},
          {"fp_per_frame", num(t.fpPerFrame())},
          {"precision", num(t.precision())}};
}

}  // namespace ades::harness
