// The in-process source: time order, rates, determinism per seed, fault windows, camera
// selection, and scenario loading errors.
#include <gtest/gtest.h>

#include <functional>

#include "sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace emvlio::sim {
namespace {

ScenarioParams short_quad(double seconds) {
  ScenarioParams s = load_scenario("ci_quad");
  s.duration_s = seconds;
  return s;
}

SimOptions no_cameras(std::optional<std::uint64_t> seed = std::nullopt) {
  SimOptions o;
  o.cameras = "none";
  o.seed = seed;
  return o;
}

TEST(SimSource, StreamsAreTimeOrderedAtTheRigRates) {
  const auto rig = testing::default_rig();
  auto src = make_sim_source(short_quad(2.0), rig, no_cameras());
  EXPECT_TRUE(src->rig().cameras.empty());
  common::Timestamp last = -1;
  int imu = 0, scans = 0;
  while (auto m = src->next()) {
    EXPECT_GE(io::stamp_of(*m), last);
    last = io::stamp_of(*m);
    imu += std::holds_alternative<common::ImuSample>(*m);
    scans += std::holds_alternative<common::LidarScan>(*m);
  }
  EXPECT_EQ(imu, 401);    // 0 .. 2 s at 200 Hz
  EXPECT_EQ(scans, 20);   // full sweeps that end by 2 s
  EXPECT_EQ(src->stats().imu_samples, 401);
  EXPECT_EQ(src->time_span().second, 2'000'000'000);
}

TEST(SimSource, SameSeedSameBytesOtherSeedOtherBytes) {
  const auto rig = testing::default_rig();
  const auto sim = std::make_shared<const Simulation>(short_quad(0.6), rig);
  auto a = make_sim_source(sim, no_cameras(5));
  auto b = make_sim_source(std::make_shared<const Simulation>(short_quad(0.6), rig), no_cameras(5));
  auto c = make_sim_source(sim, no_cameras(6));
  const std::string sa = testing::serialize(*a), sb = testing::serialize(*b), sc = testing::serialize(*c);
  EXPECT_GT(sa.size(), 100000u);
  EXPECT_EQ(std::hash<std::string>{}(sa), std::hash<std::string>{}(sb));
  EXPECT_TRUE(sa == sb);
  EXPECT_FALSE(sa == sc);
}

// The LiDAR worker thread changes nothing: the same stream with prefetching on and off, on a
// scenario with dropped scans (the worker must skip exactly those). With a camera:
// SimCamera.LidarPrefetchGivesTheSameFramesAndScans.
TEST(SimSource, LidarPrefetchGivesTheSameStream) {
  const auto rig = testing::default_rig();
  ScenarioParams faults = load_scenario("ci_faults");
  faults.duration_s = 3.6;  // the dropped scans start at 3.0, 3.1, 3.2 s
  const auto sim = std::make_shared<const Simulation>(faults, rig);
  SimOptions off = no_cameras();
  off.prefetch_lidar = false;
  auto a = make_sim_source(sim, no_cameras()), b = make_sim_source(sim, off);
  const std::string sa = testing::serialize(*a), sb = testing::serialize(*b);
  EXPECT_GT(sa.size(), 100000u);
  EXPECT_TRUE(sa == sb);
  EXPECT_EQ(a->stats().lidar_scans, 33);  // 36 sweeps end by 3.6 s, 3 dropped
  EXPECT_EQ(b->stats().lidar_scans, 33);
  EXPECT_EQ(a->stats().dropped, b->stats().dropped);
}

// A source given up mid-run (its worker blocked on a full queue) shuts down cleanly.
TEST(SimSource, LidarPrefetchStopsWhenTheSourceIsDestroyedEarly) {
  const auto rig = testing::default_rig();
  auto src = make_sim_source(short_quad(3.0), rig, no_cameras());
  int scans = 0;
  while (auto m = src->next())
    if (std::holds_alternative<common::LidarScan>(*m) && ++scans == 2) break;
  EXPECT_EQ(scans, 2);
  src.reset();  // must not hang or crash
}

TEST(SimSource, LidarAndImuFaultWindowsDropTheirData) {
  const auto rig = testing::default_rig();
  auto src = make_sim_source(load_scenario("ci_faults"), rig, no_cameras());
  std::vector<common::Timestamp> scans;
  while (auto m = src->next()) {
    const double t = common::to_seconds(io::stamp_of(*m));
    if (std::holds_alternative<common::ImuSample>(*m)) {
      EXPECT_FALSE(t >= 5.0 && t < 5.05) << t;
    }
    if (std::holds_alternative<common::LidarScan>(*m)) scans.push_back(io::stamp_of(*m));
  }
  const auto st = src->stats();
  EXPECT_EQ(st.dropped.at("lidar_dropped_scan"), 3);  // scans starting at 3.0, 3.1, 3.2 s
  EXPECT_EQ(st.dropped.at("imu_gap"), 10);
  EXPECT_EQ(st.lidar_scans + 3, 60);
}

TEST(SimSource, CameraSelection) {
  const auto rig = testing::default_rig();
  const auto two = select_cameras(rig, "right,front");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].id, "front");  // rig order
  EXPECT_EQ(two[1].id, "right");
  EXPECT_EQ(select_cameras(rig, "all").size(), 3u);
  EXPECT_TRUE(select_cameras(rig, "none").empty());
  EXPECT_THROW(select_cameras(rig, "front,rear"), std::invalid_argument);
}

