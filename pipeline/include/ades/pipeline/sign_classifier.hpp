#pragma once
/// Thesis Sections 5.1.4-5.1.5: the classifiers of sign features: three neural networks (delta
/// rule, backpropagation, Levenberg-Marquardt) and SVMs with linear, polynomial and RBF
/// kernels. One interface, since these are real alternatives chosen per model.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ades::pipeline {

enum class ClassifierKind {
  kDeltaRule,           ///< one layer of sigmoid neurons, delta rule (5.1.4; Tables 5.1-5.4 "NN")
  kBackprop,            ///< one hidden layer, backpropagation (5.1.4)
  kLevenbergMarquardt,  ///< one layer, Levenberg-Marquardt (5.1.4; Eigen's unsupported module)
  kSvmLinear,           ///< cv::ml::SVM, linear kernel (5.1.5)
  kSvmPoly,             ///< polynomial kernel, degree 3 (5.1.5; Tables 5.3-5.5 "SVM")
  kSvmRbf,              ///< radial basis function kernel (5.1.5)
};
const char* toString(ClassifierKind k);  ///< "delta_rule", "backprop", "lm", "svm_linear", ...
std::optional<ClassifierKind> parseClassifierKind(const std::string& s);
bool isNeuralNetwork(ClassifierKind k);

struct NnParams {
  double sigmoid_alpha = 1.0;  ///< α of f(x) = 1 / (1 + e^(-αx)) (Tables 5.1, 5.2)
  double learning_rate = 1.0;  ///< Tables 5.1, 5.2
  int epochs = 3000;           ///< Tables 5.1, 5.2 (Levenberg-Marquardt: iterations, capped below)
  int hidden = 32;             ///< backprop hidden neurons (ours; the thesis gives none)
  double momentum = 0.0;       ///< backprop momentum (ours; AForge's default 0)
  /// Initial weights uniform in [-init_range, init_range] (ours: 1.0 drives neurons fed 144
  /// binary inputs into the sigmoid's flat end, where they stay).
  double init_range = 0.1;
  int lm_max_iterations =
      100;              ///< Levenberg-Marquardt iterations at most (ours: it converges fast)
  bool shuffle = true;  ///< visit samples in a seeded random order each epoch (ours)
};

struct SvmParams {
  double c = 10.0;     ///< soft-margin C (ours; the thesis gives none)
  int degree = 3;      ///< polynomial degree (Table 5.3 text: "three degrees polynomial kernel")
  double gamma = 0.0;  ///< poly / RBF γ; 0: 1 / feature length (ours, libsvm's default)
  double coef0 = 1.0;  ///< polynomial coef0 (ours)
  /// Standardize every input to zero mean, unit variance over the training set (ours; the
  /// SURF grid's shares are ~0.01, where a default γ and C separate nothing).
  bool standardize = true;
};

struct ClassifierParams {
  ClassifierKind kind = ClassifierKind::kDeltaRule;  ///< the thesis' best with the grid
  NnParams nn;
  SvmParams svm;
  /// Non-match threshold (5.1.4: "we use a matching threshold to decide the non-matching
  /// cases"): a best score below this gives "unknown". NaN: the kind's default (0.5 for the
  /// networks' 0..1 outputs, -0.5 for the SVMs' one-vs-rest margins; ours).
  double match_threshold = NAN;
  std::uint64_t seed = 1;  ///< initial weights and sample order; same seed, same model
};
/// match_threshold, or the kind's default when NaN.
double matchThreshold(const ClassifierParams& p);

/// Training on N samples: x is N x n CV_32F (one feature vector per row), labels 0..classes-1.
struct TrainingReport {
  /// AForge-style learning error of the last epoch: mean over samples of ½ Σ_k (t_k − y_k)²
  /// (what Tables 5.1 and 5.2 report); NaN for the SVMs.
  double train_error = 0.0;
  double train_misclassified = 0.0;  ///< 0..1, share of training samples with the wrong argmax
  int epochs = 0;                    ///< epochs (iterations) run
  double seconds = 0.0;              ///< s, wall time of training
  int samples = 0;                   ///< samples trained on
  int skipped = 0;                   ///< samples left out (no features), set by the model
};

class SignClassifier {
 public:
  virtual ~SignClassifier() = default;
  virtual ClassifierKind kind() const = 0;
  /// Trains from scratch (deterministic for params.seed). CV_Assert on bad shapes or labels.
  virtual TrainingReport train(const cv::Mat& x, const std::vector<int>& labels, int classes) = 0;
  /// One score per class, higher is better (networks: outputs in 0..1; SVMs: one-vs-rest
  /// margins, positive on the class' side). n must equal the trained input length.
  virtual void scores(const float* x, int n, std::vector<float>& out) const = 0;
  virtual int inputs() const = 0;   ///< trained input length, 0 before training
  virtual int classes() const = 0;  ///< trained classes, 0 before training
  /// Serialization into / from a cv::FileStorage node (the model file's body).
  virtual void write(cv::FileStorage& fs) const = 0;
  /// Throws std::runtime_error naming the missing or malformed field.
  virtual void read(const cv::FileNode& node) = 0;
};

/// A fresh, untrained classifier of p.kind.
std::unique_ptr<SignClassifier> makeSignClassifier(const ClassifierParams& p);

}  // namespace ades::pipeline
