#pragma once
/// Thesis Sections 5.1.1-5.1.3: features of the 64x64 binary sign interiors that extraction
/// (4.1.6) produces: the centre of mass of the black pixels, the 12x12 occupancy grid, the polar
/// 8-region occupancy the thesis dropped, the U-SURF interest-point grid of Figure 5.7/5.8, and
/// HOG (the practitioner's peer, not in the thesis).
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/usurf.hpp"

namespace ades::pipeline {

/// Centre of mass (5.1.1) of the black (< 128) pixels of a CV_8UC1 crop, px in crop
/// coordinates (pixel centres at integers). nullopt when no pixel is black.
std::optional<cv::Point2d> centerOfMass(const cv::Mat& crop);

enum class SignFeatureKind { kGrid, kPolar, kSurf, kHog };
const char* toString(SignFeatureKind k);  ///< "grid", "polar", "surf", "hog"
/// Inverse of toString; nullopt for anything else.
std::optional<SignFeatureKind> parseSignFeatureKind(const std::string& s);

struct GridFeatureParams {
  int crop_px = 24;  ///< px, square region cut around the CoM (5.1.2, Figure 5.2)
  int cells = 12;    ///< the region is resized to cells x cells and binarized (5.1.2)
};

struct PolarFeatureParams {
  int regions = 8;  ///< angular sectors about the CoM (5.1.2, Figure 5.3)
};

struct SurfFeatureParams {
  int crop_px = 33;        ///< px, first crop around the CoM, 16 px each way (Figure 5.7 b)
  int magnified_px = 128;  ///< px, the tight crop is resized to this square (Figure 5.7 d)
  int cell_px = 12;        ///< px, quantization cell (5.1.3: "fixed it to 12 after 8 to 14")
  int cells = 9;           ///< cells x cells segments around the CoM, 9x9 = 81 (Figure 5.8)
  /// U-SURF settings (5.1.3, Figure 5.5); descriptors off since only positions are counted.
  UsurfParams usurf = [] {
    UsurfParams u;
    u.descriptors = false;
    u.min_points = 10;  ///< retry with a lower threshold below this (ours; 5.1.3 "10 to 60")
    return u;
  }();
};

struct HogFeatureParams {
  int window_px = 64;  ///< px, the whole crop (the peer; Dalal & Triggs layout)
  int block_px = 16;   ///< px
  int stride_px = 8;   ///< px
  int cell_px = 8;     ///< px
  int bins = 9;        ///< orientation bins
};

/// The feature extractor of a model: one kind and its settings.
struct SignFeatureParams {
  SignFeatureKind kind = SignFeatureKind::kGrid;  ///< thesis' best (Tables 5.3-5.5)
  GridFeatureParams grid;
  PolarFeatureParams polar;
  SurfFeatureParams surf;
  HogFeatureParams hog;
};

/// Length of the feature vector: 144 (grid), 8 (polar), 81 (SURF), 1764 (HOG 64/16/8/8/9).
int featureLength(const SignFeatureParams& p);

/// Canonical text of the settings that matter to a model, e.g. "grid crop_px=24 cells=12";
/// two settings give equal text exactly when a model trained with one fits the other.
std::string describe(const SignFeatureParams& p);

/// 144 binary inputs (1 = black) of the 12x12 grid (5.1.2): crop_px square around the CoM
/// (outside the crop counts as white), INTER_AREA resize to cells x cells, black where the mean
/// is below half. Empty when the crop has no black pixel.
std::vector<float> gridFeatures(const cv::Mat& crop, const GridFeatureParams& p = {});
/// Share of the black pixels in each angular sector about the CoM (sector 0 starts at +x,
/// counter-clockwise in image view). Empty when no black pixel.
std::vector<float> polarFeatures(const cv::Mat& crop, const PolarFeatureParams& p = {});
/// Figure 5.7/5.8: 33x33 crop at the CoM, tight crop to the black extent, resize to 128x128,
/// binarize, U-SURF on black pixels only, weighted counts (points in cell / all points) in the
/// 9x9 cells of 12 px centred on the CoM's cell. Empty when no black pixel; all zeros when
/// U-SURF finds no point.
std::vector<float> surfFeatures(const cv::Mat& crop, const SurfFeatureParams& p = {});
/// HOG of the crop (cv::HOGDescriptor). Never empty for a valid crop.
std::vector<float> hogFeatures(const cv::Mat& crop, const HogFeatureParams& p = {});

/// The features `p` selects. crop: CV_8UC1 64x64 (0 black, 255 white); CV_Assert otherwise.
/// Empty when the crop gives no features (no black pixel).
std::vector<float> extractSignFeatures(const cv::Mat& crop, const SignFeatureParams& p = {});

}  // namespace ades::pipeline
