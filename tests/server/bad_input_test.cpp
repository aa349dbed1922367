// Table-driven: each malformed or hostile request gets the right 4xx (and names the field
// where there is one), and the server keeps serving afterwards.
#include <filesystem>

#include "tests/server/test_support.hpp"

namespace emvlio::server::testing {
namespace {

const char* kToken = "s3cret-token";

struct BadRequest {
  const char* what;
  const char* method;
  std::string path;
  std::string body;
  int status;
  const char* field;        // expected "field" in the error JSON; nullptr: not checked
  const char* token = kToken;  // Authorization: Bearer <token>; nullptr: none
};

std::string job_with(const std::string& input) {
  return R"({"input": )" + input + "}";
}

httplib::Result send(httplib::Client& cli, const BadRequest& b) {
  httplib::Headers h;
  if (b.token) h.emplace("Authorization", std::string("Bearer ") + b.token);
  const std::string m = b.method;
  if (m == "GET") return cli.Get(b.path.c_str(), h);
  if (m == "POST") return cli.Post(b.path.c_str(), h, b.body, "application/json");
  if (m == "PUT") return cli.Put(b.path.c_str(), h, b.body, "application/json");
  if (m == "PATCH") return cli.Patch(b.path.c_str(), h, b.body, "application/json");
  return cli.Delete(b.path.c_str(), h);
}

TEST(ServerBadInput, EachGetsTheRight4xxAndTheServerKeepsServing) {
  const std::string dir = test_dir("bad_input");
  ServerParams params = test_params(dir);
  params.token = kToken;
  params.max_body_bytes = 4096;
  // A symlink inside the root that points outside it must not let a request out.
  std::filesystem::create_directory_symlink("/etc", dir + "/roots/datasets/escape");
  std::filesystem::create_directories(dir + "/outside");
  auto app = start_server(params, std::make_unique<FakeRunner>());
  httplib::Client cli(app->base_url());
  const std::string root = dir + "/roots/datasets";

  const std::vector<BadRequest> table = {
      {"malformed JSON", "POST", "/api/jobs", "{\"input\": ", 400, ""},
      {"not an object", "POST", "/api/jobs", "[1, 2]", 400, ""},
      {"unknown field", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "bogus": 1})", 400, "bogus"},
      {"missing input", "POST", "/api/jobs", R"({"name": "x"})", 400, "input"},
      {"unknown input kind", "POST", "/api/jobs", job_with(R"({"video": "x"})"), 400, "input.video"},
      {"two inputs", "POST", "/api/jobs", job_with(R"({"scenario": "a", "bag": "b"})"), 400, "input"},
      {"wrong type", "POST", "/api/jobs", job_with(R"({"scenario": 5})"), 400, "input.scenario"},
      {"unknown scenario", "POST", "/api/jobs", job_with(R"({"scenario": "nope"})"), 400, "input.scenario"},
      {"scenario path", "POST", "/api/jobs", job_with(R"({"scenario": "../x"})"), 400, "input.scenario"},
      {"huge body", "POST", "/api/jobs", std::string(100000, ' '), 413, nullptr},
      {"dotdot folder", "POST", "/api/jobs", job_with(R"({"folder": "seq1/../../outside"})"), 400, "input.folder"},
      {"absolute outside", "POST", "/api/jobs", job_with(R"({"folder": "/etc"})"), 400, "input.folder"},
      {"outside via abs path", "POST", "/api/jobs", job_with("{\"folder\": \"" + dir + "/outside\"}"), 400, "input.folder"},
      {"symlink escape", "POST", "/api/jobs", job_with(R"({"bag": "escape/passwd"})"), 400, "input.bag"},
      {"missing bag", "POST", "/api/jobs", job_with("{\"bag\": \"" + root + "/none.bag\"}"), 400, "input.bag"},
      {"folder is not a bag", "POST", "/api/jobs", job_with(R"({"bag": "seq1"})"), 400, "input.bag"},
      {"unknown rig", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "rig": "nope"})", 400, "rig"},
      {"rig traversal", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "rig": "../x"})", 400, "rig"},
      {"bad config key", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "config": {"lio.bogus": 1}})", 400, "config.lio.bogus"},
      {"unknown config key named whole", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "config": {"no.such.key": 1}})", 400, "config.no.such.key"},
      {"duplicate key", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "input": {"scenario": "x"}})", 400, "input"},
      {"duplicate nested key", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "config": {"a": 1, "a": 2}})", 400, "config.a"},
      {"config out of range", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "config": {"rig.lidar.min_range_m": -2}})", 400, "config.rig.lidar.min_range_m"},
      {"config object value", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "config": {"lio": {}}})", 400, "config.lio"},
      {"scenario_config on a folder", "POST", "/api/jobs", R"({"input": {"folder": "seq1"}, "scenario_config": {"seed": 2}})", 400, "scenario_config"},
      {"scenario_config not an object", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "scenario_config": 3})", 400, "scenario_config"},
      {"scenario_config object value", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "scenario_config": {"world": {}}})", 400, "scenario_config.world"},
      {"bad cameras", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "cameras": "some"})", 400, "cameras"},
      {"unknown camera", "POST", "/api/jobs", R"({"input": {"scenario": "ci_fake"}, "cameras": ["cam9"]})", 400, "cameras[0]"},
      {"bad id", "GET", "/api/jobs/xyz", "", 400, "id"},
      {"bad id traversal", "GET", "/api/jobs/..%2F..%2Fetc", "", 400, "id"},
      {"bad id delete", "DELETE", "/api/jobs/j1", "", 400, "id"},
      {"unknown job", "GET", "/api/jobs/j99999999", "", 404, "id"},
      {"unknown artifact", "GET", "/api/jobs/j99999999/secrets.txt", "", 404, nullptr},
      {"wrong token", "GET", "/api/jobs", "", 401, "Authorization", "wrong"},
      {"no token", "GET", "/metrics", "", 401, "Authorization", nullptr},
      {"wrong method PUT", "PUT", "/api/jobs", "{}", 405, nullptr},
      {"wrong method PATCH", "PATCH", "/api/jobs/j00000001", "{}", 405, nullptr},
      {"wrong method DELETE", "DELETE", "/api/version", "", 405, nullptr},
      {"static traversal", "GET", "/static/../../etc/passwd", "", 404, nullptr},
      {"static encoded traversal", "GET", "/static/..%2f..%2fetc%2fpasswd", "", 404, nullptr},
      {"unknown static", "GET", "/static/secret.yaml", "", 404, nullptr},
  };
  for (const auto& b : table) {
    SCOPED_TRACE(b.what);
    auto r = send(cli, b);
    ASSERT_TRUE(r) << "no response";
    EXPECT_EQ(r->status, b.status) << r->body;
    if (b.field) {
      EXPECT_NE(r->body.find(std::string("\"field\":\"") + b.field + "\""), std::string::npos) << r->body;
    }
    EXPECT_EQ(cli.Get("/livez")->status, 200);
  }
  // The good request still works with the token, and nothing was written outside data_dir.
  httplib::Headers h{{"Authorization", std::string("Bearer ") + kToken}};
  auto ok = cli.Post("/api/jobs", h, R"({"input": {"scenario": "ci_fake"}})", "application/json");
  EXPECT_EQ(ok->status, 202) << ok->body;
  EXPECT_TRUE(std::filesystem::is_empty(dir + "/outside"));
  app->stop();
}

