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

/// Characteristic points of a template (Figure 4.6) in template units: the circle has radius 1
/// about the origin; the triangle (vertex up) has its circumscribed circle of radius 1 about
/// the origin (its centroid). Image y points down.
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
/// not; points outside the image count as failed.
double evaluateFitness(const SignTemplate& t, const Chromosome& c, const cv::Mat& binary);

/// Blend crossover, Eq. 4.9: child = α·p1 + β·p2 for each coefficient, β = 1 - α.
Chromosome blendCrossover(const Chromosome& p1, const Chromosome& p2, double alpha);

struct GaParams {
  int population = 60;           ///< per shape, Tables 4.1 and 4.2 (first column)
  int epochs = 2;                ///< generations per frame, Tables 4.1 and 4.2
  double mutation_rate = 0.35;   ///< Tables 4.1 and 4.2
  double crossover_rate = 0.75;  ///< Tables 4.1 and 4.2
  double circle_fitness_threshold = 30;    ///< Table 4.1
  double triangle_fitness_threshold = 16;  ///< Table 4.2
  bool full_transform = false;  ///< all 8 coefficients of Eq. 4.4 instead of a, c, f (Eq. 4.8)
  double track_fraction = 0.5;  ///< converged chromosomes passed to the next frame (4.1.2)
  double min_radius_px = 6.0;   ///< px, smallest template scale searched (ours)
  double max_radius_px = 80.0;  ///< px, largest (ours)
};

// --- 4.1.3 Modified radial symmetry ----------------------------------------------------------

struct SymmetryParams {
  int tolerance = 2;  ///< N: discontinuities tolerated per scan, up to 2N x 2N candidates (4.2)
  int circle_points = 36;       ///< scoring points at 10° steps, maximum score 36 (4.1.3)
  int triangle_points = 9;      ///< per side, maximum score 3 x 9 = 27 (4.1.3)
  int min_circle_score = 27;    ///< of 36; candidates below are rejected (threshold ours)
  int min_triangle_score = 20;  ///< of 27 (ours)
};

/// A validated shape: the circle (centre, radius) or the triangle (centroid, circumradius).
struct SymmetryResult {
  bool found = false;
  cv::Point2d centre;   ///< px
  double radius = 0.0;  ///< px, outer radius of the red rim (circle) or circumradius (triangle)
  int score = 0;        ///< points on red, of 36 (circle) or 27 (triangle)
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
  bool extract = true;  ///< run 4.1.4-4.1.6 and fill SignDetection::crop
};

/// The thesis' detector. All randomness comes from `seed` (the scenario's seed in the
/// harness): the same seed and frames give the same detections.
std::unique_ptr<SignDetector> makeGaSignDetector(const SignDetectorParams& p = {},
                                                 std::uint64_t seed = 0);

}  // namespace ades::pipeline
