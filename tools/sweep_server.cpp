#include "tools/sweep_server.hpp"

#include <Eigen/Core>  // before httplib: <resolv.h> defines _res, which Eigen's headers use
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "estimator/io/atomic_file.hpp"
#include "runner/run_manifest.hpp"

namespace emvlio::tools {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// "key=value" with the value as JSON when it parses, else as a string (as --set reads YAML).
void add_override(json& object, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw std::runtime_error("'" + kv + "' is not KEY=VALUE");
  const json value = json::parse(kv.substr(eq + 1), nullptr, false);
  object[kv.substr(0, eq)] = value.is_discarded() ? json(kv.substr(eq + 1)) : value;
}

json job_request(const runner::SweepSpec& spec, const runner::SweepRun& run, const SweepServer& server) {
  json body = {{"input", {{"scenario", spec.scenario}}}, {"name", run.name}, {"config", json::object()},
               {"scenario_config", json::object()}};
  if (!server.rig.empty()) body["rig"] = server.rig;
  if (run.cameras == "all" || run.cameras == "none") {
    body["cameras"] = run.cameras;
  } else {
    body["cameras"] = runner::split_list(run.cameras, ',');
  }
  for (const auto& kv : spec.sets) add_override(body["config"], kv);
  for (const auto& kv : spec.scenario_sets) add_override(body["scenario_config"], kv);
  if (run.seed) body["scenario_config"]["seed"] = *run.seed;
  return body;
}

class Server {
 public:
  explicit Server(const SweepServer& s) : cli_(s.url) {
    cli_.set_read_timeout(60, 0);
    if (!s.token.empty()) headers_ = {{"Authorization", "Bearer " + s.token}};
  }
  httplib::Result get(const std::string& path) { return cli_.Get(path.c_str(), headers_); }
  httplib::Result post(const std::string& path, const std::string& body) {
    return cli_.Post(path.c_str(), headers_, body, "application/json");
  }

 private:
  httplib::Client cli_;
  httplib::Headers headers_;
};

// Submits one run; "" when the queue is full (429: try again later).
std::string submit(Server& server, const json& body) {
  const auto r = server.post("/api/jobs", body.dump());
  if (!r) throw std::runtime_error("the server does not answer (" + httplib::to_string(r.error()) + ")");
  if (r->status == 429) return "";
  if (r->status != 202) throw std::runtime_error("the server refused the job (" + std::to_string(r->status) + "): " + r->body);
  return json::parse(r->body).at("id").get<std::string>();
}

// Downloads a finished job's results into its run folder, with the manifest; true if completed.
bool fetch(Server& server, const std::string& id, const json& job, const std::string& folder) {
  fs::create_directories(folder);
  for (const char* name : {"evaluation.json", "stats.json", "trajectory.tum"}) {
    const auto r = server.get("/api/jobs/" + id + "/" + name);
    if (r && r->status == 200) io::write_file_atomically(folder + "/" + name, r->body);
  }
  const bool completed = job.at("state") == "completed";
  const std::string error = job.value("error", std::string());
  runner::write_manifest(folder + "/manifest.json", folder,
                         {completed, completed ? 0 : 1, completed ? "" : "job " + id + " " + job.at("state").get<std::string>() + ": " + error});
  return completed;
}

}  // namespace

int run_on_server(const std::string& dir, const runner::SweepSpec& spec, const std::vector<runner::SweepRun>& runs,
                  const SweepServer& options) {
  if (spec.scenario.empty()) throw std::runtime_error("--server runs scenario sweeps only");
  Server server(options);
  std::map<std::string, std::size_t> pending;  // job id -> run
  std::size_t next = 0;
  int failed = 0;
  while (next < runs.size() || !pending.empty()) {
    while (next < runs.size()) {
      const std::string id = submit(server, job_request(spec, runs[next], options));
      if (id.empty()) break;  // queue full: submit more once some finish
      std::cerr << "emvlio sweep: " << runs[next].name << " is job " << id << "\n";
      pending[id] = next++;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    for (auto it = pending.begin(); it != pending.end();) {
      const auto r = server.get("/api/jobs/" + it->first);
      if (!r || r->status != 200) throw std::runtime_error("job " + it->first + " cannot be read from the server");
      const json job = json::parse(r->body);
      const std::string state = job.at("state").get<std::string>();
      if (state == "queued" || state == "running") {
        ++it;
        continue;
      }
      const auto& run = runs[it->second];
      const bool ok = fetch(server, it->first, job, runner::run_folder(dir, run));
      failed += ok ? 0 : 1;
      std::cerr << "emvlio sweep: " << run.name << " " << state << "\n";
      it = pending.erase(it);
    }
  }
  return failed;
}

}  // namespace emvlio::tools