// Issue #15, findings 5 and 6: DNS rebinding (a foreign Host), CSRF (a foreign Origin, a
// text/plain body), OPTIONS and wrong methods (405 with Allow), many ranges (416), and the
// page's framing and content policy.
TEST(ServerBadInput, BrowserFacingGuards) {
  const std::string dir = test_dir("browser_guards");
  auto app = start_server(test_params(dir), std::make_unique<FakeRunner>());
  httplib::Client cli(app->base_url());
  const std::string job = R"({"input": {"scenario": "ci_fake"}})";
  const auto expect_error = [](const httplib::Result& r, int status, const std::string& field) {
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, status) << r->body;
    EXPECT_NE(r->body.find("\"field\":\"" + field + "\""), std::string::npos) << r->body;
  };
  expect_error(cli.Get("/api/jobs", {{"Host", "evil.example:8080"}}), 421, "Host");
  expect_error(cli.Post("/api/jobs", {{"Host", "rebound.example"}}, job, "application/json"), 421, "Host");
  EXPECT_EQ(cli.Get("/api/jobs", {{"Host", "localhost"}})->status, 200);
  expect_error(cli.Post("/api/jobs", {{"Origin", "http://evil.example"}}, job, "application/json"), 403, "Origin");
  expect_error(cli.Post("/api/jobs", job, "text/plain"), 415, "Content-Type");
  expect_error(cli.Delete("/api/jobs/j00000001", {{"Origin", "null"}}), 403, "Origin");
  const auto same_origin = cli.Post("/api/jobs", {{"Origin", app->base_url()}}, job, "application/json; charset=utf-8");
  ASSERT_TRUE(same_origin);
  EXPECT_EQ(same_origin->status, 202) << same_origin->body;

  const auto options = cli.Options("/api/jobs");
  ASSERT_TRUE(options);
  EXPECT_EQ(options->status, 405);
  EXPECT_EQ(options->get_header_value("Allow"), "GET, HEAD, POST");
  const auto put = cli.Put("/api/jobs", "", "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 405);

  const auto ranges = cli.Get("/static/app.js", {{"Range", "bytes=0-,0-,0-,0-"}});
  expect_error(ranges, 416, "Range");
  const auto one_range = cli.Get("/static/app.js", {{"Range", "bytes=0-9"}});
  ASSERT_TRUE(one_range);
  EXPECT_EQ(one_range->status, 206);
  EXPECT_EQ(one_range->body.size(), 10u);

  const auto page = cli.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->get_header_value("X-Frame-Options"), "DENY");
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("frame-ancestors 'none'"), std::string::npos);
  EXPECT_EQ(cli.Get("/livez")->status, 200);
  app->stop();
}

