#include "runner/sweep.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "estimator/common/rig.hpp"
#include "estimator/io/atomic_file.hpp"

namespace emvlio::runner {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

int parse_int(const std::string& text, const std::string& whole) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size()) throw std::invalid_argument("--seeds: '" + whole + "' is not 1..5 or 1,4,9");
  return v;
}

// "front+left" -> "front,left"; all and none as they are.
std::string cameras_argument(const std::string& entry) {
  if (entry == "all" || entry == "none") return entry;
  std::string out;
  for (const auto& id : split_list(entry, '+')) {
    if (!common::is_plain_name(id)) throw std::invalid_argument("--cameras: '" + entry + "' is not all, none or id+id+...");
    out += (out.empty() ? "" : ",") + id;
  }
  return out;
}

// A folder name under runs/: camera ids joined by '+', a seed suffix; never a path.
bool plain_run_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name == "." || name == "..") return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.' && c != '+') return false;
  return true;
}

std::optional<json> read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

double number_at(const std::optional<json>& j, std::initializer_list<const char*> keys) {
  if (!j) return std::nan("");
  const json* at = &*j;
  for (const char* k : keys) {
    if (!at->is_object() || !at->contains(k)) return std::nan("");
    at = &(*at)[k];
  }
  return at->is_number() ? at->get<double>() : std::nan("");
}

void mean_std(const std::vector<double>& v, double& mean, double& std) {
  mean = std = 0.0;
  if (v.empty()) return;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  if (v.size() < 2) return;
  for (double x : v) std += (x - mean) * (x - mean);
  std = std::sqrt(std / static_cast<double>(v.size() - 1));
}

}  // namespace

std::vector<std::string> split_list(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(separator, begin);
    out.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return out;
    begin = end + 1;
  }
}

std::vector<int> parse_seeds(const std::string& text) {
  std::vector<int> out;
  if (const auto dots = text.find(".."); dots != std::string::npos) {
    const int a = parse_int(text.substr(0, dots), text), b = parse_int(text.substr(dots + 2), text);
    if (b < a || b - a > 10000) throw std::invalid_argument("--seeds: '" + text + "' is an empty or huge range");
    for (int s = a; s <= b; ++s) out.push_back(s);
    return out;
  }
  for (const auto& piece : split_list(text, ',')) out.push_back(parse_int(piece, text));
  return out;
}

std::vector<SweepRun> expand_sweep(const SweepSpec& spec) {
  if (spec.scenario.empty() == spec.input.empty()) throw std::invalid_argument("give exactly one of --scenario or --input");
  if (!spec.seeds.empty() && spec.scenario.empty()) throw std::invalid_argument("--seeds seed the simulator: only with --scenario");
  if (spec.cameras.empty()) throw std::invalid_argument("--cameras: give at least one entry");
  std::vector<SweepRun> runs;
  std::vector<std::optional<int>> seeds(spec.seeds.begin(), spec.seeds.end());
  if (seeds.empty()) seeds.push_back(std::nullopt);
  for (const auto& entry : spec.cameras)
    for (const auto& seed : seeds) {
      SweepRun r;
      r.cameras = cameras_argument(entry);
      r.seed = seed;
      r.name = entry + (seed ? "_seed" + std::to_string(*seed) : "");
      if (!spec.scenario.empty()) r.args = {"--scenario", spec.scenario};
      else r.args = {"--input", spec.input};
      for (const auto& kv : spec.scenario_sets) r.args.insert(r.args.end(), {"--scenario-set", kv});
      if (seed) r.args.insert(r.args.end(), {"--scenario-set", "seed=" + std::to_string(*seed)});
      if (!spec.rig.empty()) r.args.insert(r.args.end(), {"--rig", spec.rig});
      if (!spec.config.empty()) r.args.insert(r.args.end(), {"--config", spec.config});
      for (const auto& kv : spec.sets) r.args.insert(r.args.end(), {"--set", kv});
      r.args.insert(r.args.end(), {"--cameras", r.cameras});
      for (const auto& other : runs)
        if (other.name == r.name) throw std::invalid_argument("--cameras: '" + entry + "' is listed twice");
      runs.push_back(std::move(r));
    }
  return runs;
}

std::string run_folder(const std::string& dir, const SweepRun& run) { return dir + "/runs/" + run.name; }

void write_sweep_file(const std::string& dir, const std::vector<SweepRun>& runs) {
  json j = {{"format", "emvlio-sweep"}, {"version", 1}, {"runs", json::array()}};
  for (const auto& r : runs)
    j["runs"].push_back({{"name", r.name}, {"cameras", r.cameras}, {"seed", r.seed ? json(*r.seed) : json()},
                         {"args", r.args}});
  fs::create_directories(dir + "/runs");
  io::write_file_atomically(dir + "/sweep.json", j.dump(2) + "\n");
}

