#pragma once
// `ades bench sign-colours`: the colour of red sign rims in real photos (GTSDB scenes, GTSRB
// crops) and in rendered frames, per sign (circular median hue, median saturation and value
// of the rim pixels, the share Eq. 4.1 marks) and pooled, with histograms drawn by gnuplot.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ades::harness {

/// The face outlines whose rim is measured.
enum class RimShape { kCircle, kTriangle, kInvertedTriangle };
const char* toString(RimShape s);  ///< "circle", "triangle", "inverted_triangle"

/// Where the rim is, relative to the face's box (the face fills the box).
struct RimMaskParams {
  /// Circles: the ring between these fractions of the inscribed ellipse's radii. Rendered
  /// rings span 0.8..1.0; 0.98 keeps clear of the background at the edge.
  double ring_inner = 0.80, ring_outer = 0.98;
  /// Triangles: the band whose distance inside the nearest edge lies between these fractions
  /// of the side (the box mapped to an equilateral triangle). Rendered borders are 0.085 of
  /// the side wide; real ones about 1/10 to 1/8.
  double band_outer = 0.015, band_inner = 0.08;
};

/// Pixels (integer coordinates; their centres at +0.5) of the rim of a face filling `box`
/// (px), inside an image of the given size.
std::vector<cv::Point> rimPixels(const cv::Rect2d& box, RimShape shape, cv::Size image,
                                 const RimMaskParams& p = {});

/// Circular median of angles in degrees: the median of the offsets from the circular mean,
/// added back; in [-180, 180). 0 for no angles.
double circularMedianDeg(std::vector<double> deg);

/// α = β of Eq. 4.1 for a whole frame: Eq. 4.3 from the mean lightness of its crop.
double frameAlpha(const cv::Mat& bgr);

/// Fixed α = β of Eq. 4.1 where there is no frame (GTSRB crops): Eq. 4.3 at Lmean = 0.5.
constexpr double kFixedAlpha = 1.25;

/// One sign's rim.
struct RimStats {
  double hue_med_deg = 0.0;        ///< circular median HSV hue, degrees in [-180, 180), 0 = red
  double sat_med = 0.0;            ///< median HSV saturation (max - min) / max, 0..1
  double val_med = 0.0;            ///< median HSV value max / 255, 0..1
  long n_px = 0;                   ///< rim pixels measured
  double red41_share = 0.0;        ///< share of them Eq. 4.1 marks at the frame's α = β, 0..1
  double red41_fixed_share = 0.0;  ///< the same at α = β = kFixedAlpha, 0..1
  std::vector<float> hue_deg, sat, val;  ///< per pixel, units as above
};

/// The rim statistics of the given pixels of a BGR image; alpha: Eq. 4.1's α = β.
/// `keep` (optional, CV_8UC1 of the image's size): only pixels where it is non-zero count.
RimStats measureRim(const cv::Mat& bgr, const std::vector<cv::Point>& px, double alpha,
                    const cv::Mat& keep = cv::Mat());

/// One measured sign: a row of sign_colours.csv.
struct SignColourRow {
  std::string source;  ///< "gtsdb", "gtsrb" or the scenario's name
  std::string file;    ///< image file, or "<scenario>#<frame>" for renders
  std::string cls;     ///< GTSDB / GTSRB class id, or the catalog key for renders
  RimShape shape = RimShape::kCircle;
  double width_px = 0.0;  ///< px, the face's box width at the image's own scale
  RimStats stats;
};

/// All rows of one source, in the order measured.
struct SourceColours {
  std::string name;
  std::vector<SignColourRow> rows;
};

/// The red-rimmed GTSDB / GTSRB classes measured (the same ids in both): prohibitory circles
/// 0-5, 7-10, 15, 16, danger triangles 11, 18-31, give way 13. Stop (14) and no entry (17)
/// have red faces, not rims, and are left out.
bool redRimClass(int class_id, RimShape& shape);

/// GTSDB: every red-rimmed sign of DIR/gt.txt at least min_width_px wide, from DIR/images
/// (gt.txt's file names match images by stem). Throws InputError on a missing gt.txt, a
/// malformed line (file:line) or an image that is missing or unreadable.
SourceColours measureGtsdb(const std::string& dir, double min_width_px,
                           const RimMaskParams& p = {});

/// GTSRB crops: DIR/classes.csv (class_id;folder;name;images) and DIR/images/<folder>/*.ppm;
/// the sign is the crop less its margin, 10% of the sign each side (1/12 of the crop). No
/// width limit: the crops of gtsrb-dev are all resampled to 35x35, so their own size is lost.
/// Throws InputError naming file:line on a malformed classes.csv, or a missing folder.
SourceColours measureGtsrb(const std::string& dir, const RimMaskParams& p = {});

/// Rendered frames: at most `frames` of the scenario; every view of a red-rimmed sign (catalog
/// red_rim, plus give way) whose face lies wholly in the frame, at least 95% visible and at
/// least min_width_px wide; only its own pixels of the ID buffer count.
SourceColours measureScenario(const std::string& scenario_file, long frames, double min_width_px,
                              bool progress, const RimMaskParams& p = {});

/// sign_colours.csv, sign_colours.json and the hue / saturation / value histograms
/// (sign_colours_{hue,sat,val}.{png,svg}) into out_dir; gnuplot: the program to draw with.
/// Prints the quantile table to `os`.
void writeSignColours(const std::vector<SourceColours>& sources,
                      const std::filesystem::path& out_dir, const std::string& gnuplot,
                      std::ostream& os);

}  // namespace ades::harness