TEST(ServerBadInput, NonLoopbackBindNeedsAToken) {
  ServerParams p;
  p.host = "0.0.0.0";
  EXPECT_THROW(check_bind_rule(p), std::invalid_argument);
  p.token = "t";
  EXPECT_NO_THROW(check_bind_rule(p));
  p = ServerParams{};
  EXPECT_NO_THROW(check_bind_rule(p));
  EXPECT_TRUE(is_loopback_host("127.0.0.2"));
  EXPECT_FALSE(is_loopback_host("128.0.0.1"));
}

TEST(ServerBadInput, StreamCapGives503) {
  const std::string dir = test_dir("stream_cap");
  ServerParams params = test_params(dir);
  params.max_sse_streams = 1;
  auto runner = std::make_unique<FakeRunner>();
  runner->hold = true;
  FakeRunner* fake = runner.get();
  auto app = start_server(params, std::move(runner));
  httplib::Client cli(app->base_url());
  auto r = cli.Post("/api/jobs", R"({"input": {"scenario": "ci_fake"}})", "application/json");
  const std::string id = id_of(r->body);
  std::atomic<bool> opened{false};
  std::thread holder([&] {
    httplib::Client c2(app->base_url());
    c2.Get(("/api/jobs/" + id + "/events").c_str(), [&](const char*, std::size_t) {
      opened = true;
      return true;
    });
  });
  while (!opened) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto second = cli.Get(("/api/jobs/" + id + "/events").c_str());
  EXPECT_EQ(second->status, 503);
  fake->hold = false;
  holder.join();  // the stream ends with the job
  app->stop();
}

}  // namespace
}  // namespace emvlio::server::testing
