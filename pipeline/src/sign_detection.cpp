// The thesis' sign detector (Chapter 4): binarize (4.1.1), fit circle and triangle templates
// with a GA seeded from the red blobs (4.1.2), validate with the modified radial symmetry
// (4.1.3), merge, track and extract (4.1.4-4.1.6).
#include "ades/pipeline/sign_detection.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>

#include <opencv2/imgproc.hpp>

namespace ades::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kSin60 = kSqrt3 / 2.0;

// Sign geometry that turns a blob's box into a template scale (the rendered signs and the
// Vienna-convention ones alike): the middle of a circle's ring at 0.9 of its outer radius, a
// triangle's border 0.085 of its side wide.
constexpr double kRingMiddle = 0.9;
constexpr double kTriangleBorder = 0.085;
/// Circumradius of a triangle border's middle line, of the outer side: 1/√3 - border.
constexpr double kTriangleMiddle = 1.0 / kSqrt3 - kTriangleBorder;

constexpr int kMaxRuns = 8;  // tolerance N is capped here

/// Uniform and normal draws straight from the engine's bits: the standard distributions are
/// implementation-defined, these give the same numbers with every standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : e_(seed) {}
  void seed(std::uint64_t s) { e_.seed(s); }
  double uniform() { return static_cast<double>(e_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int index(int n) { return std::min(n - 1, static_cast<int>(uniform() * n)); }
  double normal() {  // Box-Muller
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 e_;
};

int shapeIndex(SignShape s) {
  return s == SignShape::kCircle ? 0 : 1;
}

/// 1 red, 0 not red, -1 outside the image.
int pixelAt(const cv::Mat& binary, const cv::Point2d& p) {
  if (!(p.x > -0.5 && p.y > -0.5 && p.x < binary.cols - 0.5 && p.y < binary.rows - 0.5)) return -1;
  const int x = std::clamp(cvRound(p.x), 0, binary.cols - 1);
  const int y = std::clamp(cvRound(p.y), 0, binary.rows - 1);
  return binary.ptr<uchar>(y)[x] != 0 ? 1 : 0;
}

bool isRed(const cv::Mat& binary, int x, int y) {
  return x >= 0 && y >= 0 && x < binary.cols && y < binary.rows && binary.ptr<uchar>(y)[x] != 0;
}

// --- 4.1.3 scans ---------------------------------------------------------------------------

/// A red run met by a scan: steps from the start pixel to its first red pixel and to the first
/// non-red one after it.
struct Run {
  int begin = 0;
  int end = 0;
  int thickness() const { return end - begin; }
};

/// Up to n red runs walking from p by the step (dx, dy), an axis or a diagonal. Along an axis a
/// step is red when the pixel is, or both its neighbours across the walk are, so a one-pixel
/// gap in a thin, blurred rim does not let the scan through; along a diagonal when the pixel
/// or one of the two it steps between is, so it cannot slip through an 8-connected rim (ours).
/// A run cut by the image border or by max_len ends there.
int scanRuns(const cv::Mat& binary, cv::Point p, int dx, int dy, int max_len, int n, Run* runs) {
  const bool diagonal = dx != 0 && dy != 0;
  int count = 0;
  bool in = false;
  int d = 0;
  for (; d <= max_len; ++d) {
    const int x = p.x + d * dx, y = p.y + d * dy;
    if (x < 0 || y < 0 || x >= binary.cols || y >= binary.rows) break;
    const bool red = isRed(binary, x, y) ||
                     (diagonal ? d > 0 && (isRed(binary, x - dx, y) || isRed(binary, x, y - dy))
                               : isRed(binary, x + dy, y + dx) && isRed(binary, x - dy, y - dx));
    if (red && !in) {
      if (count == n) break;
      runs[count].begin = d;
      in = true;
    } else if (!red && in) {
      runs[count++].end = d;
      in = false;
    }
  }
  if (in) runs[count++].end = d;
  return count;
}

/// The run among runs[0..n) whose inner edge lies closest to distance r (axis steps).
const Run& closestRun(const Run* runs, int n, double r) {
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (std::abs(runs[i].begin - 0.5 - r) < std::abs(runs[best].begin - 0.5 - r)) best = i;
  return runs[best];
}

/// Rim thickness from the runs' widths across it: the mean of those within `spread` times the
/// thinnest (a rim that merges with red behind the sign in some directions is measured in the
/// others); agree counts them.
double rimThickness(std::initializer_list<double> widths, double spread, int& agree) {
  const double thinnest = std::max(1.0, std::min(widths));
  double sum = 0.0;
  agree = 0;
  for (double w : widths)
    if (w <= spread * thinnest) {
      sum += w;
      ++agree;
    }
  return sum / std::max(1, agree);
}

/// Points on red among n on a circle.
int circleRed(const cv::Mat& binary, const cv::Point2d& c, double r, int n) {
  int red = 0;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n;
    red += pixelAt(binary, c + r * cv::Point2d(std::cos(t), std::sin(t))) == 1;
  }
  return red;
}

/// Points on red among n per side of a vertex-up triangle (corners left out).
int triangleRed(const cv::Mat& binary, double xc, double base_y, double side, int n) {
  const cv::Point2d v[3] = {
      {xc, base_y - side * kSin60}, {xc + side / 2.0, base_y}, {xc - side / 2.0, base_y}};
  int red = 0;
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < n; ++k)
      red += pixelAt(binary, v[s] + (k + 0.5) / n * (v[(s + 1) % 3] - v[s])) == 1;
  return red;
}

