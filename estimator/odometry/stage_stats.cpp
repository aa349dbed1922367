#include "estimator/odometry/stage_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace emvlio::odometry {

StageTiming summarize(std::vector<double> samples) {
  StageTiming t;
  t.count = static_cast<std::int64_t>(samples.size());
  if (samples.empty()) return t;
  std::sort(samples.begin(), samples.end());
  const std::size_t n = samples.size();
  t.mean_ms = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(n);
  t.median_ms = n % 2 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  t.p95_ms = samples[std::max<std::size_t>(rank, 1) - 1];
  return t;
}

namespace {
const double kLogRatio = std::log(StreamingQuantiles::kBinRatio);

int bin_of(double ms) {
  if (!(ms >= StreamingQuantiles::kSmallestMs)) return 0;  // zero, tiny or NaN
  const double i = std::floor(std::log(ms / StreamingQuantiles::kSmallestMs) / kLogRatio) + 1.0;
  return static_cast<int>(std::min<double>(i, StreamingQuantiles::kMaxBins - 1));
}

double bin_centre(int bin) {
  if (bin == 0) return 0.0;
  return StreamingQuantiles::kSmallestMs * std::exp((bin - 0.5) * kLogRatio);
}
}  // namespace

void StreamingQuantiles::add(double ms) {
  if (!(ms >= 0.0)) ms = 0.0;
  const int bin = bin_of(ms);
  if (static_cast<int>(bins_.size()) <= bin) bins_.resize(static_cast<std::size_t>(bin) + 1, 0);
  ++bins_[static_cast<std::size_t>(bin)];
  min_ = count_ == 0 ? ms : std::min(min_, ms);
  max_ = count_ == 0 ? ms : std::max(max_, ms);
  sum_ += ms;
  ++count_;
}

double StreamingQuantiles::at_rank(std::int64_t rank) const {
  std::int64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen >= rank) return std::clamp(bin_centre(static_cast<int>(b)), min_, max_);
  }
  return max_;
}

StageTiming StreamingQuantiles::summary() const {
  StageTiming t;
  t.count = count_;
  if (count_ == 0) return t;
  t.mean_ms = sum_ / static_cast<double>(count_);
  t.median_ms = count_ % 2 ? at_rank(count_ / 2 + 1)
                           : 0.5 * (at_rank(count_ / 2) + at_rank(count_ / 2 + 1));
  const auto rank = static_cast<std::int64_t>(std::ceil(0.95 * static_cast<double>(count_)));
  t.p95_ms = at_rank(std::max<std::int64_t>(rank, 1));
  return t;
}

StageTiming StageStats::summary(const std::string& stage) const {
  const auto it = stages_.find(stage);
  return it == stages_.end() ? StageTiming{} : it->second.summary();
}

std::map<std::string, StageTiming> StageStats::summaries() const {
  std::map<std::string, StageTiming> out;
  for (const auto& [name, s] : stages_) out[name] = s.summary();
  return out;
}

}  // namespace emvlio::odometry