std::vector<SweepRun> read_sweep_file(const std::string& dir) {
  const std::string path = dir + "/sweep.json";
  const auto j = read_json(path);
  try {
    if (!j || j->at("format") != "emvlio-sweep") throw std::runtime_error("not a sweep file");
    std::vector<SweepRun> runs;
    for (const auto& r : j->at("runs")) {
      SweepRun run;
      run.name = r.at("name").get<std::string>();
      if (!plain_run_name(run.name)) throw std::runtime_error("run name '" + run.name + "' is not plain");
      run.cameras = r.at("cameras").get<std::string>();
      if (!r.at("seed").is_null()) run.seed = r.at("seed").get<int>();
      run.args = r.at("args").get<std::vector<std::string>>();
      runs.push_back(std::move(run));
    }
    return runs;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::vector<SweepRow> collect_sweep(const std::string& dir) {
  std::vector<SweepRow> rows;
  std::map<std::string, std::vector<double>> ate, rpe, rtf, resets;
  for (const auto& run : read_sweep_file(dir)) {
    const std::string entry = run.seed ? run.name.substr(0, run.name.rfind("_seed")) : run.name;
    if (rows.empty() || rows.back().cameras != entry) {
      rows.emplace_back();
      rows.back().cameras = entry;
    }
    SweepRow& row = rows.back();
    ++row.runs;
    const fs::path folder = run_folder(dir, run);
    const auto manifest = read_json(folder / "manifest.json");
    if (!manifest || (*manifest)["status"] != "completed") {
      const std::string why = manifest && (*manifest)["failure"].is_string() ? (*manifest)["failure"].get<std::string>()
                                                                             : std::string("not run (no manifest.json)");
      row.failures.push_back(run.name + ": " + why);
      continue;
    }
    ++row.completed;
    const auto evaluation = read_json(folder / "evaluation.json");
    const auto stats = read_json(folder / "stats.json");
    if (const double a = number_at(evaluation, {"ape", "stats", "rmse"}); std::isfinite(a)) {
      ++row.evaluated;
      ate[entry].push_back(a);
      rpe[entry].push_back(number_at(evaluation, {"rpe", "stats", "rmse"}));
    }
    if (const double r = number_at(stats, {"real_time_factor"}); std::isfinite(r)) rtf[entry].push_back(r);
    double total = 0.0;
    if (stats && stats->contains("vio_resets_by_reason") && (*stats)["vio_resets_by_reason"].is_object())
      for (const auto& [why, n] : (*stats)["vio_resets_by_reason"].items())
        if (n.is_number()) total += n.get<double>();
    resets[entry].push_back(total);
  }
  double unused = 0.0;
  for (auto& row : rows) {
    mean_std(ate[row.cameras], row.ate_mean, row.ate_std);
    mean_std(rpe[row.cameras], row.rpe_mean, row.rpe_std);
    mean_std(rtf[row.cameras], row.rtf_mean, unused);
    mean_std(resets[row.cameras], row.vio_resets_mean, unused);
  }
  return rows;
}

std::string sweep_table_markdown(const std::vector<SweepRow>& rows) {
  std::string out = "| cameras | runs ok | ATE RMSE m (mean ± std) | RPE RMSE m (mean ± std) | real-time factor | VIO resets |\n"
                    "|---|---|---|---|---|---|\n";
  char buf[256];
  for (const auto& r : rows) {
    if (r.evaluated)
      std::snprintf(buf, sizeof buf, "| %s | %d / %d | %.4f ± %.4f | %.4f ± %.4f | %.2f | %.1f |\n", r.cameras.c_str(),
                    r.completed, r.runs, r.ate_mean, r.ate_std, r.rpe_mean, r.rpe_std, r.rtf_mean, r.vio_resets_mean);
    else
      std::snprintf(buf, sizeof buf, "| %s | %d / %d | – | – | %.2f | %.1f |\n", r.cameras.c_str(), r.completed, r.runs,
                    r.rtf_mean, r.vio_resets_mean);
    out += buf;
  }
  return out;
}

std::string sweep_table_csv(const std::vector<SweepRow>& rows) {
  std::string out = "cameras,runs,completed,evaluated,ate_mean_m,ate_std_m,rpe_mean_m,rpe_std_m,real_time_factor,vio_resets\n";
  char buf[256];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%s,%d,%d,%d,%.6f,%.6f,%.6f,%.6f,%.3f,%.2f\n", r.cameras.c_str(), r.runs,
                  r.completed, r.evaluated, r.ate_mean, r.ate_std, r.rpe_mean, r.rpe_std, r.rtf_mean, r.vio_resets_mean);
    out += buf;
  }
  return out;
}

}  // namespace emvlio::runner