/// The interior is sampled on the inner outline shrunk to these fractions about the centre.
constexpr double kInteriorAt[] = {0.25, 0.5, 0.75};

/// Red share of a disc of radius r about c.
double circleInteriorRed(const cv::Mat& binary, const cv::Point2d& c, double r, int n) {
  int red = 0;
  for (double f : kInteriorAt) red += circleRed(binary, c, f * r, n);
  return red / (3.0 * n);
}

/// Red share of a vertex-up triangle (side, centroid (xc, cy)).
double triangleInteriorRed(const cv::Mat& binary, double xc, double cy, double side, int n) {
  int red = 0;
  for (double f : kInteriorAt)
    red += triangleRed(binary, xc, cy + f * side * kSqrt3 / 6.0, f * side, n);
  return red / (9.0 * n);
}

/// Red within 1 px of p along the unit normal nrm: the rims of far signs are 1-2 px wide, so a
/// point half a pixel off the middle line still counts (ours).
bool redNear(const cv::Mat& binary, const cv::Point2d& p, const cv::Point2d& nrm) {
  return pixelAt(binary, p) == 1 || pixelAt(binary, p + nrm) == 1 || pixelAt(binary, p - nrm) == 1;
}

/// The thesis' score (Figure 4.8b): points on red among n on the ring's middle circle.
int circleScore(const cv::Mat& binary, const cv::Point2d& c, double r, int n) {
  int score = 0;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n;
    const cv::Point2d nrm(std::cos(t), std::sin(t));
    score += redNear(binary, c + r * nrm, nrm);
  }
  return score;
}

/// The thesis' score (Figure 4.11b): points on red along the border's middle line, n per side
/// (corners left out).
int triangleScore(const cv::Mat& binary, double xc, double base_y, double side, int n) {
  const cv::Point2d v[3] = {
      {xc, base_y - side * kSin60}, {xc + side / 2.0, base_y}, {xc - side / 2.0, base_y}};
  int score = 0;
  for (int s = 0; s < 3; ++s) {
    const cv::Point2d e = v[(s + 1) % 3] - v[s];
    const cv::Point2d nrm = cv::Point2d(e.y, -e.x) / cv::norm(e);
    for (int k = 0; k < n; ++k) score += redNear(binary, v[s] + (k + 0.5) / n * e, nrm);
  }
  return score;
}

// --- GA ------------------------------------------------------------------------------------

double scaleOf(const Chromosome& c) {
  return std::sqrt(std::abs(c.coeffs[0] * c.coeffs[4] - c.coeffs[1] * c.coeffs[3]));
}

cv::Point2d centreOf(const Chromosome& c) {
  return transformPoint(c, {0.0, 0.0});
}

Chromosome makeChromosome(double a, const cv::Point2d& centre) {
  Chromosome c;
  c.coeffs = {a, 0.0, centre.x, 0.0, a, centre.y, 0.0, 0.0};
  return c;
}

/// Where a sign may be, from the binary image's contours: a red blob's outer box, or the box
/// of a hole in red (the sign's white interior, also when its rim merges with red behind it).
struct SeedBox {
  cv::Rect2d box;  ///< px, edges: the blob's outer box, or the hole's (non-red) box
  bool hole = false;
};

/// Inner size over outer size of the rims: the ring's inner radius 0.8 of the outer; a
/// triangle's inner side 1 - 2√3·0.085 of the outer.
constexpr double kRingInner = 0.8;
constexpr double kTriangleInner = 1.0 - 2.0 * kSqrt3 * kTriangleBorder;

/// The template a seed box suggests: centre and scale from the box's size.
Chromosome boxSeed(SignShape shape, const SeedBox& s) {
  const cv::Rect2d& b = s.box;
  const double cx = b.x + b.width / 2.0 - 0.5;  // pixel centres are at integers
  if (shape == SignShape::kCircle) {
    const double r = (b.width + b.height) / 4.0 / (s.hole ? kRingInner : 1.0);
    return makeChromosome(kRingMiddle * r, {cx, b.y + b.height / 2.0 - 0.5});
  }
  const double k = s.hole ? kTriangleInner : 1.0;
  const double side = (b.width + b.height / kSin60) / 2.0 / k;
  // Centroid: a third of the height above the base, the box's lower edge.
  const double base = b.y + b.height - 0.5;
  return makeChromosome(kTriangleMiddle * side, {cx, base - k * side * kSqrt3 / 6.0});
}

struct Individual {
  Chromosome c;
  int niche = -1;  ///< -1: a random individual on its own
};

struct Niche {
  cv::Point2d centre;
  double scale = 0.0;
  std::vector<Chromosome> members;  ///< initial: carried from the last frame, then seeds
  bool seeded = false;              ///< has a seed of this frame
};

