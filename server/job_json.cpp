#include "server/job_json.hpp"

#include <functional>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

namespace emvlio::server {

using nlohmann::json;

namespace {

// Text from outside (file names, error messages quoting a file, ids in a URL) may be any
// bytes: invalid UTF-8 becomes U+FFFD instead of nlohmann's type_error 316 (issue #15, 1).
std::string dump_json(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

[[noreturn]] void bad(const std::string& field, const std::string& message) {
  throw RequestError(400, field, message);
}

bool is_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '-';
}

bool all_key_chars(const std::string& s) {
  if (s.empty() || s.size() > 200) return false;
  for (char c : s)
    if (!is_key_char(c)) return false;
  return true;
}

const std::string& require_string(const json& j, const std::string& field) {
  if (!j.is_string()) bad(field, "must be a string");
  return j.get_ref<const std::string&>();
}

void parse_input(const json& j, JobSpec& spec) {
  if (!j.is_object()) bad("input", "must be an object with one of scenario, folder, bag, asl");
  if (j.size() != 1) bad("input", "must have exactly one of scenario, folder, bag, asl");
  // Not `*j.items().begin()`: that binds to a proxy inside a temporary iterator, dead at the
  // end of the statement (AddressSanitizer: stack-use-after-scope, found by fuzz_job_request).
  const auto first = j.begin();
  const std::string key = first.key();
  const json& value = first.value();
  if (key == "scenario") spec.input_kind = InputKind::kScenario;
  else if (key == "folder") spec.input_kind = InputKind::kFolder;
  else if (key == "bag") spec.input_kind = InputKind::kBag;
  else if (key == "asl") spec.input_kind = InputKind::kAsl;
  else bad("input." + key, "unknown field (expected scenario, folder, bag or asl)");
  spec.input = require_string(value, "input." + key);
  if (spec.input.empty() || spec.input.size() > 4096) bad("input." + key, "must be 1-4096 chars");
}

// Overrides use the keys of --set; each value is kept as its JSON text, which is valid YAML
// for the scalars and lists allowed here, so the config loader parses it as --set would.
// `field` is config (the tuning and rig, as --set) or scenario_config (as --scenario-set).
void parse_overrides(const json& j, const std::string& field, std::vector<std::string>& out) {
  if (!j.is_object()) bad(field, "must be an object of key: value overrides");
  if (j.size() > 200) bad(field, "at most 200 overrides");
  for (const auto& [key, value] : j.items()) {
    if (!all_key_chars(key)) bad(field + "." + key, "key must be letters, digits, _ . -");
    if (value.is_object() || value.is_null()) bad(field + "." + key, "must be a scalar or a list");
    out.push_back(key + "=" + dump_json(value));
  }
}

json overrides_json(const std::vector<std::string>& overrides) {
  json out = json::object();
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    out[o.substr(0, eq)] = json::parse(o.substr(eq + 1), nullptr, false);
  }
  return out;
}

void parse_cameras(const json& j, JobSpec& spec) {
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s != "all" && s != "none") bad("cameras", "must be \"all\", \"none\" or a list of ids");
    spec.cameras = s;
    return;
  }
  if (!j.is_array() || j.empty()) bad("cameras", "must be \"all\", \"none\" or a list of ids");
  std::string joined;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string field = "cameras[" + std::to_string(i) + "]";
    const auto& id = require_string(j[i], field);
    if (!all_key_chars(id) || id.find('.') != std::string::npos) bad(field, "not a camera id");
    joined += (i ? "," : "") + id;
  }
  spec.cameras = joined;
}

json timings_json(const std::map<std::string, odometry::StageTiming>& timings) {
  json out = json::object();
  for (const auto& [name, t] : timings)
    out[name] = {{"count", t.count}, {"mean_ms", t.mean_ms}, {"median_ms", t.median_ms},
                 {"p95_ms", t.p95_ms}};
  return out;
}

json cameras_json(const std::vector<odometry::CameraHealth>& cameras) {
  json out = json::array();
  for (const auto& c : cameras)
    out.push_back({{"id", c.camera_id}, {"health", odometry::health_name(c.health)},
                   {"tracked_features", c.tracked_features}, {"status", c.status}, {"reason", c.reason}});
  return out;
}

