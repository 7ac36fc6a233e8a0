#pragma once
/// The peer baseline a practitioner would use instead of the thesis' GA, on the same Eq. 4.1
/// red mask: cv::HoughCircles for circles, cv::approxPolyDP on the mask's contours for
/// vertex-up triangles.
#include <memory>

#include "ades/pipeline/sign_binarization.hpp"
#include "ades/pipeline/sign_extraction.hpp"
#include "ades/pipeline/sign_types.hpp"

namespace ades::pipeline {

struct PeerSignParams {
  BinarizationParams binarization;
  TrackingParams tracking;
  ExtractionParams extraction;
  bool extract = true;  ///< fill SignDetection::crop
  // The detectors' own settings are added here by their implementation.
};

std::unique_ptr<SignDetector> makePeerSignDetector(const PeerSignParams& p = {});

}  // namespace ades::pipeline