class GaSignDetector final : public SignDetector {
 public:
  GaSignDetector(const SignDetectorParams& p, std::uint64_t seed)
      : p_(p),
        seed_(seed),
        rng_(seed),
        binarizer_(p.binarization),
        tracks_(p.tracking),
        templates_{makeTemplate(SignShape::kCircle), makeTemplate(SignShape::kTriangle)} {
    CV_Assert(p.ga.population > 0 && p.ga.epochs >= 0);
    CV_Assert(p.ga.min_radius_px > 0 && p.ga.max_radius_px > p.ga.min_radius_px);
    CV_Assert(p.ga.niche_size >= 1 && p.ga.min_niche_size >= 1);
    CV_Assert(p.symmetry.tolerance >= 1);
  }

  SignResult detect(const cv::Mat& bgr) override {
    CV_Assert(!bgr.empty() && bgr.type() == CV_8UC3);
    bgr_ = bgr;
    SignResult out;
    binarizer_.apply(bgr, binary_);
    // In the dark Eq. 4.3 puts α, β near 1, where sensor noise passes Eq. 4.1 (ours).
    if (std::min(binarizer_.alpha(), binarizer_.beta()) < p_.denoise_below) {
      cv::medianBlur(binary_, denoised_, 3);
      std::swap(binary_, denoised_);
    }
    out.l_mean = binarizer_.lMean();
    out.alpha = binarizer_.alpha();
    out.beta = binarizer_.beta();
    findSeeds();

    std::vector<SignDetection> dets;
    for (const SignShape shape : {SignShape::kCircle, SignShape::kTriangle}) runShape(shape, dets);

    // One detection per sign: the best-validated first (symmetry score of its maximum, then
    // GA fitness), others overlapping it dropped.
    std::stable_sort(dets.begin(), dets.end(), [&](const SignDetection& a, const SignDetection& b) {
      const double sa = a.symmetry_score / maxScore(a.shape);
      const double sb = b.symmetry_score / maxScore(b.shape);
      if (sa != sb) return sa > sb;
      return a.fitness / maxFitness(a.shape) > b.fitness / maxFitness(b.shape);
    });
    for (const SignDetection& d : dets) {
      const bool dup = std::any_of(out.signs.begin(), out.signs.end(), [&](const SignDetection& k) {
        return boxIou(k.bbox, d.bbox) >= p_.merge_iou;
      });
      if (!dup) out.signs.push_back(d);
    }
    tracks_.assign(out.signs);
    if (p_.extract)
      for (SignDetection& d : out.signs)
        if (!extractSign(bgr, d.bbox, d.shape, out.l_mean, d.crop, p_.extraction)) d.crop.release();
    bgr_.release();
    return out;
  }

  void reset() override {
    rng_.seed(seed_);
    binarizer_.reset();
    tracks_.reset();
    for (auto& c : carried_) c.clear();
  }

  const char* name() const override { return "ga"; }

 private:
  double maxScore(SignShape s) const {
    return s == SignShape::kCircle ? p_.symmetry.circle_points : 3.0 * p_.symmetry.triangle_points;
  }
  double maxFitness(SignShape s) const {
    const SignTemplate& t = templates_[shapeIndex(s)];
    return static_cast<double>(t.red.size() + t.non_red.size());
  }

