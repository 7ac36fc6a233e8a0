// Interim catalog (being replaced by the full one).
#include "ades/sim/sign_catalog.hpp"

namespace ades::sim {

const char* toString(SignFamily f) {
  switch (f) {
    case SignFamily::kWarning: return "warning";
    case SignFamily::kProhibition: return "prohibition";
    case SignFamily::kRegulatory: return "regulatory";
    case SignFamily::kInformational: return "informational";
  }
  return "?";
}

const char* toString(SignShape s) {
  switch (s) {
    case SignShape::kCircle: return "circle";
    case SignShape::kTriangle: return "triangle";
    case SignShape::kInvertedTriangle: return "inverted_triangle";
    case SignShape::kOctagon: return "octagon";
    case SignShape::kRectangle: return "rectangle";
  }
  return "?";
}

const std::vector<SignClass>& signCatalog() {
  static const std::vector<SignClass> kCatalog = {
      {1, "bend_left", "", "Bend to the left", SignFamily::kWarning, SignShape::kTriangle},
      {101, "speed_limit_50", "", "Speed limit 50", SignFamily::kProhibition, SignShape::kCircle},
      {201, "stop", "", "Stop", SignFamily::kRegulatory, SignShape::kOctagon},
      {301, "parking", "", "Parking", SignFamily::kInformational, SignShape::kRectangle},
  };
  return kCatalog;
}

const SignClass* findSignClass(const std::string& key) {
  for (const auto& c : signCatalog())
    if (c.key == key) return &c;
  return nullptr;
}

const SignClass* findSignClass(int id) {
  for (const auto& c : signCatalog())
    if (c.id == id) return &c;
  return nullptr;
}

}  // namespace ades::sim
