#include "server/job_compare.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "server/trajectory_view.hpp"

namespace emvlio::server {

namespace {

std::string input_label(const JobSpec& spec) {
  if (spec.input_kind == InputKind::kScenario) return spec.input;
  const auto slash = spec.input.find_last_of('/');
  return std::string(input_kind_name(spec.input_kind)) + ":" +
         (slash == std::string::npos ? spec.input : spec.input.substr(slash + 1));
}

std::string csv_field(std::string text) {
  if (!text.empty() && (text[0] == '=' || text[0] == '+' || text[0] == '-' || text[0] == '@'))
    text.insert(text.begin(), '\'');
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(std::optional<double> v, const char* format) {
  if (!v) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

}  // namespace

CompareRow compare_row(const JobInfo& info, const std::string& stats_json) {
  CompareRow r;
  r.id = info.id;
  r.name = info.spec.name;
  r.input = input_label(info.spec);
  r.rig = info.spec.rig.empty() ? "(input's own)" : info.spec.rig;
  r.cameras = info.spec.cameras;
  r.state = job_state_name(info.state);
  if (info.evaluation_json) {
    try {
      const EvaluationSummary e = parse_evaluation_summary(*info.evaluation_json, info.id + "/evaluation.json");
      r.ate_rmse_m = e.ape_rmse;
      r.rpe_rmse_m = e.rpe_rmse;
    } catch (const std::exception&) {
      // a foreign file: the row says nothing rather than something wrong
    }
  }
  r.real_time_factor = info.progress.real_time_factor;
  const auto stats = nlohmann::json::parse(stats_json, nullptr, false);
  if (stats.is_object() && stats.contains("real_time_factor") && stats["real_time_factor"].is_number())
    r.real_time_factor = stats["real_time_factor"].get<double>();
  r.vio_resets = info.progress.vio.resets;
  r.scans = info.progress.scans_processed;
  return r;
}

std::string compare_json(const std::vector<CompareRow>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    nlohmann::ordered_json j;
    j["id"] = r.id;
    j["name"] = r.name;
    j["input"] = r.input;
    j["rig"] = r.rig;
    j["cameras"] = r.cameras;
    j["state"] = r.state;
    j["ate_rmse_m"] = r.ate_rmse_m ? nlohmann::ordered_json(*r.ate_rmse_m) : nlohmann::ordered_json();
    j["rpe_rmse_m"] = r.rpe_rmse_m ? nlohmann::ordered_json(*r.rpe_rmse_m) : nlohmann::ordered_json();
    j["real_time_factor"] = r.real_time_factor;
    j["vio_resets"] = r.vio_resets;
    j["scans"] = r.scans;
    out.push_back(j);
  }
  return nlohmann::ordered_json{{"jobs", out}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string compare_csv(const std::vector<CompareRow>& rows) {
  std::string out = "job,name,input,rig,cameras,state,ate_rmse_m,rpe_rmse_m,real_time_factor,vio_resets,scans\r\n";
  for (const auto& r : rows) {
    for (const std::string& f : {r.id, r.name, r.input, r.rig, r.cameras, r.state}) out += csv_field(f) + ",";
    out += number(r.ate_rmse_m, "%.6f") + "," + number(r.rpe_rmse_m, "%.6f") + "," +
           number(r.real_time_factor, "%.2f") + "," + std::to_string(r.vio_resets) + "," +
           std::to_string(r.scans) + "\r\n";
  }
  return out;
}

}  // namespace emvlio::server
