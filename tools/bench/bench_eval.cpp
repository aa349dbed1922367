// emvlio bench eval: the evaluation on Newer College-sized inputs (a 190 s run: ground truth
// at 10 Hz, estimates at 10 Hz and at 100 Hz), with evo's own association strategy (np.argmin
// over all stamps for every stamp, O(n m)) next to ours (binary search, O(n log m)) on the
// same stamps, and the whole evaluate() (association, Umeyama, APE, RPE by frames / metres).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "estimator/common/lie.hpp"
#include "estimator/eval/evaluation.hpp"
#include "tools/bench/bench_suites.hpp"

namespace emvlio::tools {

namespace {

constexpr common::Timestamp kT0 = 1'625'138'320'000'000'000;
constexpr double kSeconds = 190.0;

// A smooth walk sampled at rate_hz with +-3 ms stamp jitter and small pose noise.
common::Trajectory make_trajectory(double rate_hz, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> jitter(-3, 3);
  std::normal_distribution<double> noise(0.0, 0.01);
  common::Trajectory t;
  const int n = static_cast<int>(kSeconds * rate_hz);
  for (int i = 0; i < n; ++i) {
    const double s = i / rate_hz;
    common::StampedPose p;
    p.stamp = kT0 + common::from_seconds(s) + (seed == 1 ? 0 : jitter(rng) * 1'000'000);
    const Eigen::Vector3d pos(20 * std::cos(0.05 * s), 15 * std::sin(0.07 * s),
                              0.5 * std::sin(0.1 * s));
    common::Vector6d xi;
    xi << pos.x() + noise(rng), pos.y() + noise(rng), pos.z() + noise(rng), 0.0, 0.0, 0.05 * s;
    p.T_world_imu = common::se3_exp(xi);
    p.T_world_imu.translation() = xi.head<3>();
    t.push_back(p);
  }
  return t;
}

std::vector<double> seconds(const common::Trajectory& t) {
  std::vector<double> s;
  for (const auto& p : t) s.push_back(eval::evo_seconds(p.stamp));
  return s;
}

// evo's matching_time_indices as written there: a full scan per stamp.
eval::IndexPairs argmin_scan(const std::vector<double>& s1, const std::vector<double>& s2,
                           double max_diff) {
  eval::IndexPairs out;
  for (std::size_t i = 0; i < s1.size(); ++i) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < s2.size(); ++k)
      if (std::abs(s2[k] - s1[i]) < std::abs(s2[best] - s1[i])) best = k;
    if (std::abs(s2[best] - s1[i]) <= max_diff) out.emplace_back(i, best);
  }
  return out;
}

const common::Trajectory& groundtruth() {
  static const common::Trajectory t = make_trajectory(10.0, 1);
  return t;
}

const common::Trajectory& estimate(int rate_hz) {
  static const common::Trajectory t10 = make_trajectory(10.0, 2);
  static const common::Trajectory t100 = make_trajectory(100.0, 3);
  return rate_hz == 10 ? t10 : t100;
}

// The shorter trajectory searches the longer one, as associate() does.
void BM_AssociateBinarySearch(benchmark::State& state) {
  const auto gt = seconds(groundtruth());
  const auto est = seconds(estimate(static_cast<int>(state.range(0))));
  const bool est_longer = est.size() > gt.size();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        eval::matching_time_indices(est_longer ? gt : est, est_longer ? est : gt, 0.01, 0.0));
}

void BM_AssociateArgminScan(benchmark::State& state) {
  const auto gt = seconds(groundtruth());
  const auto est = seconds(estimate(static_cast<int>(state.range(0))));
  const bool est_longer = est.size() > gt.size();
  if (argmin_scan(est_longer ? gt : est, est_longer ? est : gt, 0.01) !=
      eval::matching_time_indices(est_longer ? gt : est, est_longer ? est : gt, 0.01, 0.0))
    state.SkipWithError("binary search and argmin scan disagree");
  for (auto _ : state)
    benchmark::DoNotOptimize(argmin_scan(est_longer ? gt : est, est_longer ? est : gt, 0.01));
}

void BM_Evaluate(benchmark::State& state) {
  eval::EvaluationParams p;
  p.alignment = state.range(1) ? eval::Alignment::kSim3 : eval::Alignment::kSe3;
  p.rpe_delta_unit = state.range(1) ? eval::DeltaUnit::kMeters : eval::DeltaUnit::kFrames;
  p.rpe_delta = state.range(1) ? 10.0 : 1.0;
  const common::Trajectory& est = estimate(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(eval::evaluate(groundtruth(), est, p));
}

BENCHMARK(BM_AssociateBinarySearch)
    ->Name("eval/associate_binary_search")
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssociateArgminScan)
    ->Name("eval/associate_argmin_scan")
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);
// (rate, 0): SE(3) + RPE 1 frame; (rate, 1): Sim(3) + RPE 10 m.
BENCHMARK(BM_Evaluate)
    ->Name("eval/evaluate")
    ->Args({10, 0})
    ->Args({10, 1})
    ->Args({100, 0})
    ->Args({100, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

int run_bench_eval(const Args& args) { return run_google_benchmarks("eval", args); }

}  // namespace emvlio::tools
