#include "server/job_resolver.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "estimator/io/asl_reader.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/dataset_confinement.hpp"
#include "runner/run_config.hpp"
#include "server/job_json.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;

namespace {

bool is_plain_name(const std::string& s) {
  if (s.empty() || s.size() > 100) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

bool has_dotdot(const std::string& raw) {
  for (const auto& part : fs::path(raw))
    if (part == "..") return true;
  return false;
}

}  // namespace

JobResolver::JobResolver(const std::vector<std::string>& dataset_roots, std::string config_dir)
    : config_dir_(std::move(config_dir)) {
  for (const auto& root : dataset_roots) {
    std::error_code ec;
    const fs::path canonical = fs::canonical(root, ec);
    if (!ec && fs::is_directory(canonical)) roots_.push_back(canonical.string());
  }
}

std::string JobResolver::resolve_path(const std::string& raw, const std::string& field,
                                      bool want_dir) const {
  if (raw.find('\0') != std::string::npos) throw RequestError(400, field, "invalid path");
  if (has_dotdot(raw)) throw RequestError(400, field, "path must not contain '..'");
  // Relative paths are taken relative to the first root, never to the server's cwd.
  fs::path candidate(raw);
  if (candidate.is_relative()) {
    if (roots_.empty()) throw RequestError(400, field, "no dataset roots are configured");
    candidate = fs::path(roots_.front()) / candidate;
  }
  std::error_code ec;
  const fs::path canonical = fs::canonical(candidate, ec);
  // The same message whether the path is missing or outside: existence outside the roots
  // is not the client's business.
  const auto inside = [&](const std::string& root) { return path_is_inside(canonical.string(), root); };
  if (ec || std::none_of(roots_.begin(), roots_.end(), inside))
    throw RequestError(400, field, "not found inside the dataset roots");
  if (want_dir && !fs::is_directory(canonical)) throw RequestError(400, field, "is not a folder");
  if (!want_dir && !fs::is_regular_file(canonical)) throw RequestError(400, field, "is not a file");
  try {
    io::check_dataset_confined(canonical.string(), roots_);
  } catch (const io::DatasetConfinementError& e) {
    throw RequestError(400, field, e.what());
  }
  return canonical.string();
}

runner::InputSpec job_input_spec(const JobSpec& spec, const std::string& config_dir) {
  runner::InputSpec input;
  switch (spec.input_kind) {
    case InputKind::kScenario: input.kind = runner::InputKind::kScenario; break;
    case InputKind::kFolder: input.kind = runner::InputKind::kFolder; break;
    case InputKind::kBag: input.kind = runner::InputKind::kBag; break;
    case InputKind::kAsl: input.kind = runner::InputKind::kAsl; break;
  }
  input.input = spec.input;
  input.cameras = spec.cameras;
  for (const auto& o : spec.scenario_overrides) input.scenario_overrides.push_back(io::parse_override(o));
  input.scenarios_dir = config_dir + "/scenarios";
  return input;
}

std::string job_rig_path(const JobSpec& spec, const std::string& config_dir) {
  if (!spec.rig.empty()) return config_dir + "/rigs/" + spec.rig + ".yaml";
  if (spec.input_kind == InputKind::kAsl) return "";  // made from the dataset's sensor.yaml files
  return runner::default_rig_path(job_input_spec(spec, config_dir), config_dir);
}

runner::RunConfig load_job_config(const JobSpec& spec, const std::string& config_dir) {
  return runner::load_input_run_config(job_input_spec(spec, config_dir), config_dir + "/estimator.yaml",
                                       job_rig_path(spec, config_dir), config_dir, spec.overrides);
}

std::vector<std::string> JobResolver::rigs() const {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(config_dir_ + "/rigs", ec))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

JobSpec JobResolver::resolve(JobSpec spec) const {
  switch (spec.input_kind) {
    case InputKind::kScenario:
      if (!is_plain_name(spec.input))
        throw RequestError(400, "input.scenario", "must be a scenario name (letters, digits, _ -)");
      break;
    case InputKind::kFolder:
      spec.input = resolve_path(spec.input, "input.folder", true);
      break;
    case InputKind::kBag:
      spec.input = resolve_path(spec.input, "input.bag", false);
      break;
    case InputKind::kAsl:
      spec.input = resolve_path(spec.input, "input.asl", true);
      if (!io::asl_mav_dir(spec.input))
        throw RequestError(400, "input.asl", "is not an ASL dataset (no imu0/data.csv in it or in its mav0/)");
      break;
  }
  if (!spec.rig.empty() && !is_plain_name(spec.rig)) throw RequestError(400, "rig", "must be a rig name");
  if (!(spec.input_kind == InputKind::kAsl && spec.rig.empty()) && !fs::is_regular_file(rig_path(spec)))
    throw RequestError(400, "rig", "unknown rig '" + spec.rig + "'");
  check_config(spec);
  return spec;
}

// Loads the effective config exactly as the job will, so a bad override is a 400 now rather
// than a failed job later.
void JobResolver::check_config(const JobSpec& spec) const {
  runner::RunConfig config;
  try {
    config = load_job_config(spec, config_dir_);
  } catch (const io::ConfigError& e) {
    const std::string named = rig_path(spec);  // "": an ASL dataset's own rig
    const bool rig = named.empty() ? fs::path(e.file()) != fs::path(estimator_config_path())
                                   : fs::path(e.file()) == fs::path(named);
    // The loader names the first key component it does not know ("no" of "no.such.key");
    // the client gave the whole key: name that.
    std::string field = e.key_path();
    for (const auto& o : spec.overrides) {
      const std::string key = o.substr(0, o.find('='));
      if (key.rfind(field + ".", 0) == 0) field = key;
    }
    throw RequestError(400, "config." + std::string(rig ? "rig." : "") + field, e.what());
  } catch (const std::exception& e) {
    throw RequestError(400, "config", e.what());
  }
  if (spec.cameras == "all" || spec.cameras == "none") return;
  std::size_t start = 0;
  for (int i = 0;; ++i) {
    const std::size_t comma = spec.cameras.find(',', start);
    const std::string id = spec.cameras.substr(start, comma - start);
    if (config.rig.camera_index_by_id_or_role(id) < 0)
      throw RequestError(400, "cameras[" + std::to_string(i) + "]",
                         "rig '" + spec.rig + "' has no camera with id or role '" + id + "'");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
}

std::string JobResolver::estimator_config_path() const { return config_dir_ + "/estimator.yaml"; }

}  // namespace emvlio::server
