#include "ades/pipeline/sign_classifier.hpp"

#include <opencv2/core.hpp>

#include "sign_classifier_impl.hpp"

namespace ades::pipeline {

namespace {
struct KindName {
  ClassifierKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {
    {ClassifierKind::kDeltaRule, "delta_rule"},  {ClassifierKind::kBackprop, "backprop"},
    {ClassifierKind::kLevenbergMarquardt, "lm"}, {ClassifierKind::kSvmLinear, "svm_linear"},
    {ClassifierKind::kSvmPoly, "svm_poly"},      {ClassifierKind::kSvmRbf, "svm_rbf"}};
}  // namespace

const char* toString(ClassifierKind k) {
  for (const auto& e : kKinds)
    if (e.kind == k) return e.name;
  return "?";
}

std::optional<ClassifierKind> parseClassifierKind(const std::string& s) {
  for (const auto& e : kKinds)
    if (s == e.name) return e.kind;
  return std::nullopt;
}

bool isNeuralNetwork(ClassifierKind k) {
  return k == ClassifierKind::kDeltaRule || k == ClassifierKind::kBackprop ||
         k == ClassifierKind::kLevenbergMarquardt;
}

double matchThreshold(const ClassifierParams& p) {
  if (!std::isnan(p.match_threshold)) return p.match_threshold;
  return isNeuralNetwork(p.kind) ? 0.5 : -0.5;
}

std::unique_ptr<SignClassifier> makeSignClassifier(const ClassifierParams& p) {
  return isNeuralNetwork(p.kind) ? detail::makeNeuralNetwork(p) : detail::makeSvm(p);
}

}  // namespace ades::pipeline
