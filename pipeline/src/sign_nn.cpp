// Thesis Section 5.1.4: the three neural networks (AForge.NET's ActivationNetwork with
// SigmoidFunction, trained by DeltaRuleLearning, BackPropagationLearning or
// LevenbergMarquardtLearning) behind SignClassifier.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "ades/pipeline/sign_classifier.hpp"
#include "sign_classifier_impl.hpp"

namespace ades::pipeline::detail {

namespace {

/// Weights: column-major, so one input's weights into all neurons are contiguous.
using MatF = Eigen::MatrixXf;
/// Samples: one contiguous row each.
using RowsF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecF = Eigen::VectorXf;
using MatD = Eigen::MatrixXd;
using VecD = Eigen::VectorXd;

/// Uniform in [0, 1) from the top 53 bits: portable, unlike std::uniform_real_distribution.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Uniform in [-range, range].
void fillUniform(MatF& m, double range, std::mt19937_64& rng) {
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m.data()[i] = static_cast<float>((2.0 * uniform01(rng) - 1.0) * range);
}
void fillUniform(VecF& v, double range, std::mt19937_64& rng) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    v[i] = static_cast<float>((2.0 * uniform01(rng) - 1.0) * range);
}

/// Fisher-Yates with our own index draw, so the order is the same on every standard library.
void shuffleOrder(std::vector<int>& order, std::mt19937_64& rng) {
  for (std::size_t i = order.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(i));
    std::swap(order[i - 1], order[std::min(j, i - 1)]);
  }
}

/// The samples' nonzero inputs (compressed rows). Grid features are binary with many zeros, and
/// a zero input neither feeds a neuron nor changes its weight, so the online rules skip them
/// (~1.4x faster at half ones; the same sums, in another order).
struct SparseRows {
  explicit SparseRows(const RowsF& x) {
    start.reserve(static_cast<std::size_t>(x.rows()) + 1);
    start.push_back(0);
    for (Eigen::Index r = 0; r < x.rows(); ++r) {
      for (Eigen::Index c = 0; c < x.cols(); ++c)
        if (x(r, c) != 0.0f) {
          index.push_back(static_cast<int>(c));
          value.push_back(x(r, c));
        }
      start.push_back(static_cast<int>(index.size()));
    }
  }
  std::vector<int> start;  ///< sample s: entries start[s] .. start[s + 1] - 1
  std::vector<int> index;  ///< input of each entry
  std::vector<float> value;
};

/// z += Σ x_j W[:, j] over sample s' nonzero inputs j; W column-major. Four columns a pass,
/// so z is loaded and stored a quarter as often.
void accumulateColumns(const MatF& w, const SparseRows& x, int s, float* __restrict z) {
  const auto rows = w.rows();
  const auto col = [&](int e) -> const float* { return w.data() + x.index[e] * rows; };
  int e = x.start[s];
  for (; e + 4 <= x.start[s + 1]; e += 4) {
    const float v0 = x.value[e], v1 = x.value[e + 1], v2 = x.value[e + 2], v3 = x.value[e + 3];
    const float* __restrict c0 = col(e);
    const float* __restrict c1 = col(e + 1);
    const float* __restrict c2 = col(e + 2);
    const float* __restrict c3 = col(e + 3);
    for (Eigen::Index k = 0; k < rows; ++k)
      z[k] += (v0 * c0[k] + v1 * c1[k]) + (v2 * c2[k] + v3 * c3[k]);
  }
  for (; e < x.start[s + 1]; ++e) {
    const float v = x.value[e];
    const float* __restrict c = col(e);
    for (Eigen::Index k = 0; k < rows; ++k) z[k] += v * c[k];
  }
}

/// W[:, j] += x_j d over sample s' nonzero inputs j.
void updateColumns(MatF& w, const SparseRows& x, int s, const float* __restrict d) {
  const auto rows = w.rows();
  for (int e = x.start[s]; e < x.start[s + 1]; ++e) {
    const float v = x.value[e];
    float* __restrict col = w.data() + x.index[e] * rows;
    for (Eigen::Index k = 0; k < rows; ++k) col[k] += v * d[k];
  }
}

