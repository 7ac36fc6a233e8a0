#pragma once
/// The frame format of the thesis' video (Table 3.1). Defined here once: the camera model,
/// the renderer, ground truth and the harness all read it from this header.

namespace ades::pipeline {

inline constexpr int kFrameWidth = 512;        ///< px, Table 3.1
inline constexpr int kFrameHeight = 288;       ///< px, Table 3.1
inline constexpr double kFrameRateHz = 29.97;  ///< frames/s, Table 3.1
inline constexpr int kLaneRoiRows = 116;  ///< px, bottom rows that hold the road, Section 3.2.1

}  // namespace ades::pipeline