json vio_json(const odometry::VioStatus& v) {
  return {{"state", v.state}, {"initializations", v.initializations}, {"sfm_initializations", v.sfm_initializations},
          {"static_initializations", v.static_initializations},
          {"resets", v.resets}, {"features", v.features}, {"last_failure", v.last_failure}};
}

odometry::VioStatus vio_from_json(const json& j) {
  odometry::VioStatus v;
  v.state = j.value("state", std::string("off"));
  v.initializations = j.value("initializations", std::int64_t{0});
  v.sfm_initializations = j.value("sfm_initializations", std::int64_t{0});
  v.static_initializations = j.value("static_initializations", std::int64_t{0});
  v.resets = j.value("resets", std::int64_t{0});
  v.features = j.value("features", 0);
  v.last_failure = j.value("last_failure", std::string());
  return v;
}

json progress_json(const JobProgress& p) {
  return {{"fraction", p.fraction},
          {"sensor_time_s", p.sensor_time_s},
          {"real_time_factor", p.real_time_factor},
          {"scans_processed", p.scans_processed},
          {"health", p.health},
          {"loops", p.loops},
          {"snapshot_version", p.snapshot_version},
          {"stage_timings", timings_json(p.stage_timings)},
          {"cameras", cameras_json(p.cameras)},
          {"vio", vio_json(p.vio)}};
}

json spec_json(const JobSpec& s) {
  json cameras = s.cameras;
  if (s.cameras != "all" && s.cameras != "none") {
    cameras = json::array();
    std::size_t start = 0;
    while (start <= s.cameras.size()) {
      const auto comma = s.cameras.find(',', start);
      cameras.push_back(s.cameras.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return {{"name", s.name},
          {"input", {{input_kind_name(s.input_kind), s.input}}},
          {"rig", s.rig},
          {"config", overrides_json(s.overrides)},
          {"scenario_config", overrides_json(s.scenario_overrides)},
          {"cameras", cameras}};
}

json job_json(const JobInfo& info) {
  json j = spec_json(info.spec);
  j["id"] = info.id;
  j["state"] = job_state_name(info.state);
  j["error"] = info.error;
  j["created_unix_ms"] = info.created_unix_ms;
  j["started_unix_ms"] = info.started_unix_ms;
  j["finished_unix_ms"] = info.finished_unix_ms;
  j["progress"] = progress_json(info.progress);
  j["evaluation"] = info.evaluation_json ? json::parse(*info.evaluation_json, nullptr, false)
                                         : json(nullptr);
  const std::string base = "/api/jobs/" + info.id;
  json artifacts = json::array();
  for (const auto& name : info.artifacts) {
    const ArtifactType* type = find_artifact_type(name);
    artifacts.push_back({{"name", name}, {"url", base + "/" + name},
                         {"content_type", type ? type->content_type : "application/octet-stream"}});
  }
  j["artifacts"] = artifacts;
  j["links"] = {{"self", base}, {"events", base + "/events"}, {"snapshot", base + "/snapshot.png"}};
  return j;
}

}  // namespace

// A key given twice in one object is an error (JSON leaves it undefined; nlohmann keeps the
// last, so {"input": A, "input": B} would silently run B). Names the key by its path.
class DuplicateKeyCheck {
 public:
  bool operator()(int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: keys_.emplace_back(); break;
      case json::parse_event_t::object_end:
        keys_.pop_back();
        if (!path_.empty()) path_.pop_back();
        break;
      case json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        if (!keys_.back().insert(key).second) duplicate_ = field(key);
        next_key_ = key;
        break;
      }
      default: break;
    }
    // The key of a value that opens an object becomes part of the path.
    if (event == json::parse_event_t::object_start && keys_.size() > 1) path_.push_back(next_key_);
    return true;
  }
  const std::string& duplicate() const { return duplicate_; }

 private:
  std::string field(const std::string& key) const {
    std::string f;
    for (const auto& p : path_) f += p + ".";
    return f + key;
  }
  std::vector<std::set<std::string>> keys_;
  std::vector<std::string> path_;
  std::string next_key_, duplicate_;
};