/// In place: z <- 1 / (1 + e^(-α z)) (AForge SigmoidFunction). Eigen's float exp clamps its
/// argument, so large |z| saturates to 0 or 1 instead of overflowing.
template <typename V>
void sigmoidInPlace(V&& z, float alpha) {
  z = ((-alpha * z.array()).exp() + 1.0f).inverse().matrix();
}

/// One output neuron of a single layer for Eigen's Levenberg-Marquardt: residuals
/// t_i − f(w·x_i + b) over the samples, parameters (w, b). Rows past the samples stay zero:
/// MINPACK wants at least as many residuals as parameters, and zero rows change nothing.
struct NeuronFit : Eigen::DenseFunctor<double> {
  NeuronFit(const MatD& xa, const VecD& t, double alpha)
      : Eigen::DenseFunctor<double>(static_cast<int>(xa.cols()),
                                    static_cast<int>(std::max(xa.rows(), xa.cols()))),
        xa_(xa),
        t_(t),
        alpha_(alpha) {}

  int operator()(const VecD& w, VecD& fvec) const {
    fvec.setZero(values());
    fvec.head(xa_.rows()) = t_ - activation(w);
    return 0;
  }
  int df(const VecD& w, MatD& fjac) const {
    const VecD y = activation(w);
    // d(t − f(z))/dz = −α y (1 − y); dz/d(w, b) = (x, 1).
    const VecD g = -alpha_ * y.array() * (1.0 - y.array());
    fjac.setZero(values(), inputs());
    fjac.topRows(xa_.rows()).noalias() = g.asDiagonal() * xa_;
    return 0;
  }

 private:
  VecD activation(const VecD& w) const {
    const VecD z = xa_ * w;
    return ((-alpha_ * z.array()).exp() + 1.0).inverse().matrix();
  }
  const MatD& xa_;  ///< samples x (inputs + 1), last column 1 for the bias
  const VecD& t_;   ///< 0/1 targets of this neuron
  double alpha_;
};

[[noreturn]] void malformed(const std::string& field) {
  throw std::runtime_error("classifier: missing or malformed field '" + field + "'");
}

int readInt(const cv::FileNode& node, const char* field) {
  const cv::FileNode n = node[field];
  if (!n.isInt()) malformed(field);
  return static_cast<int>(n);
}

/// A rows x cols matrix (a vector: rows x 1 or 1 x rows), CV_32F or CV_64F.
void readMat(const cv::FileNode& node, const char* field, int rows, int cols, MatF& out) {
  const cv::FileNode n = node[field];
  if (n.empty() || !n.isMap()) malformed(field);
  cv::Mat m;
  try {
    cv::read(n, m, cv::Mat());
  } catch (const cv::Exception&) {
    malformed(field);
  }
  if (m.type() != CV_32F && m.type() != CV_64F) malformed(field);
  if (cols == 1 && m.rows == 1) m = m.t();
  if (m.rows != rows || m.cols != cols) malformed(field);
  if (!cv::checkRange(m)) malformed(field);  // NaN or infinite weights
  cv::Mat f;
  m.convertTo(f, CV_32F);
  out.resize(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) out(r, c) = f.at<float>(r, c);
}
void readVec(const cv::FileNode& node, const char* field, int rows, VecF& out) {
  MatF m;
  readMat(node, field, rows, 1, m);
  out = m.col(0);
}

cv::Mat toMat(const MatF& m) {
  RowsF rows = m;
  return cv::Mat(static_cast<int>(rows.rows()), static_cast<int>(rows.cols()), CV_32F, rows.data())
      .clone();
}
cv::Mat toMat(const VecF& v) {
  return cv::Mat(static_cast<int>(v.size()), 1, CV_32F, const_cast<float*>(v.data())).clone();
}

class NeuralNetwork final : public SignClassifier {
 public:
  explicit NeuralNetwork(const ClassifierParams& p) : params_(p), alpha_(p.nn.sigmoid_alpha) {}

  ClassifierKind kind() const override { return params_.kind; }
  int inputs() const override { return inputs_; }
  int classes() const override { return classes_; }

  TrainingReport train(const cv::Mat& x, const std::vector<int>& labels, int classes) override;
  void scores(const float* x, int n, std::vector<float>& out) const override;
  void write(cv::FileStorage& fs) const override;
  void read(const cv::FileNode& node) override;

