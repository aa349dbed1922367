#include "estimator/vision/camera_health.hpp"

#include <cstdlib>

namespace emvlio::vision {

std::string_view status_name(CameraStatus s) {
  switch (s) {
    case CameraStatus::kOk: return "ok";
    case CameraStatus::kDegraded: return "degraded";
    case CameraStatus::kBlind: return "blind";
  }
  return "?";
}

std::string_view reason_name(HealthReason r) {
  switch (r) {
    case HealthReason::kNone: return "";
    case HealthReason::kNoImage: return "no_image";
    case HealthReason::kSaturated: return "saturated";
    case HealthReason::kDark: return "dark";
    case HealthReason::kFrozen: return "frozen";
    case HealthReason::kTooFewTracks: return "too_few_tracks";
  }
  return "?";
}

ImageStats image_stats(const common::CameraImage& image, const std::vector<std::uint8_t>& previous,
                       const CameraHealthParams& p) {
  const bool diff = previous.size() == image.pixels.size();
  std::int64_t n = 0, saturated = 0, dark = 0, abs_diff = 0;
  for (int v = 0; v < image.height; v += p.stats_stride_px) {
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(image.width);
    for (int u = 0; u < image.width; u += p.stats_stride_px) {
      const int g = image.pixels[row + static_cast<std::size_t>(u)];
      ++n;
      saturated += g >= p.saturated_level;
      dark += g <= p.dark_level;
      if (diff) abs_diff += std::abs(g - static_cast<int>(previous[row + static_cast<std::size_t>(u)]));
    }
  }
  ImageStats s;
  if (n == 0) return s;
  s.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(n);
  s.dark_fraction = static_cast<double>(dark) / static_cast<double>(n);
  if (diff) s.mean_abs_diff = static_cast<double>(abs_diff) / static_cast<double>(n);
  return s;
}

CameraVerdict judge_image(const ImageStats& s, const CameraHealthParams& p) {
  if (s.mean_abs_diff >= 0.0 && s.mean_abs_diff < p.frozen_mean_abs_diff)
    return {CameraStatus::kBlind, HealthReason::kFrozen};
  if (s.saturated_fraction >= p.blind_saturated_fraction)
    return {CameraStatus::kBlind, HealthReason::kSaturated};
  if (s.dark_fraction >= p.blind_dark_fraction) return {CameraStatus::kBlind, HealthReason::kDark};
  if (s.saturated_fraction >= p.degraded_saturated_fraction)
    return {CameraStatus::kDegraded, HealthReason::kSaturated};
  if (s.dark_fraction >= p.degraded_dark_fraction)
    return {CameraStatus::kDegraded, HealthReason::kDark};
  return {};
}

CameraVerdict judge_tracks(CameraVerdict v, int features, const CameraHealthParams& p) {
  if (v.status == CameraStatus::kBlind) return v;
  if (features < p.blind_min_features) return {CameraStatus::kBlind, HealthReason::kTooFewTracks};
  if (features < p.degraded_min_features && v.status == CameraStatus::kOk)
    return {CameraStatus::kDegraded, HealthReason::kTooFewTracks};
  return v;
}

}  // namespace emvlio::vision
