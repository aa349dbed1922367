#pragma once
// Per-camera, per-frame health of the visual frontend: what the image statistics and the track
// count say about whether a camera can be used (the paper's strong light, occluding wall).
#include <cstdint>
#include <string_view>
#include <vector>

#include "estimator/common/measurements.hpp"
#include "estimator/common/params.hpp"

namespace emvlio::vision {

enum class CameraStatus { kOk, kDegraded, kBlind };
enum class HealthReason { kNone, kNoImage, kSaturated, kDark, kFrozen, kTooFewTracks };

std::string_view status_name(CameraStatus s);
std::string_view reason_name(HealthReason r);

struct CameraHealthParams {
  int saturated_level = 250;   // a pixel at or above is clipped
  int dark_level = 30;         // a pixel at or below is dark
  double blind_saturated_fraction = 0.5;   // of the pixels
  double degraded_saturated_fraction = 0.2;
  double blind_dark_fraction = 0.9;
  double degraded_dark_fraction = 0.6;
  // Mean absolute grey difference to the previous image below which the camera is frozen
  // (a real sensor's noise alone moves it by more than a grey level).
  double frozen_mean_abs_diff = 0.05;
  int blind_min_features = 10;     // features of the frame (tracked + new) below: blind
  int degraded_min_features = 40;  // below: degraded
  int stats_stride_px = 2;         // image statistics on every n-th pixel, both directions

  template <class V>
  void visit(V& v) {
    v.field("saturated_level", saturated_level, common::Limits<int>{1, 255});
    v.field("dark_level", dark_level, common::Limits<int>{0, 254});
    v.field("blind_saturated_fraction", blind_saturated_fraction, common::kUnitInterval);
    v.field("degraded_saturated_fraction", degraded_saturated_fraction, common::kUnitInterval);
    v.field("blind_dark_fraction", blind_dark_fraction, common::kUnitInterval);
    v.field("degraded_dark_fraction", degraded_dark_fraction, common::kUnitInterval);
    v.field("frozen_mean_abs_diff", frozen_mean_abs_diff, common::Limits<double>{0.0, 255.0});
    v.field("blind_min_features", blind_min_features, common::Limits<int>{0, 5000});
    v.field("degraded_min_features", degraded_min_features, common::Limits<int>{0, 5000});
    v.field("stats_stride_px", stats_stride_px, common::Limits<int>{1, 64});
  }
};

struct ImageStats {
  double saturated_fraction = 0.0;
  double dark_fraction = 0.0;
  // Mean |g - g_previous| over the sampled pixels; negative without a previous image.
  double mean_abs_diff = -1.0;
};

struct CameraVerdict {
  CameraStatus status = CameraStatus::kOk;
  HealthReason reason = HealthReason::kNone;
};

// Statistics of `image` on the params' stride grid; `previous` (the last image's pixels, or
// empty) gives the frozen test.
ImageStats image_stats(const common::CameraImage& image, const std::vector<std::uint8_t>& previous,
                       const CameraHealthParams& p);
// The verdict from the image alone (blind images are not tracked at all).
CameraVerdict judge_image(const ImageStats& stats, const CameraHealthParams& p);
// The verdict after tracking: the image verdict, worsened by a too small feature count.
CameraVerdict judge_tracks(CameraVerdict image_verdict, int features, const CameraHealthParams& p);

}  // namespace emvlio::vision
