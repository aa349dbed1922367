// Jobs in worker processes (issue #15, deliver 1), against the real `emvlio serve` binary on
// an ephemeral loopback port: a worker killed with SIGSEGV, one over its memory limit and one
// over its wall-time limit each fail their job with the cause while the server keeps serving;
// DELETE and the server's SIGTERM end the worker; a queued job survives a restart as queued;
// a job through a worker gives `emvlio run`'s trajectory byte for byte.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "estimator/io/point_fields.hpp"
#include "render/jpeg.hpp"
#include "tests/server/server_process.hpp"

namespace emvlio::server {
namespace {

namespace fs = std::filesystem;
using testing::id_of;
using testing::state_of;
using testing::test_dir;
using testing::wait_for;
using testing::first_scan_file;
using testing::run_command;
using Clock = std::chrono::steady_clock;
using testing::ServerProcess;

const std::string kBin = EMVLIO_BIN;
const std::string kConfig = std::string(EMVLIO_SOURCE_DIR) + "/config";


// The server's worker processes (its children), found in /proc.
std::vector<pid_t> workers_of(pid_t server) {
  std::vector<pid_t> out;
  for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(server) + "/task")) {
    std::ifstream children(task.path() / "children");
    pid_t pid = 0;
    while (children >> pid) out.push_back(pid);
  }
  return out;
}

bool alive(pid_t pid) { return kill(pid, 0) == 0; }


// A 3 s LiDAR-only sequence folder under <dir>/datasets/good.
std::string make_folder(const std::string& dir) {
  const std::string data = dir + "/datasets";
  EXPECT_EQ(run_command(kBin + " sim --scenario ci_quad --set duration_s=3 --cameras none --out " + data + "/good",
                dir + "/sim.log"),
            0);
  return data;
}

std::string submit(httplib::Client& cli, const std::string& folder) {
  const auto r = cli.Post("/api/jobs", R"({"input": {"folder": ")" + folder + R"("}})", "application/json");
  EXPECT_TRUE(r);
  if (!r) return "";
  EXPECT_EQ(r->status, 202) << r->body;
  return id_of(r->body);
}

nlohmann::json job(httplib::Client& cli, const std::string& id) {
  const auto r = cli.Get(("/api/jobs/" + id).c_str());
  if (!r || r->status != 200) return nlohmann::json::object();
  return nlohmann::json::parse(r->body);
}

bool ended(const std::string& body) {
  const std::string s = state_of(body);
  return s == "completed" || s == "failed" || s == "canceled" || s == "interrupted";
}

// Waits until the job runs in a worker that has published a snapshot; the worker's pid.
pid_t running_worker(httplib::Client& cli, const ServerProcess& server, const std::string& id) {
  EXPECT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) {
    const auto j = nlohmann::json::parse(b);
    return j["state"] == "running" && j["progress"]["snapshot_version"].get<int>() > 0;
  }, 60.0));
  const auto workers = workers_of(server.pid());
  EXPECT_EQ(workers.size(), 1u);
  return workers.empty() ? -1 : workers.front();
}

void expect_serving(httplib::Client& cli) {
  const auto live = cli.Get("/livez");
  ASSERT_TRUE(live) << "the server is down";
  EXPECT_EQ(live->status, 200);
}

TEST(WorkerProcess, ASegfaultInTheWorkerFailsTheJobWithItsSignalAndTheServerStaysUp) {
  const std::string dir = test_dir("worker_segv");
  const std::string data = make_folder(dir);
  ServerProcess server(kBin, dir, data, {"playback_rate=1"});
  httplib::Client cli(server.url());
  const std::string id = submit(cli, "good");
  const pid_t worker = running_worker(cli, server, id);
  ASSERT_GT(worker, 0);
  ASSERT_EQ(kill(worker, SIGSEGV), 0);
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, ended, 10.0));
  const auto j = job(cli, id);
  EXPECT_EQ(j["state"], "failed");
  EXPECT_NE(j["error"].get<std::string>().find("signal 11"), std::string::npos) << j.dump();
  expect_serving(cli);
  const auto png = cli.Get(("/api/jobs/" + id + "/snapshot.png").c_str());  // its last live snapshot
  ASSERT_TRUE(png);
  EXPECT_EQ(png->status, 200);
  EXPECT_TRUE(workers_of(server.pid()).empty());  // reaped: no zombie
  const std::string next = submit(cli, "good");   // and the queue goes on
  EXPECT_FALSE(next.empty());
}