TEST(SimSimulation, RejectsFaultsOnUnknownSensorsOrOfTheWrongKind) {
  const auto rig = testing::default_rig();
  ScenarioParams s = short_quad(1.0);
  s.faults = {FaultParams{"rear", FaultKind::kBlack, 0.0, 1.0}};
  EXPECT_THROW(Simulation(s, rig), std::invalid_argument);
  s.faults = {FaultParams{"lidar", FaultKind::kFrozen, 0.0, 1.0}};
  EXPECT_THROW(Simulation(s, rig), std::invalid_argument);
}

TEST(SimScenario, AllShippedScenariosLoadAndBuild) {
  const auto names = scenario_names();
  for (const char* n : {"quad_medium", "quad_hard", "corridor", "open_field", "campus_loop", "ci_quad",
                        "ci_corridor", "ci_fast_turns", "ci_faults", "ci_campus"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const auto rig = testing::default_rig();
  for (const auto& n : names) {
    const ScenarioParams s = load_scenario(n);
    EXPECT_EQ(s.name, n);
    // ci_campus has to walk round a block to close its loop: issue #17 allows it 60 s.
    if (n.rfind("ci_", 0) == 0) EXPECT_LE(s.duration_s, n == "ci_campus" ? 60.0 : 15.0) << n;
    else EXPECT_GE(s.duration_s, 60.0) << n;
    EXPECT_GT(build_world(s.world).triangle_count(), 10u) << n;
  }
}

// Scenarios name cameras by role; on ncd_multi (ids cam0, cam3, cam4) they must run as they are.
TEST(SimScenario, ShippedScenariosRunOnTheNewerCollegeRigWithFaultsByRole) {
  const auto rig = io::load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) +
                                                           "/config/rigs/ncd_multi.yaml");
  for (const auto& n : scenario_names()) EXPECT_NO_THROW(Simulation(load_scenario(n), rig)) << n;
  const Simulation sim(load_scenario("quad_hard"), rig);
  const common::Timestamp in_front_fault = common::from_seconds(20.0);  // front saturated 15-28 s
  const FaultParams* f = sim.fault_at("cam0", in_front_fault);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->kind, FaultKind::kSaturated);
  EXPECT_EQ(sim.fault_at("cam3", in_front_fault), nullptr);
  EXPECT_EQ(sim.fault_at("front", in_front_fault), nullptr) << "faults are looked up by camera id";
  const FaultParams* right = sim.fault_at("cam3", common::from_seconds(45.0));  // right black
  ASSERT_NE(right, nullptr);
  EXPECT_EQ(right->kind, FaultKind::kBlack);
  const auto selected = select_cameras(rig, "left,front");
  ASSERT_EQ(selected.size(), 2u);
  EXPECT_EQ(selected[0].id, "cam0");
  EXPECT_EQ(selected[1].id, "cam4");
}

TEST(SimScenario, UnknownNamesAndBadKeysAreReported) {
  try {
    load_scenario("no_such_scenario");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ci_quad"), std::string::npos) << e.what();
  }
  try {
    load_scenario("ci_quad", {{"trajectory.speed_mps", "-1"}});
    FAIL();
  } catch (const io::ConfigError& e) {
    EXPECT_EQ(e.key_path(), "trajectory.speed_mps");
  }
}

}  // namespace
}  // namespace emvlio::sim
