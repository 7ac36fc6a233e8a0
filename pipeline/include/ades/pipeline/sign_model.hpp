#pragma once
/// A trained sign classification model (thesis Chapter 5): per shape family, a feature extractor
/// (sign_features.hpp), a classifier (sign_classifier.hpp) and the catalog classes it outputs.
/// Serializes to and from bytes (the caller does the file I/O): a versioned header with the
/// body's length and checksum, then a cv::FileStorage YAML body, so that a model from another
/// format version, for other feature settings, or truncated is refused, never half-loaded.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/pipeline/sign_classifier.hpp"
#include "ades/pipeline/sign_features.hpp"
#include "ades/pipeline/sign_types.hpp"

namespace ades::pipeline {

/// A model that cannot be used: the message says why (format version, feature settings,
/// truncation, checksum, malformed field), prefixed by the source name given to deserialize.
class ModelFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What one classifier says about one crop.
struct SignClassification {
  /// Catalog id; -1: unknown (below the match threshold, or no features and no blank class).
  int class_id = -1;
  int index = -1;             ///< class index inside the model's class list; -1 as above
  float score = 0.0f;         ///< best class score (see SignClassifier::scores)
  bool has_features = false;  ///< false when the crop gave no features (empty, all white)
};

/// One shape family's part of a model.
struct SignShapeModel {
  SignFeatureParams features;
  ClassifierParams classifier;
  std::vector<int> class_ids;           ///< catalog ids, index = classifier output
  std::vector<std::string> class_keys;  ///< catalog keys (for reports), same order
  /// Catalog id given to crops without a black pixel: the class whose training crops were
  /// mostly blank (closed to all vehicles has an empty interior); -1: such crops are unknown.
  int blank_class_id = -1;
  std::shared_ptr<SignClassifier> clf;  ///< trained
  TrainingReport report;                ///< how training went
};

class SignClassificationModel {
 public:
  static constexpr int kFormatVersion = 1;  ///< bumped whenever the body's layout changes

  /// Trains shape s's classifier on crops (64x64 CV_8UC1) with catalog ids; crops that give
  /// no features are left out (TrainingReport::skipped). The class list is the sorted distinct
  /// ids; class_keys maps each to its key. Replaces what s had.
  TrainingReport train(SignShape s, const std::vector<cv::Mat>& crops,
                       const std::vector<int>& class_ids,
                       const std::map<int, std::string>& class_keys,
                       const SignFeatureParams& features, const ClassifierParams& classifier);

  bool has(SignShape s) const;
  const SignShapeModel& part(SignShape s) const;  ///< CV_Assert(has(s))

  /// Classifies one crop with shape s's part; class_id -1 when s has no part.
  SignClassification classify(const cv::Mat& crop, SignShape s) const;
  /// Classifies every detection with a crop in place (SignDetection::class_id, class_score).
  void classify(std::vector<SignDetection>& detections) const;

  /// "grid+delta_rule" (both shapes alike) or "circle: grid+delta_rule, triangle: surf+lm".
  std::string name() const;
  /// Free text kept in the file (e.g. the ades version and training command).
  std::string& note() { return note_; }
  const std::string& note() const { return note_; }

  /// The model file's bytes.
  std::string serialize() const;
  /// Parses bytes from serialize(). source names the file in messages. When expected is
  /// given, every part's feature settings must describe() equal to it. Throws ModelFormatError.
  static SignClassificationModel deserialize(const std::string& bytes, const std::string& source,
                                             const SignFeatureParams* expected = nullptr);

 private:
  std::map<SignShape, SignShapeModel> parts_;
  std::string note_;
};

}  // namespace ades::pipeline