  /// Seed boxes from the contours of the binary image (one pass: the outer boundaries are its
  /// connected components, the inner ones their holes) of plausible size and aspect.
  void findSeeds() {
    seeds_.clear();
    cv::findContours(binary_, contours_, hierarchy_, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    const double min_d = 2.0 * p_.ga.min_radius_px * kRingInner / kRingMiddle;
    const double max_d = 2.0 * p_.ga.max_radius_px / kRingMiddle;
    auto plausible = [&](const cv::Rect2d& b) {
      const double aspect = b.width / b.height;
      return std::max(b.width, b.height) >= min_d && std::max(b.width, b.height) <= max_d &&
             aspect <= p_.ga.max_blob_aspect && aspect * p_.ga.max_blob_aspect >= 1.0;
    };
    holes_.clear();
    for (size_t i = 0; i < contours_.size(); ++i) {
      const cv::Rect r = cv::boundingRect(contours_[i]);
      if (hierarchy_[i][3] >= 0) {
        // A hole's contour runs on the red pixels around it: the hole is 1 px inside.
        const cv::Rect2d hole(r.x + 1, r.y + 1, r.width - 2, r.height - 2);
        if (std::max(hole.width, hole.height) >= min_d / 4) holes_.push_back({hole, i});
        if (plausible(hole)) seeds_.push_back({hole, true});
      } else if (plausible(r) && cv::countNonZero(binary_(r)) <= p_.ga.max_blob_fill * r.area()) {
        seeds_.push_back({r, false});
      }
    }
    // A prohibition bar cuts the white disc in two: two holes of one blob a bar's width apart
    // make a seed together (ours).
    // Swept by x, so a noisy binary with thousands of holes stays linear-ish.
    std::stable_sort(holes_.begin(), holes_.end(),
                     [](const auto& a, const auto& b) { return a.first.x < b.first.x; });
    for (size_t i = 0; i < holes_.size(); ++i) {
      const cv::Rect2d& a = holes_[i].first;
      const double reach = std::max(2.0, 0.2 * max_d);
      for (size_t j = i + 1; j < holes_.size() && holes_[j].first.x <= a.br().x + reach; ++j) {
        if (hierarchy_[holes_[i].second][3] != hierarchy_[holes_[j].second][3]) continue;
        const cv::Rect2d& b = holes_[j].first;
        const double gap = std::max(2.0, 0.2 * std::max({a.width, a.height, b.width, b.height}));
        const cv::Rect2d grown(a.x - gap, a.y - gap, a.width + 2 * gap, a.height + 2 * gap);
        if ((grown & b).area() <= 0) continue;
        const cv::Rect2d u = a | b;
        if (plausible(u)) seeds_.push_back({u, true});
      }
    }
  }

  /// Inner radius (circle) or inner circumradius (triangle) of a template of scale a.
  static double innerRadius(SignShape shape, double a) {
    return shape == SignShape::kCircle ? a * kRingInner / kRingMiddle
                                       : a / kTriangleMiddle * kTriangleInner / kSqrt3;
  }

  double clampScale(double a) const {
    return std::clamp(a, p_.ga.min_radius_px, p_.ga.max_radius_px);
  }

  /// The chromosome with a, c, f (and with full_transform the other five) perturbed.
  void mutate(Chromosome& c) {
    auto& k = c.coeffs;
    const double a = scaleOf(c);
    if (rng_.uniform() < 0.5) {  // shift
      k[2] += p_.ga.mutation_shift * a * rng_.normal();
      k[5] += p_.ga.mutation_shift * a * rng_.normal();
    } else {  // scale about the template's centre
      const cv::Point2d ctr = centreOf(c);
      const double f = std::exp(p_.ga.mutation_scale * rng_.normal());
      const double na = clampScale(a * f);
      k[0] *= na / a;
      k[4] = p_.ga.full_transform ? k[4] * na / a : k[0];
      k[1] *= na / a;
      k[3] *= na / a;
      k[2] = ctr.x;
      k[5] = ctr.y;
    }
    if (p_.ga.full_transform) {  // rotation, shear and perspective, small
      k[1] += 0.5 * p_.ga.mutation_scale * a * rng_.normal();
      k[3] += 0.5 * p_.ga.mutation_scale * a * rng_.normal();
      k[6] += 0.25 * p_.ga.mutation_scale * rng_.normal();
      k[7] += 0.25 * p_.ga.mutation_scale * rng_.normal();
    }
  }

  /// A copy spread by sigma (of the scale a) in position and in log scale.
  Chromosome jittered(const Chromosome& c, double sigma) {
    Chromosome j = c;
    const double a = scaleOf(c);
    const double f = std::exp(sigma * rng_.normal());
    for (int i : {0, 1, 3, 4}) j.coeffs[i] *= f;
    j.coeffs[2] += sigma * a * rng_.normal();
    j.coeffs[5] += sigma * a * rng_.normal();
    return j;
  }

  void evaluate(SignShape shape, Chromosome& c) const {
    c.fitness = evaluateFitness(templates_[shapeIndex(shape)], c, binary_);
  }

  /// Niches from the carried chromosomes (tracks first), then the seed boxes by how much
  /// lighter their interior is than their rim; a chromosome or seed within half a scale of a
  /// niche's centre joins it.
  std::vector<Niche> makeNiches(SignShape shape) {
    std::vector<Niche> niches;
    auto add = [&](const Chromosome& ch, bool seed) {
      const cv::Point2d c = centreOf(ch);
      const double a = scaleOf(ch);
      for (Niche& n : niches)
        if (cv::norm(n.centre - c) < 0.5 * std::max(a, n.scale)) {
          n.members.push_back(ch);
          n.seeded = n.seeded || seed;
          return;
        }
      niches.push_back({c, a, {ch}, seed});
    };
    for (const Chromosome& ch : carried_[shapeIndex(shape)]) add(ch, false);
    std::vector<std::pair<double, Chromosome>> ranked;
    for (const SeedBox& sb : seeds_) {
      Chromosome ch = boxSeed(shape, sb);
      ch.coeffs[0] = ch.coeffs[4] = clampScale(ch.coeffs[0]);
      const double a = scaleOf(ch);
      const double k = interiorContrast(shape, centreOf(ch), innerRadius(shape, a), a);
      if (k >= p_.ga.min_seed_contrast) ranked.push_back({k, ch});
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
    for (const auto& r : ranked) add(r.second, true);
    return niches;
  }

  void runShape(SignShape shape, std::vector<SignDetection>& dets) {
    const GaParams& g = p_.ga;
    const double threshold =
        shape == SignShape::kCircle ? g.circle_fitness_threshold : g.triangle_fitness_threshold;
    std::vector<Niche> niches = makeNiches(shape);
    const int max_niches = std::max(1, g.population / g.min_niche_size);
    if (static_cast<int>(niches.size()) > max_niches) niches.resize(max_niches);
    const int k = static_cast<int>(niches.size());
    const int m = k ? std::clamp(g.population / k, std::min(g.min_niche_size, g.population),
                                 std::max(1, g.niche_size))
                    : 0;

    // Initial population: per niche its carried chromosomes, its seeds and jittered copies; the
    // rest of the population random individuals over the whole image.
    pop_.clear();
    for (int i = 0; i < k; ++i) {
      const std::vector<Chromosome>& init = niches[i].members;
      // A niche only tracked has moved since: spread it wider.
      const double sigma = niches[i].seeded ? g.seed_jitter : g.track_jitter;
      for (int q = 0; q < m; ++q)
        pop_.push_back(
            {q < static_cast<int>(init.size()) ? init[q] : jittered(init[q % init.size()], sigma),
             i});
    }
    while (static_cast<int>(pop_.size()) < g.population) {
      const double a = std::exp(rng_.uniform(std::log(g.min_radius_px), std::log(g.max_radius_px)));
      pop_.push_back({makeChromosome(a, {rng_.uniform(0, binary_.cols - 1.0),
                                         rng_.uniform(0, binary_.rows - 1.0)}),
                      -1});
    }
    for (Individual& ind : pop_) evaluate(shape, ind.c);

    // Elitist generations: within each niche, children of its better half by blend crossover
    // (Eq. 4.9) and mutation; parents and children compete, the best m survive.
    for (int e = 0; e < g.epochs; ++e) {
      std::vector<Individual> next;
      next.reserve(pop_.size());
      size_t i = 0;
      while (i < pop_.size()) {
        size_t j = i + 1;
        if (pop_[i].niche >= 0)
          while (j < pop_.size() && pop_[j].niche == pop_[i].niche) ++j;
        std::vector<Individual> group(pop_.begin() + i, pop_.begin() + j);
        std::stable_sort(group.begin(), group.end(), [](const Individual& a, const Individual& b) {
          return a.c.fitness > b.c.fitness;
        });
        const int size = static_cast<int>(group.size());
        const int parents = (size + 1) / 2;
        for (int c = 0; c < size; ++c) {
          Individual child = group[rng_.index(parents)];
          const bool alone = group.front().niche < 0;
          if (!alone && parents > 1 && rng_.uniform() < g.crossover_rate) {
            const Individual& other = group[rng_.index(parents)];
            child.c = blendCrossover(child.c, other.c, rng_.uniform());
          }
          if (alone || rng_.uniform() < g.mutation_rate) mutate(child.c);
          evaluate(shape, child.c);
          group.push_back(child);
        }
        std::stable_sort(group.begin(), group.end(), [](const Individual& a, const Individual& b) {
          return a.c.fitness > b.c.fitness;
        });
        next.insert(next.end(), group.begin(), group.begin() + size);
        i = j;
      }
      pop_.swap(next);
    }

    // Converged niches: the best member above the threshold is a candidate; a share of the
    // members above it is carried to the next frame (4.1.2).
    std::vector<Chromosome>& carried = carried_[shapeIndex(shape)];
    carried.clear();
    size_t i = 0;
    while (i < pop_.size()) {
      size_t j = i + 1;
      if (pop_[i].niche >= 0)
        while (j < pop_.size() && pop_[j].niche == pop_[i].niche) ++j;
      // Sorted by the last generation; without generations, sort here.
      std::stable_sort(
          pop_.begin() + i, pop_.begin() + j,
          [](const Individual& a, const Individual& b) { return a.c.fitness > b.c.fitness; });
      const Chromosome& best = pop_[i].c;
      if (best.fitness >= threshold) {
        size_t converged = 0;
        while (i + converged < j && pop_[i + converged].c.fitness >= threshold) ++converged;
        const size_t keep = static_cast<size_t>(std::ceil(g.track_fraction * converged));
        const size_t first = carried.size();
        for (size_t q = 0; q < keep; ++q) carried.push_back(pop_[i + q].c);
        SymmetryResult s;
        // The best passed on snaps to the validated shape: the next frame starts from the
        // sign's measured centre and size (ours).
        if (validate(shape, best, dets, s) && keep > 0) snap(carried[first], s);
      }
      i = j;
    }
  }

  /// The template moved and scaled onto a validated shape (its rim's middle line).
  static void snap(Chromosome& c, const SymmetryResult& s) {
    const double f = 0.5 * (s.inner_radius + s.radius) / scaleOf(c);
    for (int i : {0, 1, 3, 4}) c.coeffs[i] *= f;
    c.coeffs[2] = s.centre.x;
    c.coeffs[5] = s.centre.y;
  }

  /// Modified radial symmetry (4.1.3) from the chromosome's centre, then the checks that are
  /// ours; a detection is added when all pass.
  bool validate(SignShape shape, const Chromosome& c, std::vector<SignDetection>& dets,
                SymmetryResult& s) const {
    const cv::Point2d start = centreOf(c);
    s = shape == SignShape::kCircle ? validateCircle(binary_, start, p_.symmetry)
                                    : validateTriangle(binary_, start, p_.symmetry);
    if (!s.found) return false;
    // The validated shape must be about the one the GA fitted, not a ring far around it.
    const double ga_outer =
        scaleOf(c) / (shape == SignShape::kCircle ? kRingMiddle : kTriangleMiddle);
    const double sym_outer = shape == SignShape::kCircle ? s.radius : s.radius * kSqrt3;
    if (sym_outer > 2.0 * ga_outer || sym_outer * 2.0 < ga_outer) return false;
    // Nor smaller than the smallest template: far signs that small are not located well.
    if (scaleOf(c) * sym_outer / ga_outer < p_.ga.min_radius_px) return false;
    if (interiorContrast(shape, s.centre, s.inner_radius, 0.5 * (s.inner_radius + s.radius)) <
        p_.min_interior_contrast)
      return false;
    SignDetection d;
    d.bbox = s.bbox;
    d.shape = shape;
    d.fitness = c.fitness;
    d.symmetry_score = s.score;
    dets.push_back(d);
    return true;
  }

  /// The signs' white background (4.1.1): the upper-quartile HSL lightness of the interior
  /// (inner radius or circumradius inner_r about c) over the mean lightness on the rim's middle
  /// line (rim_r). A dark hole in red (a window, a tree before a red wall, a car's rear window)
  /// is below 1 (ours).
  double interiorContrast(SignShape shape, const cv::Point2d& c, double inner_r,
                          double rim_r) const {
    inner_.clear();
    rim_.clear();
    auto sample = [&](std::vector<int>& out, const cv::Point2d& q) {
      const int x = cvRound(q.x), y = cvRound(q.y);
      if (x < 0 || y < 0 || x >= bgr_.cols || y >= bgr_.rows) return;
      const cv::Vec3b& v = bgr_.ptr<cv::Vec3b>(y)[x];
      out.push_back(std::max({v[0], v[1], v[2]}) + std::min({v[0], v[1], v[2]}));
    };
    if (shape == SignShape::kCircle) {
      for (int k = 0; k < 36; ++k) {
        const cv::Point2d dir(std::cos(k * kPi / 18.0), std::sin(k * kPi / 18.0));
        sample(rim_, c + rim_r * dir);
        if (k % 3 == 0)
          for (double f : kInteriorAt) sample(inner_, c + f * inner_r * dir);
      }
    } else {
      auto triangle = [&](std::vector<int>& out, double circumradius, int per_side) {
        const cv::Point2d v[3] = {c + circumradius * cv::Point2d(0.0, -1.0),
                                  c + circumradius * cv::Point2d(kSin60, 0.5),
                                  c + circumradius * cv::Point2d(-kSin60, 0.5)};
        for (int q = 0; q < 3; ++q)
          for (int k = 0; k < per_side; ++k)
            sample(out, v[q] + (k + 0.5) / per_side * (v[(q + 1) % 3] - v[q]));
      };
      triangle(rim_, rim_r, 9);
      for (double f : kInteriorAt) triangle(inner_, f * inner_r, 4);
    }
    if (inner_.empty() || rim_.empty()) return 0.0;
    auto q75 = inner_.begin() + (3 * inner_.size()) / 4;
    std::nth_element(inner_.begin(), q75, inner_.end());
    double rim_mean = 0.0;
    for (int v : rim_) rim_mean += v;
    rim_mean /= rim_.size();
    return *q75 / std::max(1.0, rim_mean);
  }

  SignDetectorParams p_;
  std::uint64_t seed_;
  Rng rng_;
  RedBinarizer binarizer_;
  TrackIdAssigner tracks_;
  SignTemplate templates_[2];
  std::array<std::vector<Chromosome>, 2> carried_;
  // Per-frame buffers, kept to avoid reallocation.
  cv::Mat bgr_;  // the frame in detect(), for the interior check
  cv::Mat binary_, denoised_;
  std::vector<std::vector<cv::Point>> contours_;
  std::vector<cv::Vec4i> hierarchy_;
  std::vector<SeedBox> seeds_;
  std::vector<std::pair<cv::Rect2d, size_t>> holes_;  // hole boxes and their contour index
  mutable std::vector<int> inner_, rim_;              // lightness samples
  std::vector<Individual> pop_;
};

}  // namespace

// --- Templates and GA operators --------------------------------------------------------------

SignTemplate makeTemplate(SignShape shape) {
  SignTemplate t;
  t.shape = shape;
  if (shape == SignShape::kCircle) {
    for (int k = 0; k < 24; ++k) {
      const double a = k * kPi / 12.0;
      t.red.push_back({std::cos(a), std::sin(a)});
    }
    for (int k = 0; k < 12; ++k) {
      const double a = k * kPi / 6.0;
      t.non_red.push_back({0.6 * std::cos(a), 0.6 * std::sin(a)});
    }
    return t;
  }
  const cv::Point2d v[3] = {{0.0, -1.0}, {kSin60, 0.5}, {-kSin60, 0.5}};
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < 6; ++k) t.red.push_back(v[s] + (k + 0.5) / 6.0 * (v[(s + 1) % 3] - v[s]));
  for (int s = 0; s < 3; ++s) t.non_red.push_back(0.45 * v[s]);
  for (int s = 0; s < 3; ++s) t.non_red.push_back(0.2 * (v[s] + v[(s + 1) % 3]));
  return t;
}

