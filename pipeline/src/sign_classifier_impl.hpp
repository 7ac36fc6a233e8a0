#pragma once
// Internal: the two families of classifiers behind makeSignClassifier.
#include <memory>

#include "ades/pipeline/sign_classifier.hpp"

namespace ades::pipeline::detail {

std::unique_ptr<SignClassifier> makeNeuralNetwork(const ClassifierParams& p);  // sign_nn.cpp
std::unique_ptr<SignClassifier> makeSvm(const ClassifierParams& p);            // sign_svm.cpp

}  // namespace ades::pipeline::detail
