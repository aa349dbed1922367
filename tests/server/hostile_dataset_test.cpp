// Issue #15, findings 1, 3 and 4, against a real server (the shipped estimator runner on
// 127.0.0.1:ephemeral): a dataset folder is hostile input. A non-UTF-8 byte in a job's error,
// a symlink inside a folder pointing out of the dataset roots, a FIFO in a folder, a resubmit
// after the folder went bad, an invalid UTF-8 job id in the URL: each gives a clean error and
// the server keeps serving.
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "tests/server/estimator_server.hpp"

namespace emvlio::server::testing {
namespace {

namespace fs = std::filesystem;
const std::string kBin = EMVLIO_BIN;
const std::string kConfig = std::string(EMVLIO_SOURCE_DIR) + "/config";



struct Fixture {
  std::string dir, data;
  std::unique_ptr<ServerApp> app;
};

// A 3 s LiDAR-only folder "good" and copies of it to spoil.
Fixture start(const std::string& name, const std::vector<std::string>& copies) {
  Fixture f;
  f.dir = test_dir(name);
  f.data = f.dir + "/datasets";
  const int rc = run_command(kBin + " sim --scenario ci_quad --set duration_s=3 --cameras none --rig " + kConfig +
                         "/rigs/ncd_multi.yaml --out " + f.data + "/good",
                     f.dir + "/sim.log");
  EXPECT_EQ(rc, 0);
  for (const auto& c : copies) fs::copy(f.data + "/good", f.data + "/" + c, fs::copy_options::recursive);
  f.app = start_estimator_server(f.dir + "/server", {f.data});
  return f;
}

httplib::Result submit(httplib::Client& cli, const std::string& folder) {
  return cli.Post("/api/jobs", R"({"input": {"folder": ")" + folder + R"("}})", "application/json");
}

std::string finished_job(httplib::Client& cli, const std::string& id) {
  EXPECT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) {
    const std::string s = state_of(b);
    return s == "completed" || s == "failed";
  }, 120.0));
  return cli.Get(("/api/jobs/" + id).c_str())->body;
}

void expect_serving(httplib::Client& cli) {
  const auto live = cli.Get("/livez");
  ASSERT_TRUE(live) << "the server is down";
  EXPECT_EQ(live->status, 200);
  const auto list = cli.Get("/api/jobs");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->status, 200);
  EXPECT_TRUE(nlohmann::json::accept(list->body));
}

// Finding 1: a scan file holding "\xff\n" fails its job; the error (which quotes the file)
// reaches the client as valid JSON, the job list and the store survive, and again on resubmit.
TEST(HostileDataset, NonUtf8BytesInAJobsErrorFailTheJobNotTheServer) {
  Fixture f = start("hostile_utf8", {"bad_utf8"});
  const std::string scan = first_scan_file(f.data + "/bad_utf8");
  ASSERT_FALSE(scan.empty());
  std::ofstream(scan, std::ios::binary | std::ios::trunc) << "\xff\xfe garbage \xc3\n";
  httplib::Client cli(f.app->base_url());
  cli.set_read_timeout(60, 0);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const auto r = submit(cli, "bad_utf8");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    const std::string job = finished_job(cli, id_of(r->body));
    EXPECT_EQ(state_of(job), "failed") << job;
    const auto parsed = nlohmann::json::parse(job);  // throws on invalid UTF-8 or broken JSON
    EXPECT_NE(parsed["error"].get<std::string>().find(fs::path(scan).filename().string()), std::string::npos)
        << "the error names the file: " << job;
    expect_serving(cli);
  }
  // An id that is not UTF-8: a 400 naming the field, in valid JSON, no exception text in the
  // headers (it was a 500 with EXCEPTION_WHAT).
  const auto bad_id = cli.Get("/api/jobs/%ff%fe");
  ASSERT_TRUE(bad_id);
  EXPECT_EQ(bad_id->status, 400) << bad_id->body;
  EXPECT_NE(bad_id->body.find("\"field\":\"id\""), std::string::npos) << bad_id->body;
  EXPECT_FALSE(bad_id->has_header("EXCEPTION_WHAT"));
  EXPECT_TRUE(nlohmann::json::accept(bad_id->body)) << bad_id->body;
  f.app->stop();
}

