#pragma once
/// Procedural pictures of the catalog's signs, drawn from their specification (shape, border,
/// standard colours, pictogram), anti-aliased.
#include <opencv2/core.hpp>

#include "ades/sim/sign_catalog.hpp"

namespace ades::renderer {

/// BGRA (CV_8UC4) picture of a sign face, size_px square; alpha is the face's shape (0 outside),
/// so a triangle's corners are transparent.
cv::Mat drawSign(const sim::SignClass& sign, int size_px = 256);

/// Columns of catalogContactSheet.
inline constexpr int kContactSheetColumns = 8;

/// One picture of the whole catalog: a grid of faces on grey with id, code and name under each.
/// BGR (CV_8UC3); cells of cell_px squared in catalog order, row by row, kContactSheetColumns
/// wide: kContactSheetColumns * cell_px by ceil(classes / kContactSheetColumns) * cell_px.
cv::Mat catalogContactSheet(int cell_px = 160);

}  // namespace ades::renderer
