// Thesis Section 5.1.5: SVM classifiers of sign features (cv::ml::SVM), one-vs-rest so that
// every class gets a margin and the "unknown" threshold applies as for the networks.
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "sign_classifier_impl.hpp"

namespace ades::pipeline::detail {
namespace {

/// SMO iterations at most: enough to converge on a few thousand crops, bounded in time (ours).
constexpr int kMaxIterations = 20000;
constexpr double kEpsilon = 1e-6;

std::runtime_error fieldError(const std::string& field) {
  return std::runtime_error("missing or malformed field '" + field + "'");
}

int readInt(const cv::FileNode& node, const std::string& field) {
  const cv::FileNode n = node[field];
  if (n.empty() || !n.isInt()) throw fieldError(field);
  return int(n);
}

std::string readString(const cv::FileNode& node, const std::string& field) {
  const cv::FileNode n = node[field];
  if (n.empty() || !n.isString()) throw fieldError(field);
  return std::string(n);
}

class SvmClassifier final : public SignClassifier {
 public:
  explicit SvmClassifier(const ClassifierParams& p) : p_(p) {
    CV_Assert(p.kind == ClassifierKind::kSvmLinear || p.kind == ClassifierKind::kSvmPoly ||
              p.kind == ClassifierKind::kSvmRbf);
  }

  ClassifierKind kind() const override { return p_.kind; }
  int inputs() const override { return inputs_; }
  int classes() const override { return classes_; }

