#include "ades/harness/methods.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ades/pipeline/lane_peers.hpp"

namespace ades::harness {
namespace {

std::unique_ptr<pipeline::LaneTracker> hmm() {
  return pipeline::makeHmmTracker();
}

std::unique_ptr<pipeline::LaneTracker> hmmAdaptive() {
  pipeline::HmmTrackerParams p;
  p.adaptive_emission = true;  // Section 6's future work, an option
  return pipeline::makeHmmTracker(p);
}

pipeline::MhtParams adaptiveRemapParams() {
  pipeline::MhtParams p;
  p.remap.adaptive = true;
  return p;
}

template <class Entry>
const Entry* findIn(const std::vector<Entry>& list, const std::string& name) {
  const auto it =
      std::find_if(list.begin(), list.end(), [&](const Entry& e) { return e.name == name; });
  return it == list.end() ? nullptr : &*it;
}

}  // namespace

const std::vector<LaneDetectorEntry>& laneDetectors() {
  static const std::vector<LaneDetectorEntry> kList = {
      {"mht", [] { return pipeline::makeMhtDetector(); }},
      {"mht_adaptive", [] { return pipeline::makeMhtDetector(adaptiveRemapParams()); }},
      {"mht_robust", [] { return pipeline::makeMhtDetector(pipeline::robustMhtParams()); }},
      {"classical", [] { return pipeline::makeClassicalDetector(); }},
      {"houghp", [] { return pipeline::makeHoughPDetector(); }},
      {"udacity", [] { return pipeline::makeUdacityDetector(); }},
  };
  return kList;
}

const std::vector<LaneMethod>& laneMethods() {
  using R = TrackReport;
  // The shipped method first: it is what a user of the pipeline gets.
  static const std::vector<LaneMethod> kList = {
      {"mht_robust_hmm", "mht_robust", hmm, R::kReported, "", true,
       "shipped: the robust MHT through the thesis' HMM, confirmed tracks, curved polylines"},
      {"mht", "mht", nullptr, R::kAll, "none", true,
       "thesis: multiresolution Hough transform, Table 3.2 remap (Section 3.1.2)"},
      {"classical", "classical", nullptr, R::kAll, "", true,
       "thesis: classical whole-ROI Hough, the baseline of Section 3.2.2"},
      {"mht_hmm", "mht", hmm, R::kAll, "hmm", false,
       "thesis: the MHT through the HMM tracker of Section 3.1.3"},
      {"mht_hmm_adaptive", "mht", hmmAdaptive, R::kAll, "hmm_adaptive", false,
       "study: the MHT + HMM with the emission updated on the fly (Section 6)"},
      {"mht_adaptive", "mht_adaptive", nullptr, R::kAll, "", false,
       "study: the MHT with the luminance-adaptive remap alone"},
      {"mht_robust", "mht_robust", nullptr, R::kAll, "", false,
       "study: robustMhtParams() untracked (adaptive remap, ridge check, curves)"},
      {"houghp", "houghp", nullptr, R::kAll, "", false,
       "peer: the common OpenCV recipe, Canny then HoughLinesP, segments grouped"},
      {"udacity", "udacity", nullptr, R::kAll, "", false,
       "peer: the Udacity course pipeline, HLS colour mask, Canny, HoughLinesP, one line a side"},
  };
  return kList;
}

const std::vector<SignDetectorEntry>& signDetectors() {
  static const std::vector<SignDetectorEntry> kList = {
      {"ga", [](const SignDetectorConfig& c) { return pipeline::makeGaSignDetector(c.ga, c.seed); },
       true, "thesis: Eq. 4.1 red mask, GA template fit, radial symmetry, tracking (Chapter 4)"},
      {"peer", [](const SignDetectorConfig& c) { return pipeline::makePeerSignDetector(c.peer); },
       false, "peer: OpenCV HoughCircles and approxPolyDP on the same red mask"},
  };
  return kList;
}

const LaneMethod* findLaneMethod(const std::string& name) {
  return findIn(laneMethods(), name);
}
const LaneDetectorEntry* findLaneDetector(const std::string& name) {
  return findIn(laneDetectors(), name);
}
const SignDetectorEntry* findSignDetector(const std::string& name) {
  return findIn(signDetectors(), name);
}

std::string signMetricsKey(const std::string& detector) {
  return detector == "ga" ? "signs" : "signs_" + detector;
}

bool MethodSelection::hasLane(const std::string& name) const {
  return std::find(lanes.begin(), lanes.end(), name) != lanes.end();
}
bool MethodSelection::hasSign(const std::string& name) const {
  return std::find(signs.begin(), signs.end(), name) != signs.end();
}

std::string MethodSelection::str() const {
  std::string s;
  for (const auto& n : lanes) s += (s.empty() ? "" : ",") + n;
  for (const auto& n : signs) s += (s.empty() ? "" : ",") + n;
  return s;
}

MethodSelection defaultMethods() {
  MethodSelection s;
  for (const auto& m : laneMethods())
    if (m.by_default) s.lanes.push_back(m.name);
  for (const auto& d : signDetectors())
    if (d.by_default) s.signs.push_back(d.name);
  return s;
}

MethodSelection allMethods() {
  MethodSelection s;
  for (const auto& m : laneMethods()) s.lanes.push_back(m.name);
  for (const auto& d : signDetectors()) s.signs.push_back(d.name);
  return s;
}

std::vector<std::string> methodNames() {
  std::vector<std::string> out = {"all", "default"};
  for (const auto& m : laneMethods()) out.push_back(m.name);
  for (const auto& d : signDetectors()) out.push_back(d.name);
  return out;
}

MethodSelection parseMethods(const std::vector<std::string>& names) {
  std::vector<std::string> lanes, signs;
  auto add = [](std::vector<std::string>& v, const std::string& n) {
    if (std::find(v.begin(), v.end(), n) == v.end()) v.push_back(n);
  };
  for (const std::string& n : names) {
    if (n == "all" || n == "default") {
      const MethodSelection s = n == "all" ? allMethods() : defaultMethods();
      for (const auto& l : s.lanes) add(lanes, l);
      for (const auto& d : s.signs) add(signs, d);
    } else if (findLaneMethod(n)) {
      add(lanes, n);
    } else if (findSignDetector(n)) {
      add(signs, n);
    } else {
      std::string list;
      for (const auto& k : methodNames()) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown method '" + n + "'; expected one of: " + list);
    }
  }
  // Registry order, whatever order the names came in.
  MethodSelection s;
  for (const auto& m : laneMethods())
    if (std::find(lanes.begin(), lanes.end(), m.name) != lanes.end()) s.lanes.push_back(m.name);
  for (const auto& d : signDetectors())
    if (std::find(signs.begin(), signs.end(), d.name) != signs.end()) s.signs.push_back(d.name);
  return s;
}

std::string methodsMarkdown() {
  std::ostringstream s;
  s << "| name | kind | default | what it is |\n|---|---|---|---|\n";
  for (const auto& m : laneMethods())
    s << "| `" << m.name << "` | lanes | " << (m.by_default ? "yes" : "no") << " | " << m.summary
      << " |\n";
  for (const auto& d : signDetectors())
    s << "| `" << d.name << "` | signs | " << (d.by_default ? "yes" : "no") << " | " << d.summary
      << " |\n";
  return s.str();
}

std::string methodsText() {
  std::ostringstream s;
  for (const auto& m : laneMethods())
    s << m.name << "\tlanes\t" << (m.by_default ? "yes" : "no") << "\t" << m.summary << "\n";
  for (const auto& d : signDetectors())
    s << d.name << "\tsigns\t" << (d.by_default ? "yes" : "no") << "\t" << d.summary << "\n";
  return s.str();
}

}  // namespace ades::harness
