// The multi-camera frontend on simulator streams: ids say their camera and never collide over a
// whole ci scenario, results do not depend on the worker count, and quad_hard's blinded front
// camera is marked blind at once and ok again soon after.
#include <gtest/gtest.h>

#include <map>
#include <variant>

#include "estimator/vision/multi_camera_frontend.hpp"
#include "sim/simulation.hpp"
#include "sim_frames.hpp"

namespace emvlio::vision {
namespace {

bool same(const FrameSetResult& a, const FrameSetResult& b) {
  if (a.cameras.size() != b.cameras.size()) return false;
  for (std::size_t c = 0; c < a.cameras.size(); ++c) {
    const auto& x = a.cameras[c].features;
    const auto& y = b.cameras[c].features;
    if (x.size() != y.size() || a.cameras[c].health.status != b.cameras[c].health.status) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].id != y[i].id || x[i].pixel != y[i].pixel) return false;
  }
  return true;
}

TEST(FrontendSim, IdsNeverCollideAcrossThreeCamerasOverAWholeScenario) {
  const common::RigParams rig = testing::sim_rig();
  auto source = sim::make_sim_source(sim::load_scenario("ci_quad"), rig);
  VisionParams serial_params, parallel_params;
  serial_params.workers = 1;
  parallel_params.workers = 2;
  MultiCameraFrontend parallel(rig.cameras, parallel_params), serial(rig.cameras, serial_params);
  FrameSetAssembler assembler(rig.cameras, 0.5);
  std::map<FeatureId, std::uint32_t> owner;       // id -> the camera that reported it
  std::map<FeatureId, std::int64_t> last_seen;    // id -> the set it was last seen in
  std::int64_t sets = 0, observations = 0, mismatches = 0;
  bool reborn = false, wrong_camera = false;
  const auto check = [&](const FrameSet& set) {
    const FrameSetResult r = parallel.process(set);
    mismatches += !same(r, serial.process(set));
    for (const CameraObservations& cam : r.cameras)
      for (const Feature& f : cam.features) {
        ++observations;
        wrong_camera |= f.camera_index != cam.camera_index || camera_index_of(f.id) != cam.camera_index;
        const auto [it, fresh] = owner.emplace(f.id, cam.camera_index);
        wrong_camera |= it->second != cam.camera_index;
        // A lost track never comes back under its id: seen in consecutive sets only.
        if (!fresh && last_seen[f.id] != sets - 1) reborn = true;
        last_seen[f.id] = sets;
      }
    ++sets;
  };
  while (auto m = source->next())
    if (const auto* img = std::get_if<common::CameraImage>(&*m))
      for (const FrameSet& set : assembler.push(*img)) check(set);
  if (auto set = assembler.finish()) check(*set);
  std::printf("%lld frame sets, %lld observations, %zu distinct ids\n", static_cast<long long>(sets),
              static_cast<long long>(observations), owner.size());
  EXPECT_EQ(sets, 201);  // 0 to 10 s at 20 Hz, three cameras per set
  EXPECT_FALSE(wrong_camera);
  EXPECT_FALSE(reborn);
  EXPECT_EQ(mismatches, 0) << "one worker and two disagree";
  EXPECT_GT(owner.size(), 450u);
}

TEST(FrontendSim, BlindedFrontCameraIsBlindWithinOneFrameAndOkWithinHalfASecond) {
  testing::SimCameras sim("quad_hard");
  const sim::FaultParams* fault = nullptr;
  for (const auto& f : sim.simulation().scenario().faults)
    if (f.sensor == "front" && f.kind == sim::FaultKind::kSaturated) fault = &f;
  ASSERT_NE(fault, nullptr);
  MultiCameraFrontend frontend({sim.cameras()[0]}, VisionParams{});
  const common::Timestamp dt = common::from_seconds(0.05);
  double first_blind = -1.0, back_ok = -1.0;
  int ok_before = 0, not_blind_inside = 0;
  for (common::Timestamp t = common::from_seconds(fault->start_s - 2.0);
       t <= common::from_seconds(fault->end_s + 2.0); t += dt) {
    FrameSet set{t, {sim.frame(0, t, true).image}};
    const CameraVerdict v = frontend.process(set).cameras[0].health;
    const double ts = common::to_seconds(t);
    if (ts < fault->start_s) ok_before += v.status == CameraStatus::kOk;
    if (ts >= fault->start_s && ts < fault->end_s) {
      if (first_blind < 0 && v.status == CameraStatus::kBlind) {
        first_blind = ts;
        EXPECT_EQ(v.reason, HealthReason::kSaturated);
      }
      not_blind_inside += v.status != CameraStatus::kBlind;
    }
    if (ts >= fault->end_s && back_ok < 0 && v.status == CameraStatus::kOk) back_ok = ts;
  }
  std::printf("blind from %.2f s (fault %.2f s), ok again at %.2f s (fault ends %.2f s)\n", first_blind,
              fault->start_s, back_ok, fault->end_s);
  EXPECT_GE(ok_before, 35);  // of the 40 frames before the fault
  EXPECT_LE(first_blind - fault->start_s, 0.05 + 1e-9);
  EXPECT_EQ(not_blind_inside, 0);
  ASSERT_GE(back_ok, 0.0);
  EXPECT_LE(back_ok - fault->end_s, 0.5);
}

}  // namespace
}  // namespace emvlio::vision
