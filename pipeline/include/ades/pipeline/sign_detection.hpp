#pragma once
/// The thesis' sign detector (Chapter 4): Eq. 4.1 binarization, a genetic algorithm fitting
/// circle and triangle templates (4.1.2), tracking by passing converged chromosomes on
/// (4.1.2), modified radial symmetry validation (4.1.3), then the 64x64 interior for
/// Chapter 5 (4.1.4-4.1.6, sign_extraction.hpp).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/sign_binarization.hpp"
#include "ades/pipeline/sign_extraction.hpp"
#include "ades/pipeline/sign_types.hpp"

namespace ades::pipeline {

// --- 4.1.2 GA learning -----------------------------------------------------------------------

/// Characteristic points of a template (Figure 4.6) in template units. Image y points down.
/// Circle: radius 1 is the middle of the red ring; 24 red points on it (15° steps) and 12
/// non-red points at radius 0.6 (30° steps, clear of a prohibition bar at 45°). Triangle
/// (vertex up): the middle line of the red border has its circumradius 1 about the centroid
/// (the origin); 18 red points on it (6 per side, corners left out) and 6 non-red points, 3
/// toward the vertices at 0.45 and 3 toward the side midpoints at 0.2. Maximum fitness: 36
/// (circle) and 24 (triangle), so the thresholds 30 (Table 4.1) and 16 (Table 4.2) allow 3 and
/// 4 failed points. A filled red blob scores 24 - 12 = 12 and 18 - 6 = 12: below both (ours).
struct SignTemplate {
  SignShape shape = SignShape::kCircle;
  std::vector<cv::Point2d> red;      ///< on the red rim
  std::vector<cv::Point2d> non_red;  ///< inside the rim
};
SignTemplate makeTemplate(SignShape shape);

/// Coefficients of the geometric transform of Eq. 4.4: u' = a x + b y + c, v' = d x + e y + f,
/// w = g x + h y + 1; u = u'/w, v = v'/w (Eq. 4.5, 4.6). Scale + translation (Eq. 4.8) keeps
/// b = d = g = h = 0 and e = a.
struct Chromosome {
  std::array<double, 8> coeffs = {1, 0, 0, 0, 1, 0, 0, 0};  ///< a b c d e f g h
  double fitness = 0.0;  ///< points of the expected colour minus points not (4.1.2)
};

/// Eq. 4.4-4.6 applied to a template point.
cv::Point2d transformPoint(const Chromosome& c, const cv::Point2d& p);

/// +1 for each template point whose binary pixel has the expected colour, -1 for each that has
/// not; points outside the image count as failed. binary: CV_8UC1, non-zero is red.
double evaluateFitness(const SignTemplate& t, const Chromosome& c, const cv::Mat& binary);

/// Blend crossover, Eq. 4.9: child = α·p1 + β·p2 for each coefficient, β = 1 - α.
Chromosome blendCrossover(const Chromosome& p1, const Chromosome& p2, double alpha);

struct GaParams {
  int population = 60;                     ///< per shape, Tables 4.1 and 4.2 (first column)
  int epochs = 2;                          ///< generations per frame, Tables 4.1 and 4.2
  double mutation_rate = 0.35;             ///< Tables 4.1 and 4.2
  double crossover_rate = 0.75;            ///< Tables 4.1 and 4.2
  double circle_fitness_threshold = 30;    ///< Table 4.1 (of 36)
  double triangle_fitness_threshold = 16;  ///< Table 4.2 (of 24)
  bool full_transform = false;  ///< all 8 coefficients of Eq. 4.4 instead of a, c, f (Eq. 4.8)
  double track_fraction = 0.5;  ///< converged chromosomes passed to the next frame (4.1.2)
  /// px, smallest template scale a searched: the ring's middle radius, or the circumradius of
  /// the triangle border's middle line (ours; a 16 px sign has 7.2 and 7.9)
  double min_radius_px = 6.0;
  double max_radius_px = 80.0;  ///< px, largest (ours; a 112 px GTSDB sign has 50)
  // Niching and seeding, which the thesis leaves open (all ours). Seeds are the boxes of red
  // blobs, of holes in red (a sign's interior, also when its rim merges with red behind it)
  // and of two sibling holes together (a disc cut by a prohibition bar); each gives one niche,
  // as does each group of chromosomes passed on from the last frame. Crossover stays within a
  // niche; every niche whose best reaches the threshold is a candidate.
  int niche_size = 8;            ///< individuals per niche, most
  int min_niche_size = 3;        ///< niches are dropped (lowest priority first) below this
  double mutation_shift = 0.08;  ///< σ of a translation mutation, of the scale a
  double mutation_scale = 0.06;  ///< σ of log(a) in a scale mutation
  double seed_jitter = 0.06;     ///< spread of a niche's initial members, of the scale a
  double track_jitter = 0.12;    ///< the same for a niche seeded only by passed-on chromosomes
  double max_blob_aspect = 1.6;  ///< seed blobs: box width / height within [1/x, x]
  double max_blob_fill = 0.8;    ///< seed blobs: red share of the box at most (no filled blobs)
  /// Seeds whose interior is not this much lighter than their rim are dropped; the others are
  /// ranked by it (see SignDetectorParams::min_interior_contrast).
  double min_seed_contrast = 1.0;
};

// --- 4.1.3 Modified radial symmetry ----------------------------------------------------------

struct SymmetryParams {
  int tolerance = 2;  ///< N: red runs accepted per scan direction, up to 2N x 2N candidates (4.2)
  int circle_points = 36;             ///< scoring points at 10° steps, maximum score 36 (4.1.3)
  int triangle_points = 9;            ///< per side, maximum score 3 x 9 = 27 (4.1.3)
  int min_circle_score = 30;          ///< of 36; candidates below are rejected (ours)
  int min_triangle_score = 22;        ///< of 27 (ours)
  double max_scan_px = 120.0;         ///< px, longest scan from the start point (ours)
  double min_inner_radius_px = 3.0;   ///< px, smallest white interior accepted (ours)
  double max_roundness_error = 0.15;  ///< |r_vertical - r_horizontal| / r of circles (ours)
  double max_apex_error = 0.3;  ///< |side from width - side from height| / side, triangles (ours)
  double min_rim_ratio = 0.05;  ///< rim thickness over the outer radius / side, least (ours)
  double max_rim_ratio = 0.5;   ///< most (blur thickens real rims; a red wall is thicker; ours)
  /// The rim's widths across it in the scan directions must agree within this factor of the
  /// thinnest in two directions at least, else the rim merges with red around it (ours).
  double max_rim_spread = 2.0;
  /// Red share of the white interior at most, sampled on the inner outline shrunk to 1/4, 1/2
  /// and 3/4 (ours; above the share a blurred prohibition bar covers, docs/results.md).
  double max_inner_red = 0.35;
};

/// A validated shape: the circle (centre, radius) or the triangle (centroid, circumradius).
struct SymmetryResult {
  bool found = false;
  cv::Point2d centre;   ///< px, pixel-centre coordinates
  double radius = 0.0;  ///< px, outer radius of the red rim (circle) or circumradius (triangle)
  double inner_radius = 0.0;  ///< px, the rim's inner radius or inner circumradius
  int score = 0;              ///< points on red, of 36 (circle) or 27 (triangle)
  cv::Rect2d bbox;  ///< px, box of the outer face: centre ± radius, or side x side·√3/2
};

/// The circle and triangle validation of Figures 4.8 and 4.11, started from a GA point.
SymmetryResult validateCircle(const cv::Mat& binary, const cv::Point2d& start,
                              const SymmetryParams& p = {});
SymmetryResult validateTriangle(const cv::Mat& binary, const cv::Point2d& start,
                                const SymmetryParams& p = {});

// --- The detector ----------------------------------------------------------------------------

struct SignDetectorParams {
  BinarizationParams binarization;
  GaParams ga;
  SymmetryParams symmetry;
  TrackingParams tracking;
  ExtractionParams extraction;
  bool extract = true;     ///< run 4.1.4-4.1.6 and fill SignDetection::crop
  double merge_iou = 0.3;  ///< detections overlapping this much are one sign (ours)
  /// The interior's upper-quartile HSL lightness over the rim's mean, least: the signs' white
  /// background (4.1.1) against a dark hole in red (ours).
  double min_interior_contrast = 1.2;
  /// Below this α or β (dark frames, where sensor noise passes Eq. 4.1) the binary image is
  /// median-filtered 3x3 before the GA (ours; 0 never).
  double denoise_below = 1.15;
};

/// The thesis' detector. Per frame: Eq. 4.1 binarization (Eq. 4.3 coefficients), one GA per
/// shape (population, epochs, rates and thresholds of Tables 4.1/4.2), the modified radial
/// symmetry on every niche's best above the threshold, the white-interior check, merging of
/// duplicates (best symmetry score first), track ids and, with `extract`, the 4.1.6 crop. All
/// randomness comes from `seed` (the scenario's seed in the harness): the same seed and frames
/// give the same detections.
std::unique_ptr<SignDetector> makeGaSignDetector(const SignDetectorParams& p = {},
                                                 std::uint64_t seed = 0);

}  // namespace ades::pipeline
