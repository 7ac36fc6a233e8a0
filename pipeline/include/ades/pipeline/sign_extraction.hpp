#pragma once
/// Thesis Sections 4.1.4-4.1.6: brightness correction of the sign crop, the generic colour
/// labeler (RGB and HSL), and extraction of the 64x64 binary interior that Chapter 5
/// classifies.
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/sign_types.hpp"

namespace ades::pipeline {

// --- 4.1.4 Brightness correction -------------------------------------------------------------

struct BrightnessParams {
  /// 0..1, the crop is scaled as if the frame's mean were this (ours: 0.55 extracted the
  /// rendered pictograms best over the six development scenarios; 0.5 loses foggy and dusk
  /// signs, 0.65 thins dark strokes in daylight).
  double target_luminance = 0.55;
  double max_gain = 2.0;  ///< largest gain: a dark frame's lit sign is not blown out (ours)
  double min_gain = 0.5;  ///< smallest gain: bright or foggy frames are darkened (ours)
};

/// Brightness gain for a frame of Eq. 4.3 luminance l_mean (0..1): target_luminance / l_mean,
/// clamped to [min_gain, max_gain]. The thesis gives no formula (4.1.4); this one (ours) moves
/// the crop's white and black toward the two sides of the white / non-white split.
double brightnessGain(double l_mean, const BrightnessParams& p = {});

/// Corrects a BGR crop's brightness from the frame's Eq. 4.3 luminance l_mean (0..1), so the
/// histogram is not computed again (4.1.4): every channel is multiplied by brightnessGain()
/// and saturated to 0..255.
void correctBrightness(const cv::Mat& bgr, double l_mean, cv::Mat& out,
                       const BrightnessParams& p = {});

// --- 4.1.5 Generic colour labeler ------------------------------------------------------------

enum class LabelSpace { kRgb, kHsl };

/// HSL of one BGR pixel on the labeler's scale: h in 0..180 (degrees / 2), s and l in 0..1.
cv::Vec3d bgrToHsl(const cv::Vec3b& bgr);

/// Figure 4.13: |ΔR| + |ΔG| + |ΔB|.
double rgbLabelDistance(const cv::Vec3b& bgr, const cv::Vec3b& target_bgr);
/// Figure 4.14: |ΔH mod 180| + 180·|ΔS| + 180·|ΔL| (h, s, l as from bgrToHsl).
double hslLabelDistance(const cv::Vec3d& hsl, const cv::Vec3d& target_hsl);

/// Labels each pixel with the index of its nearest target colour (CV_8UC1), Figures 4.13 and
/// 4.14. Targets are BGR; for kHsl they are converted with bgrToHsl.
void labelColours(const cv::Mat& bgr, const std::vector<cv::Vec3b>& targets_bgr, cv::Mat& labels,
                  LabelSpace space = LabelSpace::kRgb);

// --- 4.1.6 Sign extraction -------------------------------------------------------------------

struct ExtractionParams {
  int crop_size = 64;                   ///< px, the sub-frame size (4.1.4, Chapter 5)
  int circle_mask_radius = 24;          ///< px, interior kept for circles (4.1.6)
  LabelSpace space = LabelSpace::kRgb;  ///< white / non-white labelling (4.1.5)
  BrightnessParams brightness;
  double max_centre_filled = 0.5;  ///< sanity check: share of the centre the fill may reach
  /// Sanity-check region: a disc of this radius (px, crop pixels) about the circle's centre or
  /// the triangle mask's centroid (ours).
  double centre_radius = 12.0;
  /// Triangle mask: the crop's full triangle (apex at the top centre, base on the bottom edge)
  /// scaled about its centroid by this factor. The white field of a rendered warning sign
  /// (border 0.085 of the side) is the factor 0.706; 0.62 keeps 1-2 px off the border (ours).
  double triangle_mask_scale = 0.62;
  /// The fill starts at the upper-left corner (Figure 4.16) and, when true, also at every
  /// other non-white pixel of the crop's edge: a light background (sky) at the corner would
  /// otherwise stop it before the rim (ours).
  bool fill_from_edges = true;
  /// The fill may enter the kept interior (circle / triangle mask) only this deep, px; 0: as
  /// deep as it connects (the thesis). Ours: a pictogram touching the rim (the red bar of the
  /// no-turn signs) or joined to it through a blurred gap was otherwise erased whole, leaving
  /// an empty crop that Chapter 5 cannot classify.
  int fill_depth_px = 4;
  /// With fill_depth_px > 0 the fill cannot reach the centre, so the sanity check adds: at
  /// most this share of the kept interior is non-white (a dark crop fails; bold "50" digits
  /// cover under half; ours).
  double max_interior_dark = 0.75;
};

/// The triangle mask of Figure 4.16 in crop pixels (crop_size square, vertex up): apex, lower
/// right, lower left, as pixel indices.
std::vector<cv::Point> triangleMask(const ExtractionParams& p = {});

/// Cuts the sign's box out of the frame, resizes it to crop_size, corrects its brightness,
/// labels white / non-white, flood-fills the non-white surround from the corner (with the
/// check that the centre survived) and keeps the circle or triangle interior. Returns false
/// (and leaves interior empty) when the box is empty or the sanity check fails.
/// interior: CV_8UC1 crop_size square, 0 black, 255 white.
bool extractSign(const cv::Mat& bgr, const cv::Rect2d& bbox, SignShape shape, double l_mean,
                 cv::Mat& interior, const ExtractionParams& p = {});

}  // namespace ades::pipeline