 private:
  bool hasHidden() const { return params_.kind == ClassifierKind::kBackprop; }
  /// Output activations of one sample x (inputs_ floats) into out (classes_ floats); hidden is
  /// scratch for the backprop layer.
  void forward(const float* x, float* out, VecF& hidden) const;
  void trainDeltaRule(const SparseRows& x, const std::vector<int>& labels, std::mt19937_64& rng);
  void trainBackprop(const SparseRows& x, const std::vector<int>& labels, std::mt19937_64& rng);
  int trainLevenbergMarquardt(const RowsF& x, const std::vector<int>& labels);

  ClassifierParams params_;
  double alpha_;  ///< α of the sigmoid, as trained or read
  int inputs_ = 0;
  int classes_ = 0;
  int hidden_ = 0;  ///< 0 for the single-layer networks
  MatF w1_;         ///< first layer: (hidden_ or classes_) x inputs_
  VecF b1_;         ///< first layer biases
  MatF w2_;         ///< backprop output layer: classes_ x hidden_
  VecF b2_;
};

void NeuralNetwork::forward(const float* x, float* out, VecF& hidden) const {
  const float a = static_cast<float>(alpha_);
  const Eigen::Map<const VecF> xv(x, inputs_);
  Eigen::Map<VecF> y(out, classes_);
  if (hidden_ > 0) {
    hidden.resize(hidden_);
    hidden.noalias() = w1_ * xv;
    hidden += b1_;
    sigmoidInPlace(hidden, a);
    y.noalias() = w2_ * hidden;
    y += b2_;
  } else {
    y.noalias() = w1_ * xv;
    y += b1_;
  }
  sigmoidInPlace(y, a);
}

void NeuralNetwork::scores(const float* x, int n, std::vector<float>& out) const {
  CV_Assert(inputs_ > 0 && n == inputs_ && x != nullptr);
  out.resize(static_cast<std::size_t>(classes_));
  VecF hidden;  // allocates only for backprop
  forward(x, out.data(), hidden);
}