TEST(WorkerProcess, DeleteEndsTheWorkerAndTheJobEndsCanceled) {
  const std::string dir = test_dir("worker_delete");
  const std::string data = make_folder(dir);
  ServerProcess server(kBin, dir, data, {"playback_rate=0.5"});
  httplib::Client cli(server.url());
  const std::string id = submit(cli, "good");
  const pid_t worker = running_worker(cli, server, id);
  ASSERT_GT(worker, 0);
  const auto del = cli.Delete(("/api/jobs/" + id).c_str());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 202);
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, ended, 5.0));
  EXPECT_EQ(job(cli, id)["state"], "canceled");
  EXPECT_FALSE(alive(worker));
}

// A first scan of 40 M points, legal PCD (binary_compressed: 5.5 MB of LZF for 480 MB of
// floats), needs more than the worker's 600 MB of address space (the binary itself maps
// ~0.4 GiB before the job starts).
void write_huge_scan(const std::string& path) {
  const std::uint64_t points = 40'000'000;
  const std::vector<std::uint8_t> raw(points * 12, 0);
  const std::vector<std::uint8_t> packed = io::detail::lzf_compress(raw.data(), raw.size());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << points
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points << "\nDATA binary_compressed\n";
  for (std::uint32_t v : {static_cast<std::uint32_t>(packed.size()), static_cast<std::uint32_t>(raw.size())})
    out.write(reinterpret_cast<const char*>(&v), 4);
  out.write(reinterpret_cast<const char*>(packed.data()), static_cast<std::streamsize>(packed.size()));
}

TEST(WorkerProcess, AWorkerOverItsMemoryLimitFailsOutOfMemory) {
  const std::string dir = test_dir("worker_memory");
  const std::string data = make_folder(dir);
  write_huge_scan(first_scan_file(data + "/good"));
  ServerProcess server(kBin, dir, data, {"job_memory_limit_mb=600"});
  httplib::Client cli(server.url());
  const std::string id = submit(cli, "good");
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, ended, 60.0));
  const auto j = job(cli, id);
  EXPECT_EQ(j["state"], "failed");
  EXPECT_NE(j["error"].get<std::string>().find("out of memory"), std::string::npos) << j.dump();
  EXPECT_NE(j["error"].get<std::string>().find("600 MB"), std::string::npos) << j.dump();
  expect_serving(cli);
}

TEST(WorkerProcess, AJobOverItsWallTimeLimitFailsTimeout) {
  const std::string dir = test_dir("worker_timeout");
  const std::string data = make_folder(dir);
  ServerProcess server(kBin, dir, data, {"playback_rate=0.5", "job_timeout_s=1.5"});
  httplib::Client cli(server.url());
  const std::string id = submit(cli, "good");
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, ended, 20.0));
  const auto j = job(cli, id);
  EXPECT_EQ(j["state"], "failed");
  EXPECT_EQ(j["error"].get<std::string>().rfind("timeout", 0), 0u) << j.dump();
  EXPECT_TRUE(workers_of(server.pid()).empty());
  expect_serving(cli);
}

// SIGTERM: the server ends its worker and exits within 2 s; the running job is interrupted,
// the queued one stays queued and runs under the next server.
TEST(WorkerProcess, SigtermEndsTheWorkersWithinTwoSecondsAndQueuedJobsSurvive) {
  const std::string dir = test_dir("worker_sigterm");
  const std::string data = make_folder(dir);
  std::string running, queued;
  {
    ServerProcess server(kBin, dir, data, {"playback_rate=0.5"});
    httplib::Client cli(server.url());
    running = submit(cli, "good");
    const pid_t worker = running_worker(cli, server, running);
    queued = submit(cli, "good");
    EXPECT_EQ(job(cli, queued)["state"], "queued");
    const auto t0 = Clock::now();
    ASSERT_EQ(kill(server.pid(), SIGTERM), 0);
    const int status = server.wait();
    const double took = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    EXPECT_LT(took, 2.0);
    EXPECT_FALSE(alive(worker));
  }
  ServerProcess again(kBin, dir, data, {});
  httplib::Client cli(again.url());
  EXPECT_EQ(job(cli, running)["state"], "interrupted");
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + queued, ended, 60.0));
  EXPECT_EQ(job(cli, queued)["state"], "completed");
}