  TrainingReport train(const cv::Mat& x, const std::vector<int>& labels, int classes) override {
    CV_Assert(x.type() == CV_32FC1 && x.rows > 0 && x.cols > 0);
    CV_Assert(int(labels.size()) == x.rows);
    // One-vs-rest needs a rest: two classes at least.
    CV_Assert(classes >= 2);
    std::vector<int> count(size_t(classes), 0);
    for (const int l : labels) {
      CV_Assert(l >= 0 && l < classes);
      ++count[size_t(l)];
    }
    for (const int c : count) CV_Assert(c > 0);  // every class needs a positive sample

    const auto t0 = std::chrono::steady_clock::now();
    // Standardized inputs (ours, libsvm's advice): the SURF grid's shares are ~0.01, far
    // below what a default γ and C can separate.
    std::vector<float> mean(size_t(x.cols), 0.0f), inv_std(size_t(x.cols), 1.0f);
    cv::Mat xc = x.clone();
    if (p_.svm.standardize) {
      for (int j = 0; j < x.cols; ++j) {
        cv::Scalar m, sd;
        cv::meanStdDev(x.col(j), m, sd);
        mean[size_t(j)] = float(m[0]);
        inv_std[size_t(j)] = sd[0] > 1e-9 ? float(1.0 / sd[0]) : 1.0f;
      }
      for (int i = 0; i < xc.rows; ++i) {
        float* r = xc.ptr<float>(i);
        for (int j = 0; j < xc.cols; ++j) r[j] = (r[j] - mean[size_t(j)]) * inv_std[size_t(j)];
      }
    }
    std::vector<cv::Ptr<cv::ml::SVM>> svms;
    std::vector<float> signs;
    for (int k = 0; k < classes; ++k) {
      cv::Mat y(xc.rows, 1, CV_32SC1);
      for (int i = 0; i < xc.rows; ++i) y.at<int>(i) = labels[size_t(i)] == k ? 1 : -1;
      cv::Ptr<cv::ml::SVM> svm = makeUntrained(xc.cols);
      svm->train(cv::ml::TrainData::create(xc, cv::ml::ROW_SAMPLE, y));
      CV_Assert(svm->isTrained());
      // OpenCV's raw output is positive on the side of the smaller label in its own ordering;
      // rather than rely on that, orient by the training data: positives must score higher.
      double pos = 0.0, neg = 0.0;
      for (int i = 0; i < xc.rows; ++i) {
        const float r = svm->predict(xc.row(i), cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
        (labels[size_t(i)] == k ? pos : neg) += r;
      }
      pos /= count[size_t(k)];
      neg /= double(xc.rows - count[size_t(k)]);
      signs.push_back(pos >= neg ? 1.0f : -1.0f);
      svms.push_back(svm);
    }
    install(xc.cols, classes, std::move(svms), std::move(signs), std::move(mean),
            std::move(inv_std));
    const auto t1 = std::chrono::steady_clock::now();

    TrainingReport r;
    r.train_error = std::numeric_limits<double>::quiet_NaN();
    r.epochs = 0;
    r.samples = xc.rows;
    r.seconds = std::chrono::duration<double>(t1 - t0).count();
    int wrong = 0;
    std::vector<float> s;
    for (int i = 0; i < x.rows; ++i) {
      scores(x.ptr<float>(i), x.cols, s);
      int best = 0;
      for (int k = 1; k < classes_; ++k)
        if (s[size_t(k)] > s[size_t(best)]) best = k;
      wrong += best != labels[size_t(i)] ? 1 : 0;
    }
    r.train_misclassified = double(wrong) / double(xc.rows);
    return r;
  }

  void scores(const float* x, int n, std::vector<float>& out) const override {
    CV_Assert(classes_ > 0 && n == inputs_);
    out.resize(size_t(classes_));
    if (p_.kind == ClassifierKind::kSvmLinear) {
      // w·x + b, already oriented: no Mat allocation per call.
      for (int k = 0; k < classes_; ++k) {
        const float* w = &w_[size_t(k) * size_t(inputs_)];
        double sum = b_[size_t(k)];
        for (int j = 0; j < n; ++j) sum += double(w[j]) * double(x[j]);
        out[size_t(k)] = float(sum);
      }
      return;
    }
    cv::Mat row(1, n, CV_32FC1);
    float* r = row.ptr<float>();
    for (int j = 0; j < n; ++j) r[j] = (x[j] - mean_[size_t(j)]) * inv_std_[size_t(j)];
    for (int k = 0; k < classes_; ++k)
      out[size_t(k)] = signs_[size_t(k)] *
                       svms_[size_t(k)]->predict(row, cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
  }

  void write(cv::FileStorage& fs) const override {
    CV_Assert(classes_ > 0);
    fs << "kind" << toString(p_.kind);
    fs << "inputs" << inputs_;
    fs << "classes" << classes_;
    fs << "signs" << signs_;
    fs << "scale_mean" << mean_;
    fs << "scale_inv_std" << inv_std_;
    for (int k = 0; k < classes_; ++k) {
      fs << ("svm_" + std::to_string(k)) << "{";
      svms_[size_t(k)]->write(fs);
      fs << "}";
    }
  }

  void read(const cv::FileNode& node) override {
    if (!node.isMap()) throw std::runtime_error("classifier is not a map");
    if (readString(node, "kind") != toString(p_.kind)) throw fieldError("kind");
    const int inputs = readInt(node, "inputs");
    if (inputs <= 0) throw fieldError("inputs");
    const int classes = readInt(node, "classes");
    if (classes < 2) throw fieldError("classes");
    std::vector<float> signs;
    try {
      const cv::FileNode n = node["signs"];
      if (n.empty() || !n.isSeq()) throw fieldError("signs");
      n >> signs;
    } catch (const cv::Exception&) {
      throw fieldError("signs");
    }
    if (int(signs.size()) != classes) throw fieldError("signs");
    for (const float s : signs)
      if (s != 1.0f && s != -1.0f) throw fieldError("signs");
    std::vector<float> mean, inv_std;
    for (auto [field, v] : {std::pair{"scale_mean", &mean}, std::pair{"scale_inv_std", &inv_std}}) {
      try {
        const cv::FileNode n = node[field];
        if (n.empty() || !n.isSeq()) throw fieldError(field);
        n >> *v;
      } catch (const cv::Exception&) {
        throw fieldError(field);
      }
      if (int(v->size()) != inputs) throw fieldError(field);
      for (const float f : *v)
        if (!std::isfinite(f)) throw fieldError(field);
    }
    std::vector<cv::Ptr<cv::ml::SVM>> svms;
    for (int k = 0; k < classes; ++k) {
      const std::string name = "svm_" + std::to_string(k);
      const cv::FileNode n = node[name];
      if (n.empty() || !n.isMap()) throw fieldError(name);
      cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
      try {
        svm->read(n);
      } catch (const cv::Exception&) {
        throw fieldError(name);
      }
      if (!svm->isTrained() || svm->getVarCount() != inputs || svm->getKernelType() != kernelType())
        throw fieldError(name);
      svms.push_back(svm);
    }
    // Everything parsed: only now replace the state, so a failed read leaves it untouched.
    install(inputs, classes, std::move(svms), std::move(signs), std::move(mean),
            std::move(inv_std));
  }

 private:
  int kernelType() const {
    switch (p_.kind) {
      case ClassifierKind::kSvmPoly:
        return cv::ml::SVM::POLY;
      case ClassifierKind::kSvmRbf:
        return cv::ml::SVM::RBF;
      default:
        return cv::ml::SVM::LINEAR;
    }
  }

  cv::Ptr<cv::ml::SVM> makeUntrained(int inputs) const {
    cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
    svm->setType(cv::ml::SVM::C_SVC);
    svm->setC(p_.svm.c);
    svm->setKernel(kernelType());
    const double gamma = p_.svm.gamma > 0.0 ? p_.svm.gamma : 1.0 / double(inputs);
    if (p_.kind == ClassifierKind::kSvmPoly) {
      svm->setDegree(p_.svm.degree);
      svm->setCoef0(p_.svm.coef0);
      svm->setGamma(gamma);
    } else if (p_.kind == ClassifierKind::kSvmRbf) {
      svm->setGamma(gamma);
    }
    svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                          kMaxIterations, kEpsilon));
    return svm;
  }