// Finding 4: entries inside a folder are confined too, at any depth, and resubmission checks
// again. The refusal names the entry and never shows the target's contents.
TEST(HostileDataset, SymlinksOutOfTheRootsAndFifosInsideAFolderAreRefused) {
  Fixture f = start("hostile_links", {"passwd_imu", "fifo_imu", "fifo_scan", "inner_link_ok", "later_bad"});
  fs::remove(f.data + "/passwd_imu/imu.csv");
  fs::create_symlink("/etc/passwd", f.data + "/passwd_imu/imu.csv");
  fs::remove(f.data + "/fifo_imu/imu.csv");
  ASSERT_EQ(::mkfifo((f.data + "/fifo_imu/imu.csv").c_str(), 0600), 0);
  const std::string scan = first_scan_file(f.data + "/fifo_scan");
  fs::remove(scan);
  ASSERT_EQ(::mkfifo(scan.c_str(), 0600), 0);
  // A link that stays inside the roots is fine: the good folder's imu.csv.
  fs::remove(f.data + "/inner_link_ok/imu.csv");
  fs::create_symlink(f.data + "/good/imu.csv", f.data + "/inner_link_ok/imu.csv");
  httplib::Client cli(f.app->base_url());
  cli.set_read_timeout(60, 0);

  const struct {
    const char* folder;
    const char* says;
  } refused[] = {{"passwd_imu", "imu.csv: is a symlink that leaves the dataset roots"},
                 {"fifo_imu", "imu.csv: is a FIFO"},
                 {"fifo_scan", "is a FIFO"}};
  for (const auto& c : refused) {
    SCOPED_TRACE(c.folder);
    const auto r = submit(cli, c.folder);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << r->body;
    EXPECT_NE(r->body.find(c.says), std::string::npos) << r->body;
    EXPECT_NE(r->body.find("input.folder"), std::string::npos) << r->body;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << "file contents leaked: " << r->body;
  }
  const auto ok = submit(cli, "inner_link_ok");
  ASSERT_TRUE(ok);
  ASSERT_EQ(ok->status, 202) << ok->body;
  EXPECT_EQ(state_of(finished_job(cli, id_of(ok->body))), "completed");

  // Accepted while good, spoiled afterwards: resubmitting is refused like a new submission.
  const auto first = submit(cli, "later_bad");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 202) << first->body;
  const std::string id = id_of(first->body);
  ASSERT_EQ(state_of(finished_job(cli, id)), "completed");
  fs::remove(f.data + "/later_bad/imu.csv");
  fs::create_symlink("/etc/passwd", f.data + "/later_bad/imu.csv");
  const auto again = cli.Post(("/api/jobs/" + id + "/resubmit").c_str(), "", "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 400) << again->body;
  EXPECT_NE(again->body.find("leaves the dataset roots"), std::string::npos) << again->body;
  expect_serving(cli);
  f.app->stop();
}


// Finding 3: the job store locked by another process past its busy timeout while a job
// finishes. The write is retried, then counted in /metrics and given up; the job still reads
// as completed (from memory) at once, and the server keeps serving.
TEST(HostileStore, ALockedStoreFailsTheWriteNotTheServer) {
  const std::string dir = test_dir("hostile_store");
  auto runner = std::make_unique<FakeRunner>();
  FakeRunner& fake = *runner;
  fake.hold = true;
  auto app = start_server(test_params(dir), std::move(runner));
  httplib::Client cli(app->base_url());
  const auto r = cli.Post("/api/jobs", R"({"input": {"scenario": "ci_fake"}})", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = id_of(r->body);
  ASSERT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) { return state_of(b) == "running"; }));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/data/jobs.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  fake.hold = false;
  EXPECT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) { return state_of(b) == "completed"; }, 3.0))
      << "a finished job waits for its record to be written";
  const auto t0 = std::chrono::steady_clock::now();
  const auto live = cli.Get("/livez");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  EXPECT_TRUE(wait_for(cli, "/metrics", [](const std::string& b) {
    return b.find("emvlio_store_errors_total 0") == std::string::npos &&
           b.find("emvlio_store_errors_total ") != std::string::npos;
  }, 40.0)) << cli.Get("/metrics")->body;
  sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  expect_serving(cli);
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
