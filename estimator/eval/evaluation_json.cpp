// EvaluationResult -> JSON (docs/EVALUATION.md). The one translation unit of emvlio_io that
// includes nlohmann_json.
#include <nlohmann/json.hpp>

#include "estimator/eval/evaluation.hpp"

namespace emvlio::eval {

namespace {

using nlohmann::ordered_json;

ordered_json statistics_json(const ErrorStatistics& s) {
  ordered_json j;
  j["rmse"] = s.rmse;
  j["mean"] = s.mean;
  j["median"] = s.median;
  j["std"] = s.std;
  j["min"] = s.min;
  j["max"] = s.max;
  j["sse"] = s.sse;
  j["n"] = s.n;
  return j;
}

ordered_json params_json(const EvaluationParams& p) {
  ordered_json j;
  j["alignment"] = std::string(common::choice_name(kAlignmentNames, p.alignment));
  j["rpe_delta"] = p.rpe_delta;
  j["rpe_delta_unit"] = std::string(common::choice_name(kDeltaUnitNames, p.rpe_delta_unit));
  j["max_diff_s"] = p.max_diff_s;
  j["time_offset_s"] = p.time_offset_s;
  j["associate_by_time"] = p.associate_by_time;
  return j;
}

ordered_json alignment_json(const AlignmentTransform& a) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({a.R(r, 0), a.R(r, 1), a.R(r, 2)});
  ordered_json j;
  j["rotation"] = rows;
  j["translation"] = {a.t.x(), a.t.y(), a.t.z()};
  j["scale"] = a.scale;
  return j;
}

}  // namespace

std::string to_json(const EvaluationResult& r, bool per_pose) {
  ordered_json j;
  j["format"] = "emvlio-evaluation";
  j["version"] = 1;
  j["params"] = params_json(r.params);
  j["poses"] = {{"groundtruth", r.gt_poses}, {"estimate", r.est_poses}, {"matched", r.matched}};
  j["alignment"] = alignment_json(r.alignment);

  ordered_json ape;
  ape["metric"] = "APE translation part";
  ape["unit"] = "m";
  ape["stats"] = statistics_json(r.ape);
  ordered_json rpe;
  rpe["metric"] = "RPE translation part";
  rpe["unit"] = "m";
  rpe["delta"] = r.params.rpe_delta;
  rpe["delta_unit"] = std::string(common::choice_name(kDeltaUnitNames, r.params.rpe_delta_unit));
  rpe["stats"] = statistics_json(r.rpe);
  if (per_pose) {
    ordered_json stamps = ordered_json::array();
    for (const auto& p : r.estimate) stamps.push_back(evo_seconds(p.stamp));
    ape["stamps_s"] = stamps;
    ape["errors"] = r.ape_errors;
    ordered_json pairs = ordered_json::array();
    for (const auto& [a, b] : r.rpe_pairs) pairs.push_back({a, b});
    rpe["pairs"] = pairs;
    rpe["errors"] = r.rpe_errors;
  }
  j["ape"] = ape;
  j["rpe"] = rpe;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace emvlio::eval