TrainingReport NeuralNetwork::train(const cv::Mat& x, const std::vector<int>& labels, int classes) {
  CV_Assert(!x.empty() && x.type() == CV_32F && x.dims == 2);
  CV_Assert(static_cast<std::size_t>(x.rows) == labels.size() && classes >= 1);
  for (const int l : labels) CV_Assert(l >= 0 && l < classes);
  const NnParams& nn = params_.nn;
  CV_Assert(nn.sigmoid_alpha > 0.0 && nn.learning_rate > 0.0 && nn.epochs >= 1);
  CV_Assert(nn.init_range >= 0.0 && nn.momentum >= 0.0 && nn.momentum < 1.0);
  CV_Assert(!hasHidden() || nn.hidden >= 1);
  CV_Assert(params_.kind != ClassifierKind::kLevenbergMarquardt || nn.lm_max_iterations >= 1);
  const auto start = std::chrono::steady_clock::now();

  const int samples = x.rows;
  alpha_ = nn.sigmoid_alpha;
  inputs_ = x.cols;
  classes_ = classes;
  hidden_ = hasHidden() ? nn.hidden : 0;
  RowsF xs(samples, inputs_);
  for (int r = 0; r < samples; ++r)
    std::copy_n(x.ptr<float>(r), inputs_, xs.data() + static_cast<Eigen::Index>(r) * inputs_);

  std::mt19937_64 rng(params_.seed);
  const int first = hidden_ > 0 ? hidden_ : classes_;
  w1_.resize(first, inputs_);
  b1_.resize(first);
  fillUniform(w1_, nn.init_range, rng);
  fillUniform(b1_, nn.init_range, rng);
  if (hidden_ > 0) {
    w2_.resize(classes_, hidden_);
    b2_.resize(classes_);
    fillUniform(w2_, nn.init_range, rng);
    fillUniform(b2_, nn.init_range, rng);
  } else {
    w2_.resize(0, 0);
    b2_.resize(0);
  }

  TrainingReport report;
  report.samples = samples;
  switch (params_.kind) {
    case ClassifierKind::kDeltaRule:
      trainDeltaRule(SparseRows(xs), labels, rng);
      report.epochs = nn.epochs;
      break;
    case ClassifierKind::kBackprop:
      trainBackprop(SparseRows(xs), labels, rng);
      report.epochs = nn.epochs;
      break;
    default:
      report.epochs = trainLevenbergMarquardt(xs, labels);
      break;
  }

  // Error and misclassification with the final weights, in one full pass (same code as scores).
  double error = 0.0;
  int wrong = 0;
  VecF y(classes_), e(classes_), hidden;
  for (int s = 0; s < samples; ++s) {
    forward(xs.row(s).data(), y.data(), hidden);
    e = -y;
    e[labels[s]] += 1.0f;
    error += 0.5 * static_cast<double>(e.squaredNorm());
    Eigen::Index best = 0;
    y.maxCoeff(&best);
    if (best != labels[s]) ++wrong;
  }
  report.train_error = error / samples;
  report.train_misclassified = static_cast<double>(wrong) / samples;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void NeuralNetwork::trainDeltaRule(const SparseRows& x, const std::vector<int>& labels,
                                   std::mt19937_64& rng) {
  const float a = static_cast<float>(alpha_);
  const float rate = static_cast<float>(params_.nn.learning_rate);
  std::vector<int> order(labels.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  VecF y(classes_), d(classes_);
  for (int epoch = 0; epoch < params_.nn.epochs; ++epoch) {
    if (params_.nn.shuffle) shuffleOrder(order, rng);
    for (const int s : order) {
      y = b1_;
      accumulateColumns(w1_, x, s, y.data());
      sigmoidInPlace(y, a);
      // δ = lr (t − y) α y (1 − y), t one-hot.
      d = -y;
      d[labels[s]] += 1.0f;
      d.array() *= (rate * a) * y.array() * (1.0f - y.array());
      updateColumns(w1_, x, s, d.data());
      b1_ += d;
    }
  }
}

void NeuralNetwork::trainBackprop(const SparseRows& x, const std::vector<int>& labels,
                                  std::mt19937_64& rng) {
  const float a = static_cast<float>(alpha_);
  const float rate = static_cast<float>(params_.nn.learning_rate);
  const float momentum = static_cast<float>(params_.nn.momentum);
  // AForge BackPropagationLearning: update = lr·m·update + lr·(1 − m)·δ·input (its momentum
  // term is scaled by the learning rate too); weight += update.
  const float keep = rate * momentum;
  const float step = rate * (1.0f - momentum);
  std::vector<int> order(labels.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  VecF h(hidden_), y(classes_), dOut(classes_), dHid(hidden_);
  MatF u1, u2;
  VecF ub1, ub2;
  if (momentum > 0.0f) {
    u1 = MatF::Zero(hidden_, inputs_);
    u2 = MatF::Zero(classes_, hidden_);
    ub1 = VecF::Zero(hidden_);
    ub2 = VecF::Zero(classes_);
  }
  for (int epoch = 0; epoch < params_.nn.epochs; ++epoch) {
    if (params_.nn.shuffle) shuffleOrder(order, rng);
    for (const int s : order) {
      h = b1_;
      accumulateColumns(w1_, x, s, h.data());
      sigmoidInPlace(h, a);
      y.noalias() = w2_ * h;
      y += b2_;
      sigmoidInPlace(y, a);
      // Errors of both layers first, with the old output weights (AForge CalculateError).
      dOut = -y;
      dOut[labels[s]] += 1.0f;
      dOut.array() *= a * y.array() * (1.0f - y.array());
      dHid.noalias() = w2_.transpose() * dOut;
      dHid.array() *= a * h.array() * (1.0f - h.array());
      if (momentum > 0.0f) {
        u2 *= keep;
        u2.noalias() += (step * dOut) * h.transpose();
        ub2 = keep * ub2 + step * dOut;
        u1 *= keep;
        dHid *= step;
        updateColumns(u1, x, s, dHid.data());
        ub1 = keep * ub1 + dHid;
        w2_ += u2;
        b2_ += ub2;
        w1_ += u1;
        b1_ += ub1;
      } else {
        dOut *= step;
        dHid *= step;
        w2_.noalias() += dOut * h.transpose();
        b2_ += dOut;
        updateColumns(w1_, x, s, dHid.data());
        b1_ += dHid;
      }
    }
  }
}

int NeuralNetwork::trainLevenbergMarquardt(const RowsF& x, const std::vector<int>& labels) {
  const int samples = static_cast<int>(x.rows());
  const int iterations = std::min(params_.nn.epochs, params_.nn.lm_max_iterations);
  MatD xa(samples, inputs_ + 1);
  xa.leftCols(inputs_) = x.cast<double>();
  xa.col(inputs_).setOnes();
  int most = 0;
  VecD t(samples);
  // A single layer's outputs decouple under summed squared error: one small problem each.
  for (int k = 0; k < classes_; ++k) {
    for (int s = 0; s < samples; ++s) t[s] = labels[s] == k ? 1.0 : 0.0;
    VecD w(inputs_ + 1);
    w.head(inputs_) = w1_.row(k).transpose().cast<double>();
    w[inputs_] = b1_[k];
    NeuronFit fit(xa, t, alpha_);
    Eigen::LevenbergMarquardt<NeuronFit> lm(fit);
    // Our own iteration cap below; the evaluation cap only guards the inner step search.
    lm.setMaxfev(40 * iterations + 40);
    int run = 0;
    Eigen::LevenbergMarquardtSpace::Status status = lm.minimizeInit(w);
    // ImproperInputParameters: MINPACK refused (e.g. zero residual at the start); keep w.
    while (status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters && run < iterations) {
      VecD previous = w;
      status = lm.minimizeOneStep(w);
      ++run;
      if (!w.allFinite()) {
        w = previous;
        break;
      }
      if (status != Eigen::LevenbergMarquardtSpace::Running) break;
    }
    most = std::max(most, run);
    w1_.row(k) = w.head(inputs_).cast<float>().transpose();
    b1_[k] = static_cast<float>(w[inputs_]);
  }
  return most;
}

void NeuralNetwork::write(cv::FileStorage& fs) const {
  fs << "kind" << toString(params_.kind);
  fs << "inputs" << inputs_;
  fs << "classes" << classes_;
  fs << "hidden" << hidden_;
  fs << "sigmoid_alpha" << alpha_;
  fs << "w1" << toMat(w1_);
  fs << "b1" << toMat(b1_);
  if (hidden_ > 0) {
    fs << "w2" << toMat(w2_);
    fs << "b2" << toMat(b2_);
  }
}

void NeuralNetwork::read(const cv::FileNode& node) {
  if (node.empty() || !node.isMap())
    throw std::runtime_error("classifier: node is missing or not a map");
  const cv::FileNode kindNode = node["kind"];
  if (!kindNode.isString()) malformed("kind");
  const std::string kindName = static_cast<std::string>(kindNode);
  if (kindName != toString(params_.kind))
    throw std::runtime_error("classifier: field 'kind' is '" + kindName + "', expected '" +
                             toString(params_.kind) + "'");
  const int inputs = readInt(node, "inputs");
  const int classes = readInt(node, "classes");
  const int hidden = readInt(node, "hidden");
  if (inputs < 1) malformed("inputs");
  if (classes < 1) malformed("classes");
  if (hasHidden() ? hidden < 1 : hidden != 0) malformed("hidden");
  const cv::FileNode alphaNode = node["sigmoid_alpha"];
  if (!alphaNode.isReal() && !alphaNode.isInt()) malformed("sigmoid_alpha");
  const double alpha = static_cast<double>(alphaNode);
  if (!std::isfinite(alpha) || alpha <= 0.0) malformed("sigmoid_alpha");

  // Into temporaries first, so a failed read leaves this network as it was.
  const int first = hidden > 0 ? hidden : classes;
  MatF w1, w2;
  VecF b1, b2;
  readMat(node, "w1", first, inputs, w1);
  readVec(node, "b1", first, b1);
  if (hidden > 0) {
    readMat(node, "w2", classes, hidden, w2);
    readVec(node, "b2", classes, b2);
  }
  inputs_ = inputs;
  classes_ = classes;
  hidden_ = hidden;
  alpha_ = alpha;
  params_.nn.sigmoid_alpha = alpha;
  if (hidden > 0) params_.nn.hidden = hidden;
  w1_ = std::move(w1);
  b1_ = std::move(b1);
  w2_ = std::move(w2);
  b2_ = std::move(b2);
}

}  // namespace

std::unique_ptr<SignClassifier> makeNeuralNetwork(const ClassifierParams& p) {
  CV_Assert(isNeuralNetwork(p.kind));
  return std::make_unique<NeuralNetwork>(p);
}

}  // namespace ades::pipeline::detail
