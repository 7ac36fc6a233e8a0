#pragma once
/// The Turkish traffic-sign catalog (thesis Appendices C-F): stable class ids, official codes,
/// readable names, family and face shape. The pictures are drawn by the renderer from this.
#include <array>
#include <string>
#include <vector>

namespace ades::sim {

enum class SignFamily { kWarning, kProhibition, kRegulatory, kInformational };
enum class SignShape { kCircle, kTriangle, kInvertedTriangle, kOctagon, kRectangle };

const char* toString(SignFamily f);
const char* toString(SignShape s);  ///< "circle", "triangle", "inverted_triangle", ...

struct SignClass {
  int id = 0;           ///< stable class id; never reused or renumbered
  std::string key;      ///< stable snake_case name used in scenario files, e.g. "speed_limit_50"
  std::string tr_code;  ///< official Turkish code (e.g. "TT-29"), empty where none is known
  std::string name;     ///< readable English name
  SignFamily family = SignFamily::kWarning;
  SignShape shape = SignShape::kTriangle;
  /// A red border around a white ground: what the thesis' detector looks for (Section 4.1.1).
  /// All warning triangles and the prohibition circles except no entry (red disc), no
  /// parking / no stopping (blue ground) and end of restrictions (no red).
  bool red_rim = false;
};

/// Outline of a face of the given shape in face coordinates: x right, y up, centred, in units
/// of the face size (the picture's square is [-0.5, 0.5]^2). Counter-clockwise. Circles are
/// 48-gons. The pictures (renderer::drawSign) fill exactly this outline, and ground truth
/// projects it.
std::vector<std::array<double, 2>> signOutline(SignShape shape);

/// All classes, ordered by id.
const std::vector<SignClass>& signCatalog();
/// nullptr when unknown.
const SignClass* findSignClass(const std::string& key);
const SignClass* findSignClass(int id);

}  // namespace ades::sim