cv::Point2d transformPoint(const Chromosome& c, const cv::Point2d& p) {
  const auto& k = c.coeffs;
  const double w = k[6] * p.x + k[7] * p.y + 1.0;
  const double u = k[0] * p.x + k[1] * p.y + k[2];
  const double v = k[3] * p.x + k[4] * p.y + k[5];
  if (std::abs(w) < 1e-9) return {1e18, 1e18};  // at infinity: off every image
  return {u / w, v / w};
}

double evaluateFitness(const SignTemplate& t, const Chromosome& c, const cv::Mat& binary) {
  CV_Assert(binary.type() == CV_8UC1);
  double f = 0.0;
  for (const cv::Point2d& p : t.red) f += pixelAt(binary, transformPoint(c, p)) == 1 ? 1 : -1;
  for (const cv::Point2d& p : t.non_red) f += pixelAt(binary, transformPoint(c, p)) == 0 ? 1 : -1;
  return f;
}

Chromosome blendCrossover(const Chromosome& p1, const Chromosome& p2, double alpha) {
  Chromosome c;
  const double beta = 1.0 - alpha;
  for (size_t i = 0; i < c.coeffs.size(); ++i)
    c.coeffs[i] = alpha * p1.coeffs[i] + beta * p2.coeffs[i];
  return c;
}

