#pragma once
/// Sign classification from the harness (thesis Chapter 5): training sets of "imperfect
/// instances" rendered through the real detection path (GA, symmetry check, extraction), model
/// training and held-out evaluation (`ades train`), and Tables 5.1-5.5 (`ades bench tables
/// --chapter 5`).
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ades/ground_truth/sign_classification_scoring.hpp"
#include "ades/harness/input_error.hpp"
#include "ades/pipeline/sign_model.hpp"
#include "ades/pipeline/sign_types.hpp"

namespace ades::harness {

/// One extracted sign interior with its true class.
struct SignSample {
  cv::Mat crop;  ///< 64x64 CV_8UC1, 0 black / 255 white, from SignDetection::crop
  int class_id = 0;
  pipeline::SignShape shape = pipeline::SignShape::kCircle;
  int scene = 0;                  ///< scene index (held-out scenes have their own indices)
  long frame = 0;                 ///< frame within the scene
  double distance_m = 0.0;        ///< m, camera to the face
  double visible_fraction = 1.0;  ///< 0..1 (occlusion, frame edge)
  bool held_out = false;          ///< test split: never trained on
  std::string lighting;           ///< lighting preset of the scene
};

struct SignDataset {
  std::vector<SignSample> samples;
  /// Counted target views on the kept frames, per shape: target_views of both splits,
  /// held_out_target_views of the held-out split alone. With the samples (the detected ones)
  /// they give Table 5.5's detection + classification error.
  std::map<pipeline::SignShape, long> target_views, held_out_target_views;
  double detect_ms_median = 0.0;  ///< ms per frame of detection + extraction while rendering
};

struct SignDatasetOptions {
  std::string base_scenario;       ///< scenario whose road, camera and sensor the scenes reuse
  int scenes = 20;                 ///< training scenes
  int test_scenes = 5;             ///< held-out scenes (their own seeds and sign draws)
  std::uint32_t seed = 1;          ///< every scene's seed and every sign draw derive from it
  int frame_step = 2;              ///< keep every Nth frame's crops (neighbours are near-copies)
  double sign_spacing_m = 15.0;    ///< m between signs along the route
  long max_frames_per_scene = -1;  ///< -1: the base scenario's duration
  /// Presets cycled over the scenes (traffic of 0, 8, 16 vehicles/km changes every full cycle);
  /// empty: day, sunny, overcast (the detector's thesis default finds nothing at dusk and
  /// little at night, so those scenes add few crops).
  std::vector<std::string> lighting;
  bool progress = true;
};

/// Renders the scenes and collects every detection matched (IoU >= 0.5, right shape) to a
/// target face with a non-empty crop. Deterministic for the options.
SignDataset renderSignDataset(const SignDatasetOptions& options);

/// samples.csv (one row per sample: index, class_id, shape, scene, frame, distance_m,
/// visible_fraction, split, lighting), crops.png (a mosaic of the 64x64 crops, 1-bit PNG,
/// row-major in sample order) and views.json (the view counts); written atomically.
void writeSignDataset(const SignDataset& d, const std::string& dir);
/// Throws InputError naming the file, line and field.
SignDataset readSignDataset(const std::string& dir);

/// A feature + classifier pair, written "grid+delta_rule", "surf+svm_poly", "hog+svm_linear",
/// optionally with settings that differ from the defaults: "grid+delta_rule:alpha=2,epochs=500"
/// (networks: alpha, lr, epochs, hidden; SVMs: c, degree, gamma).
struct ModelSpec {
  pipeline::SignFeatureParams features;
  pipeline::ClassifierParams classifier;
  std::string name() const;
};
/// Throws InputError on an unknown feature or classifier name.
ModelSpec parseModelSpec(const std::string& text);

/// Held-out (or any) evaluation of a model on samples.
struct SignEvaluation {
  ground_truth::ClassificationAccumulator acc;
  double ms_per_sign = 0.0;  ///< ms, median of features + classification per sample
};
SignEvaluation evaluateModel(const pipeline::SignClassificationModel& model,
                             const std::vector<const SignSample*>& samples);

/// Trains one model on the non-held-out samples of d: a part per shape in `shapes` that has
/// samples. progress: a line per shape on stderr before and after its training.
pipeline::SignClassificationModel trainModel(
    const SignDataset& d, const ModelSpec& spec,
    const std::vector<pipeline::SignShape>& shapes = {pipeline::SignShape::kCircle,
                                                      pipeline::SignShape::kTriangle},
    bool progress = false);

struct TrainOptions {
  SignDatasetOptions data;
  std::string dataset_dir;  ///< when set and present: read instead of rendering
  /// Specs to train; the default is the model committed as models/default.model.
  std::vector<std::string> models = {"grid+backprop"};
  std::optional<int> epochs;          ///< overrides NnParams::epochs for every network
  std::string out_dir = "out/train";  ///< <spec>.model, report.json, confusion_*.{csv,png}
  bool progress = true;
};
/// The dataset of `ades train` and the chapter-5 tables: read from options.dataset_dir when it
/// holds samples.csv, else rendered from options.data and written to dataset_dir (or
/// <out_dir>/dataset). dir_used: where it was read from or written to.
SignDataset loadOrRenderSignDataset(const TrainOptions& options, std::string* dir_used = nullptr);

/// Renders (or reads) the dataset, trains every spec, evaluates on the held-out split, prints a
/// summary and writes the outputs.
void runTrain(const TrainOptions& options, std::ostream& os);

struct Chapter5TableOptions {
  TrainOptions train;                  ///< dataset and epochs (models ignored: the tables' own set)
  std::string out_dir = "out/tables";  ///< table_5_{1..5}.{md,csv}, tables_5.json
};
/// Tables 5.1-5.5 in the thesis' layout with our measurements, printed and written.
void runChapter5Tables(const Chapter5TableOptions& options, std::ostream& os);

/// Confusion matrix heat map (rows true, columns predicted, last column unknown), labelled.
cv::Mat renderConfusionImage(const ground_truth::ConfusionMatrix& m, const std::vector<int>& ids,
                             const std::map<int, std::string>& keys);

/// Model files: written atomically; read with every refusal as a ModelFormatError naming path.
void saveSignModel(const pipeline::SignClassificationModel& model, const std::string& path);
pipeline::SignClassificationModel loadSignModel(
    const std::string& path, const pipeline::SignFeatureParams* expected = nullptr);

}  // namespace ades::harness