JobSpec parse_job_request(const std::string& body) {
  DuplicateKeyCheck duplicates;
  const json j = json::parse(body, std::ref(duplicates), /*allow_exceptions=*/false);
  if (j.is_discarded()) bad("", "body is not valid JSON");
  if (!duplicates.duplicate().empty()) bad(duplicates.duplicate(), "given twice");
  if (!j.is_object()) bad("", "body must be a JSON object");
  JobSpec spec;
  bool has_input = false;
  for (const auto& [key, value] : j.items()) {
    if (key == "input") {
      parse_input(value, spec);
      has_input = true;
    } else if (key == "rig") {
      spec.rig = require_string(value, "rig");
      if (!all_key_chars(spec.rig) || spec.rig.find("..") != std::string::npos)
        bad("rig", "must be a rig name (letters, digits, _ -)");
    } else if (key == "config") {
      parse_overrides(value, "config", spec.overrides);
    } else if (key == "scenario_config") {
      parse_overrides(value, "scenario_config", spec.scenario_overrides);
    } else if (key == "cameras") {
      parse_cameras(value, spec);
    } else if (key == "name") {
      spec.name = require_string(value, "name");
      if (spec.name.size() > 200) bad("name", "at most 200 characters");
      for (unsigned char c : spec.name)
        if (c < 0x20) bad("name", "must not contain control characters");
    } else {
      bad(key, "unknown field (expected input, rig, config, scenario_config, cameras, name)");
    }
  }
  if (!has_input) bad("input", "is required");
  if (!spec.scenario_overrides.empty() && spec.input_kind != InputKind::kScenario)
    bad("scenario_config", "only with input.scenario");
  return spec;
}

std::string job_to_json(const JobInfo& info) { return dump_json(job_json(info)); }

std::string jobs_page_to_json(const std::vector<JobInfo>& jobs, bool more) {
  json list = json::array();
  for (const auto& info : jobs) list.push_back(job_json(info));
  return dump_json(json{{"jobs", list}, {"next", more && !jobs.empty() ? json(jobs.back().id) : json(nullptr)}});
}

std::string error_to_json(int status, const std::string& field, const std::string& message) {
  return dump_json(json{{"error", {{"status", status}, {"field", field}, {"message", message}}}});
}

std::string progress_event_json(const JobInfo& info) {
  json j = progress_json(info.progress);
  j["id"] = info.id;
  j["state"] = job_state_name(info.state);
  return dump_json(j);
}

std::string state_event_json(const JobInfo& info) {
  return dump_json(json{{"id", info.id}, {"state", job_state_name(info.state)}, {"error", info.error}});
}

std::string snapshot_event_json(const std::string& job_id, std::uint64_t version) {
  return dump_json(json{{"id", job_id}, {"version", version}});
}

std::string job_record_to_json(const JobInfo& info) {
  json j = job_json(info);
  j["artifact_names"] = info.artifacts;
  j["overrides"] = info.spec.overrides;
  j["scenario_overrides"] = info.spec.scenario_overrides;
  j["cameras_raw"] = info.spec.cameras;
  j["evaluation_text"] = info.evaluation_json ? json(*info.evaluation_json) : json(nullptr);
  return dump_json(j);
}