// --- 4.1.3 Modified radial symmetry ----------------------------------------------------------

SymmetryResult validateCircle(const cv::Mat& binary, const cv::Point2d& start,
                              const SymmetryParams& p) {
  CV_Assert(binary.type() == CV_8UC1 && p.tolerance >= 1 && p.circle_points > 0);
  SymmetryResult best;
  if (pixelAt(binary, start) < 0) return best;
  const cv::Point s(cvRound(start.x), cvRound(start.y));
  const int n = std::min(p.tolerance, kMaxRuns);
  const int len = static_cast<int>(p.max_scan_px);
  Run l[kMaxRuns], r[kMaxRuns], u[kMaxRuns], d[kMaxRuns], l2[kMaxRuns], r2[kMaxRuns], q[kMaxRuns];
  const int nl = scanRuns(binary, s, -1, 0, len, n, l);
  const int nr = scanRuns(binary, s, 1, 0, len, n, r);
  // Centre #1 from each pair of horizontal runs, centre #2 from each pair of vertical runs
  // through it: up to 2N x 2N circles (Figure 4.8a), each checked and scored.
  for (int i = 0; i < nl; ++i)
    for (int j = 0; j < nr; ++j) {
      const cv::Point sv(cvRound(s.x + (r[j].begin - l[i].begin) / 2.0), s.y);
      const int nu = scanRuns(binary, sv, 0, -1, len, n, u);
      const int nd = scanRuns(binary, sv, 0, 1, len, n, d);
      for (int a = 0; a < nu; ++a)
        for (int b = 0; b < nd; ++b) {
          const double yc = sv.y + (d[b].begin - u[a].begin) / 2.0;
          const double r_v = (u[a].begin + d[b].begin - 1) / 2.0;
          if (r_v < p.min_inner_radius_px) continue;
          // The horizontal diameter through centre #2 checks roundness and refines x.
          const cv::Point sh(sv.x, cvRound(yc));
          const int nl2 = scanRuns(binary, sh, -1, 0, len, n, l2);
          const int nr2 = scanRuns(binary, sh, 1, 0, len, n, r2);
          if (!nl2 || !nr2) continue;
          const Run& lh = closestRun(l2, nl2, r_v);
          const Run& rh = closestRun(r2, nr2, r_v);
          const double r_h = (lh.begin + rh.begin - 1) / 2.0;
          const double tol = p.max_roundness_error * std::max(r_h, r_v) + 1.0;
          if (std::abs(r_h - r_v) > tol) continue;
          const double r_in = 0.5 * (r_v + r_h);
          const cv::Point2d c(sh.x + (rh.begin - lh.begin) / 2.0, yc);
          // Round, not square: the inner edge at r_in also on two of the four diagonals (a
          // square's are √2 further out; a prohibition bar may block two).
          int round = 0;
          const cv::Point sc(cvRound(c.x), cvRound(c.y));
          for (const cv::Point step :
               {cv::Point(1, 1), cv::Point(-1, 1), cv::Point(1, -1), cv::Point(-1, -1)}) {
            const int nq = scanRuns(binary, sc, step.x, step.y, len, n, q);
            for (int k = 0; k < nq; ++k)
              if (std::abs((q[k].begin - 0.5) * std::sqrt(2.0) - r_in) <= tol) {
                ++round;
                break;
              }
          }
          if (round < 2) continue;
          int agree = 0;
          const double t = rimThickness({double(lh.thickness()), double(rh.thickness()),
                                         double(u[a].thickness()), double(d[b].thickness())},
                                        p.max_rim_spread, agree);
          const double r_out = r_in + t;
          if (agree < 2 || t < p.min_rim_ratio * r_out || t > p.max_rim_ratio * r_out) continue;
          // Not red inside: a ring, not a blob with a small hole (a prohibition bar is ~15%).
          if (circleInteriorRed(binary, c, r_in, p.circle_points) > p.max_inner_red) continue;
          const int score = circleScore(binary, c, r_in + t / 2.0, p.circle_points);
          if (score > best.score) {
            best.score = score;
            best.centre = c;
            best.radius = r_out;
            best.inner_radius = r_in;
          }
        }
    }
  best.found = best.score >= p.min_circle_score;
  best.bbox = cv::Rect2d(best.centre.x - best.radius, best.centre.y - best.radius,
                         2.0 * best.radius, 2.0 * best.radius);
  return best;
}

