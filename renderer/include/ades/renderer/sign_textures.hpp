#pragma once
/// Procedural pictures of the catalog's signs, drawn from their specification (shape, border,
/// standard colours, pictogram), anti-aliased.
#include <opencv2/core.hpp>

#include "ades/sim/sign_catalog.hpp"
#include "ades/sim/world.hpp"

namespace ades::renderer {

/// BGRA (CV_8UC4) picture of a sign face, size_px square; alpha is the face's shape (0 outside),
/// so a triangle's corners are transparent.
cv::Mat drawSign(const sim::SignClass& sign, int size_px = 256);

/// A worn copy of a drawSign() picture (alpha kept), seeded by wear.seed; a copy when
/// !wear.any(). In order: the red paint (pixels weighted by their share of the standard red)
/// has its hue rotated by hue_shift_deg (HSV) and is then mixed toward a dirty dark red
/// (sRGB 90, 32, 26) by rim_dark; `stickers` light rectangles (6-16 % of the face, turned up to
/// 30 deg) are stuck on its middle; grime darkens and desaturates toward dust (sRGB 72, 64, 52)
/// by up to 0.85 x grime in blotches of three octaves (6-24 cells across), a quarter of it
/// everywhere.
cv::Mat wearSign(const cv::Mat& bgra, const sim::SignWear& wear);

/// Columns of catalogContactSheet.
inline constexpr int kContactSheetColumns = 8;

/// One picture of the whole catalog: a grid of faces on grey with id, code and name under each.
/// BGR (CV_8UC3); cells of cell_px squared in catalog order, row by row, kContactSheetColumns
/// wide: kContactSheetColumns * cell_px by ceil(classes / kContactSheetColumns) * cell_px.
cv::Mat catalogContactSheet(int cell_px = 160);

}  // namespace ades::renderer