  void install(int inputs, int classes, std::vector<cv::Ptr<cv::ml::SVM>> svms,
               std::vector<float> signs, std::vector<float> mean, std::vector<float> inv_std) {
    std::vector<float> w;
    std::vector<double> b;
    if (p_.kind == ClassifierKind::kSvmLinear) {
      // Linear: decision = Σ α_i <sv_i, x> − ρ = w·x + b; fold the orientation in.
      w.assign(size_t(classes) * size_t(inputs), 0.0f);
      b.assign(size_t(classes), 0.0);
      for (int k = 0; k < classes; ++k) {
        const cv::ml::SVM& svm = *svms[size_t(k)];
        const cv::Mat sv = svm.getSupportVectors();
        cv::Mat alpha, idx;
        const double rho = svm.getDecisionFunction(0, alpha, idx);
        CV_Assert(sv.type() == CV_32FC1 && sv.cols == inputs);
        alpha.convertTo(alpha, CV_64F);
        std::vector<double> wk(size_t(inputs), 0.0);
        for (int i = 0; i < int(idx.total()); ++i) {
          const float* s = sv.ptr<float>(idx.at<int>(i));
          const double a = alpha.at<double>(i);
          for (int j = 0; j < inputs; ++j) wk[size_t(j)] += a * double(s[j]);
        }
        // Standardization folded in: w·((x − m) s) + b = (w s)·x + b − (w s)·m.
        const double sign = signs[size_t(k)];
        double shift = 0.0;
        for (int j = 0; j < inputs; ++j) {
          const double wj = sign * wk[size_t(j)] * double(inv_std[size_t(j)]);
          w[size_t(k) * size_t(inputs) + size_t(j)] = float(wj);
          shift += wj * double(mean[size_t(j)]);
        }
        b[size_t(k)] = -sign * rho - shift;
      }
    }
    inputs_ = inputs;
    classes_ = classes;
    svms_ = std::move(svms);
    signs_ = std::move(signs);
    w_ = std::move(w);
    b_ = std::move(b);
    mean_ = std::move(mean);
    inv_std_ = std::move(inv_std);
  }

  ClassifierParams p_;
  int inputs_ = 0;
  int classes_ = 0;
  std::vector<cv::Ptr<cv::ml::SVM>> svms_;  ///< one binary SVM per class (+1: the class)
  std::vector<float> signs_;                ///< ±1 per class: raw output times this is the margin
  std::vector<float> w_;                    ///< linear only: classes x inputs, oriented
  std::vector<double> b_;                   ///< linear only: per class, oriented
  std::vector<float> mean_, inv_std_;       ///< input standardization (identity when off)
};

}  // namespace

std::unique_ptr<SignClassifier> makeSvm(const ClassifierParams& p) {
  return std::make_unique<SvmClassifier>(p);
}

}  // namespace ades::pipeline::detail