SymmetryResult validateTriangle(const cv::Mat& binary, const cv::Point2d& start,
                                const SymmetryParams& p) {
  CV_Assert(binary.type() == CV_8UC1 && p.tolerance >= 1 && p.triangle_points > 0);
  SymmetryResult best;
  if (pixelAt(binary, start) < 0) return best;
  const cv::Point s(cvRound(start.x), cvRound(start.y));
  const int n = std::min(p.tolerance, kMaxRuns);
  const int len = static_cast<int>(p.max_scan_px);
  Run l[kMaxRuns], r[kMaxRuns], u[kMaxRuns], d[kMaxRuns];
  const int nl = scanRuns(binary, s, -1, 0, len, n, l);
  const int nr = scanRuns(binary, s, 1, 0, len, n, r);
  double best_side = 0.0, best_base = 0.0;
  for (int i = 0; i < nl; ++i)
    for (int j = 0; j < nr; ++j) {
      const double xc = s.x + (r[j].begin - l[i].begin) / 2.0;
      const cv::Point sv(cvRound(xc), s.y);
      const int nu = scanRuns(binary, sv, 0, -1, len, n, u);
      const int nd = scanRuns(binary, sv, 0, 1, len, n, d);
      for (int a = 0; a < nu; ++a)
        for (int b = 0; b < nd; ++b) {
          // Inner (white) triangle: its base from the downward scan, its side from the width
          // at the start row, checked against the height up to the apex.
          const double base_in = sv.y + d[b].begin - 0.5;
          const double apex_in = sv.y - u[a].begin + 0.5;
          const double width = l[i].begin + r[j].begin - 1.0;
          const double side_in = width + (base_in - s.y) * 2.0 / kSqrt3;
          const double side_h = (base_in - apex_in) * 2.0 / kSqrt3;
          if (side_in < 2.0 * kSqrt3 * p.min_inner_radius_px) continue;
          if (std::abs(side_in - side_h) > p.max_apex_error * side_in) continue;
          // Border width across the sides (the slanted ones are crossed at 60°) and the base.
          int agree = 0;
          const double t = rimThickness(
              {l[i].thickness() * kSin60, r[j].thickness() * kSin60, double(d[b].thickness())},
              p.max_rim_spread, agree);
          const double side = side_in + 2.0 * kSqrt3 * t;
          if (agree < 2 || t < p.min_rim_ratio * side || t > p.max_rim_ratio * side) continue;
          // The white inside is a triangle: mostly not red, and not red toward two of its
          // corners at least (a window in a red wall is a rectangle, a disc's interior is
          // round: the corners of the would-be triangle are wall or rim).
          const cv::Point2d ctr(xc, base_in - side_in * kSqrt3 / 6.0);
          if (triangleInteriorRed(binary, ctr.x, ctr.y, side_in, p.triangle_points) >
              p.max_inner_red)
            continue;
          const double corner = 0.6 * side_in / kSqrt3;
          const int red_corners = (pixelAt(binary, ctr + corner * cv::Point2d(0.0, -1.0)) == 1) +
                                  (pixelAt(binary, ctr + corner * cv::Point2d(kSin60, 0.5)) == 1) +
                                  (pixelAt(binary, ctr + corner * cv::Point2d(-kSin60, 0.5)) == 1);
          if (red_corners > 1) continue;
          // Score on the border's middle line, from the middle of the base (Figure 4.11b).
          const int score =
              triangleScore(binary, xc, base_in + t / 2.0, side_in + kSqrt3 * t, p.triangle_points);
          if (score > best.score) {
            best.score = score;
            best_side = side;
            best_base = base_in + t;
            best.centre = {xc, best_base - side * kSqrt3 / 6.0};
            best.radius = side / kSqrt3;
            best.inner_radius = side_in / kSqrt3;
          }
        }
    }
  best.found = best.score >= p.min_triangle_score;
  best.bbox = cv::Rect2d(best.centre.x - best_side / 2.0, best_base - best_side * kSin60, best_side,
                         best_side * kSin60);
  return best;
}

std::unique_ptr<SignDetector> makeGaSignDetector(const SignDetectorParams& p, std::uint64_t seed) {
  return std::make_unique<GaSignDetector>(p, seed);
}

}  // namespace ades::pipeline