// A scan file swapped for a symlink out of the roots after the job's start-time walk: the
// kernel (Landlock) refuses the open and the job fails naming the file. The target is a valid
// scan, so without the sandbox the job would read it and complete.
TEST(WorkerProcess, AFileSwappedForASymlinkOutOfTheRootsDuringTheJobIsNotRead) {
  const std::string dir = test_dir("worker_swap");
  const std::string data = make_folder(dir);
  fs::copy_file(first_scan_file(data + "/good"), dir + "/outside.pcd");
  ServerProcess server(kBin, dir, data, {"playback_rate=1"});
  httplib::Client cli(server.url());
  const std::string id = submit(cli, "good");
  ASSERT_GT(running_worker(cli, server, id), 0);  // started: the walk found nothing wrong
  const auto scans = testing::scan_files(data + "/good");
  ASSERT_FALSE(scans.empty());
  const std::string last = scans.back();
  fs::remove(last);
  fs::create_symlink(dir + "/outside.pcd", last);
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, ended, 20.0));
  const auto j = job(cli, id);
  const std::string log = testing::slurp(dir + "/data/jobs/" + id + "/worker.log");
  if (log.find("not confined") != std::string::npos) GTEST_SKIP() << "no Landlock here: " << log;
  EXPECT_EQ(j["state"], "failed") << j.dump();
  const std::string error = j["error"].get<std::string>();
  EXPECT_NE(error.find(fs::path(last).filename().string() + ": cannot open"), std::string::npos) << error;
  expect_serving(cli);
}

// The worker runs exactly what `emvlio run` runs: the same trajectory, byte for byte.
TEST(WorkerProcess, AJobInAWorkerGivesTheTrajectoryOfEmvlioRun) {
  const std::string dir = test_dir("worker_parity");
  const std::string data = make_folder(dir);
  ASSERT_EQ(run_command(kBin + " run --input " + data + "/good --out " + dir + "/cli", dir + "/run.log"), 0);
  ServerProcess server(kBin, dir, data, {});
  httplib::Client cli(server.url());
  const std::string id = submit(cli, "good");
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, ended, 60.0));
  const auto j = job(cli, id);
  ASSERT_EQ(j["state"], "completed") << j.dump();
  EXPECT_GT(j["progress"]["scans_processed"].get<int>(), 20);
  EXPECT_FALSE(j["progress"]["stage_timings"].empty());  // the extras crossed the pipe
  const auto tum = cli.Get(("/api/jobs/" + id + "/trajectory.tum").c_str());
  ASSERT_TRUE(tum);
  EXPECT_EQ(tum->body, testing::slurp(dir + "/cli/trajectory.tum"));
  const auto metrics = cli.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_NE(metrics->body.find("emvlio_stage_seconds_count{stage=\"features\"}"), std::string::npos);
}

// Camera frames cross the worker's pipe: every camera of the rig has a panel once the job ran.
TEST(WorkerProcess, CameraImagesFromTheWorkerBecomePanels) {
  const std::string dir = test_dir("worker_cameras");
  const std::string data = dir + "/datasets";
  ASSERT_EQ(run_command(kBin + " sim --scenario ci_quad --set duration_s=3 --out " + data + "/cams", dir + "/sim.log"), 0);
  ServerProcess server(kBin, dir, data, {});
  httplib::Client cli(server.url());
  const std::string id = submit(cli, "cams");
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, ended, 120.0));
  ASSERT_EQ(job(cli, id)["state"], "completed") << job(cli, id).dump();
  for (const char* camera : {"front", "left", "right"}) {
    const auto r = cli.Get(("/api/jobs/" + id + "/cameras/" + camera + ".jpg?width=320").c_str());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << camera << ": " << r->body;
    const render::Image img = render::decode_jpeg(std::vector<std::uint8_t>(r->body.begin(), r->body.end()));
    EXPECT_EQ(img.width, 320) << camera;
    EXPECT_EQ(img.channels, 3) << camera;
  }
}

}  // namespace
}  // namespace emvlio::server
