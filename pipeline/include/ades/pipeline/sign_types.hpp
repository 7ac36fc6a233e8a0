#pragma once
/// Types shared by the sign detectors (thesis Chapter 4) and their consumers: the shape, one
/// detection, a frame's result, the detector interface and track ids.
#include <vector>

#include <opencv2/core.hpp>

namespace ades::pipeline {

enum class SignShape { kCircle, kTriangle };
const char* toString(SignShape s);  ///< "circle", "triangle"

struct SignDetection {
  cv::Rect2d bbox;  ///< px, bounding box of the sign's face in input-image coordinates
  SignShape shape = SignShape::kCircle;
  double fitness = 0.0;         ///< GA fitness of the best chromosome (4.1.2); 0 for peers
  double symmetry_score = 0.0;  ///< radial symmetry score, of 36 (circle) or 27 (triangle)
  int track_id = -1;            ///< stable while the sign is tracked, -1 when none
  cv::Mat crop;       ///< 64x64 CV_8UC1 interior (0 black, 255 white), 4.1.6; empty if it failed
  int class_id = -1;  ///< catalog id from classification (Chapter 5); -1: unknown / none
  float class_score = 0.0f;  ///< the classifier's best score (see SignClassifier::scores)
};

struct SignResult {
  std::vector<SignDetection> signs;
  double l_mean = 0.0;  ///< Eq. 4.3 crop luminance in use, 0..1
  double alpha = 0.0;   ///< Eq. 4.1 coefficients in use
  double beta = 0.0;
};

/// Frames go in in order: a detector may keep state (α, β, chromosomes, tracks).
class SignDetector {
 public:
  virtual ~SignDetector() = default;
  virtual SignResult detect(const cv::Mat& bgr) = 0;
  virtual void reset() = 0;  ///< forget the previous frames (a new video)
  virtual const char* name() const = 0;
};

struct TrackingParams {
  double min_iou = 0.3;  ///< a detection keeps the id of a recent box it overlaps this much (ours)
  int max_missed = 5;    ///< frames a track survives without a detection (ours)
};

/// Gives detections stable ids across frames by overlap with recent boxes of the same shape.
/// Every detector uses it, so that their tracks are comparable.
class TrackIdAssigner {
 public:
  explicit TrackIdAssigner(const TrackingParams& p = {}) : p_(p) {}
  void assign(std::vector<SignDetection>& detections);
  void reset();

 private:
  struct Track {
    int id;
    SignShape shape;
    cv::Rect2d bbox;
    int missed;
  };
  TrackingParams p_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
};

/// Intersection over union of two boxes (0 when either is empty).
double boxIou(const cv::Rect2d& a, const cv::Rect2d& b);

}  // namespace ades::pipeline
