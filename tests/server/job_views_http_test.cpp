// Issue #20's endpoints over real HTTP (fake runner): trajectory.json aligned onto the job's
// ground truth, the camera panels (JPEG at the asked width, 404/400, ETag/304) and the
// comparison of runs as JSON and CSV.
#include "render/jpeg.hpp"
#include "tests/server/test_support.hpp"

namespace emvlio::server::testing {
namespace {

std::string completed_job(httplib::Client& cli, const std::string& name) {
  auto r = cli.Post("/api/jobs", R"({"input": {"scenario": "ci_fake"}, "name": ")" + name + R"("})", "application/json");
  EXPECT_EQ(r->status, 202);
  const std::string id = id_of(r->body);
  EXPECT_TRUE(wait_for(cli, "/api/jobs/" + id, [](const std::string& b) { return state_of(b) == "completed"; }));
  return id;
}

std::string error_field(const std::string& body) {
  const auto j = nlohmann::json::parse(body, nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"]["field"].get<std::string>() : "";
}

class JobViews : public ::testing::Test {
 protected:
  void SetUp() override {
    auto runner = std::make_unique<FakeRunner>();
    runner->ground_truth = true;
    app_ = start_server(test_params(test_dir("job_views")), std::move(runner));
    cli_ = std::make_unique<httplib::Client>(app_->base_url());
  }
  void TearDown() override { app_->stop(); }
  std::unique_ptr<ServerApp> app_;
  std::unique_ptr<httplib::Client> cli_;
};

TEST_F(JobViews, TrajectoryIsAlignedOntoTheGroundTruth) {
  const std::string id = completed_job(*cli_, "a");
  const auto r = cli_->Get(("/api/jobs/" + id + "/trajectory.json").c_str());
  ASSERT_EQ(r->status, 200);
  const auto t = nlohmann::json::parse(r->body);
  EXPECT_EQ(t["aligned"], "se3");
  // The ground truth is the estimate moved by T_gt_est: aligned, the two coincide.
  const Eigen::Vector3d first = FakeRunner::fake_gt_transform() * Eigen::Vector3d(5, 0, 0);
  EXPECT_NEAR(t["estimate"][0][0].get<double>(), first.x(), 2e-3);
  EXPECT_NEAR(t["estimate"][0][1].get<double>(), first.y(), 2e-3);
  EXPECT_EQ(t["estimate"].size(), t["ground_truth"].size());
  for (std::size_t i = 0; i < t["estimate"].size(); ++i) {
    EXPECT_NEAR(t["estimate"][i][0].get<double>(), t["ground_truth"][i][0].get<double>(), 2e-3) << i;
    EXPECT_LT(t["ape"][i].get<double>(), 1e-3) << i;
  }
  EXPECT_EQ(t["ape_over_time"].size(), 12u);
  EXPECT_LT(t["ape_rmse"].get<double>(), 1e-3);
}

TEST_F(JobViews, CameraPanelIsAJpegAtTheAskedWidthWithEtags) {
  const std::string id = completed_job(*cli_, "a");
  const std::string path = "/api/jobs/" + id + "/cameras/cam0.jpg";
  const auto r = cli_->Get((path + "?width=200").c_str());
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/jpeg");
  const render::Image img = render::decode_jpeg(std::vector<std::uint8_t>(r->body.begin(), r->body.end()));
  EXPECT_EQ(img.width, 200);
  EXPECT_EQ(img.height, 125);  // 64 x 40
  const std::string etag = r->get_header_value("ETag");
  EXPECT_NE(etag.find(id + "-cam0-12-200"), std::string::npos) << etag;  // the 12th frame
  const auto again = cli_->Get((path + "?width=200").c_str(), httplib::Headers{{"If-None-Match", etag}});
  EXPECT_EQ(again->status, 304);
  EXPECT_EQ(cli_->Get((path + "?width=120").c_str(), httplib::Headers{{"If-None-Match", etag}})->status, 200);
  EXPECT_EQ(cli_->Get(path.c_str())->status, 200);  // default width
  for (const char* bad : {"?width=0", "?width=abc", "?width=99999", "?width=-5", "?width="}) {
    const auto b = cli_->Get((path + bad).c_str());
    EXPECT_EQ(b->status, 400) << bad;
    EXPECT_EQ(error_field(b->body), "width") << bad;
  }
  const auto unknown = cli_->Get(("/api/jobs/" + id + "/cameras/cam9.jpg").c_str());
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(error_field(unknown->body), "camera");
  EXPECT_NE(unknown->body.find("no camera 'cam9'"), std::string::npos) << unknown->body;
  EXPECT_EQ(cli_->Get("/api/jobs/j99999999/cameras/cam0.jpg")->status, 404);
  EXPECT_EQ(cli_->Get(("/api/jobs/" + id + "/cameras/..%2Fjob.jpg").c_str())->status, 404);
}

TEST_F(JobViews, CompareListsTheJobsAsJsonAndCsv) {
  const std::string a = completed_job(*cli_, "first"), b = completed_job(*cli_, "second");
  const auto r = cli_->Get(("/api/compare?jobs=" + b + "," + a).c_str());
  ASSERT_EQ(r->status, 200) << r->body;
  const auto j = nlohmann::json::parse(r->body);
  ASSERT_EQ(j["jobs"].size(), 2u);
  EXPECT_EQ(j["jobs"][0]["id"], b);  // the order asked for
  EXPECT_EQ(j["jobs"][1]["name"], "first");
  EXPECT_TRUE(j["jobs"][0]["ate_rmse_m"].is_null());  // the fake writes no evaluation.json
  EXPECT_GT(j["jobs"][0]["real_time_factor"].get<double>(), 0.0);
  const auto csv = cli_->Get(("/api/compare?format=csv&jobs=" + a + "," + b).c_str());
  ASSERT_EQ(csv->status, 200);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
  EXPECT_EQ(std::count(csv->body.begin(), csv->body.end(), '\n'), 3);
  EXPECT_EQ(csv->body.find(a + ",first,ci_fake"), csv->body.find("\r\n") + 2) << csv->body;
  const std::pair<std::string, int> bad[] = {{"", 400}, {"?jobs=", 400}, {"?jobs=x1", 400},
                                             {"?jobs=" + a + "," + a, 400}, {"?jobs=j99999999", 404},
                                             {"?jobs=" + a + "&format=xml", 400}};
  for (const auto& [query, status] : bad) EXPECT_EQ(cli_->Get(("/api/compare" + query).c_str())->status, status) << query;
}

}  // namespace
}  // namespace emvlio::server::testing