namespace {

odometry::Health health_from_name(const std::string& name) {
  for (auto h : {odometry::Health::kInitializing, odometry::Health::kOk, odometry::Health::kDegraded,
                 odometry::Health::kReinitializing, odometry::Health::kFailed})
    if (name == odometry::health_name(h)) return h;
  return odometry::Health::kInitializing;
}

std::map<std::string, odometry::StageTiming> timings_from_json(const json& timings) {
  std::map<std::string, odometry::StageTiming> out;
  if (!timings.is_object()) return out;
  for (const auto& [name, t] : timings.items())
    out[name] = {t.value("count", std::int64_t{0}), t.value("mean_ms", 0.0), t.value("median_ms", 0.0),
                 t.value("p95_ms", 0.0)};
  return out;
}

std::vector<odometry::CameraHealth> cameras_from_json(const json& cameras) {
  std::vector<odometry::CameraHealth> out;
  if (!cameras.is_array()) return out;
  for (const auto& c : cameras)
    out.push_back({c.value("id", std::string()), health_from_name(c.value("health", std::string())),
                   c.value("tracked_features", 0), c.value("status", std::string()),
                   c.value("reason", std::string())});
  return out;
}

JobProgress progress_from_json(const json& p) {
  JobProgress out;
  out.fraction = p.value("fraction", 0.0);
  out.sensor_time_s = p.value("sensor_time_s", 0.0);
  out.real_time_factor = p.value("real_time_factor", 0.0);
  out.scans_processed = p.value("scans_processed", std::int64_t{0});
  out.health = p.value("health", std::string("initializing"));
  out.loops = p.value("loops", std::int64_t{0});
  out.snapshot_version = p.value("snapshot_version", std::uint64_t{0});
  out.stage_timings = timings_from_json(p.value("stage_timings", json::object()));
  out.cameras = cameras_from_json(p.value("cameras", json::array()));
  out.vio = vio_from_json(p.value("vio", json::object()));
  return out;
}

}  // namespace

JobInfo job_record_from_json(const std::string& text) {
  const json j = json::parse(text);  // the store wrote it: a parse error is a real error
  JobInfo info;
  info.id = j.at("id").get<std::string>();
  info.spec.name = j.value("name", std::string());
  const auto& input = j.at("input");
  const std::string kind = input.begin().key();
  info.spec.input_kind = kind == "folder" ? InputKind::kFolder
                         : kind == "bag"  ? InputKind::kBag
                         : kind == "asl"  ? InputKind::kAsl
                                          : InputKind::kScenario;
  info.spec.input = input.begin().value().get<std::string>();
  info.spec.rig = j.value("rig", std::string());
  info.spec.overrides = j.value("overrides", std::vector<std::string>{});
  info.spec.scenario_overrides = j.value("scenario_overrides", std::vector<std::string>{});
  info.spec.cameras = j.value("cameras_raw", std::string("all"));
  info.state = job_state_from_name(j.at("state").get<std::string>());
  info.error = j.value("error", std::string());
  info.created_unix_ms = j.value("created_unix_ms", std::int64_t{0});
  info.started_unix_ms = j.value("started_unix_ms", std::int64_t{0});
  info.finished_unix_ms = j.value("finished_unix_ms", std::int64_t{0});
  info.progress = progress_from_json(j.value("progress", json::object()));
  if (j.contains("evaluation_text") && j["evaluation_text"].is_string())
    info.evaluation_json = j["evaluation_text"].get<std::string>();
  info.artifacts = j.value("artifact_names", std::vector<std::string>{});
  return info;
}

std::string version_json(const std::string& version, const std::string& build) {
  return dump_json(json{{"name", "emvlio"}, {"version", version}, {"build", build}, {"api", 1}});
}

std::string stats_to_json(const JobInfo& info, double wall_time_s) {
  json j = progress_json(info.progress);
  j["job"] = info.id;
  j["state"] = job_state_name(info.state);
  j["wall_time_s"] = wall_time_s;
  return j.dump(2, ' ', false, json::error_handler_t::replace);
}

std::string snapshot_extras_to_json(const odometry::OdometrySnapshot& s) {
  return dump_json(json{{"stage_timings", timings_json(s.stage_timings)},
                        {"cameras", cameras_json(s.cameras)},
                        {"vio", vio_json(s.vio)}});
}

void snapshot_extras_from_json(const std::string& text, odometry::OdometrySnapshot& s) {
  const json j = json::parse(text);  // throws json::parse_error (a std::exception) when foreign
  if (!j.is_object()) throw std::runtime_error("snapshot extras: not a JSON object");
  s.stage_timings = timings_from_json(j.value("stage_timings", json::object()));
  s.cameras = cameras_from_json(j.value("cameras", json::array()));
  s.vio = vio_from_json(j.value("vio", json::object()));
}

}  // namespace emvlio::server
