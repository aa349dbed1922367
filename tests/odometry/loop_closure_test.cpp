// Loop closure over keyframes (issue #17) on a synthetic town: two laps around a block with
// drifting odometry. The revisits must be found (Scan Context or radius), verified by the scan
// matcher, every accepted loop within 0.3 m / 2 deg of the truth (the walk's corner returns
// a verified match 1 m off along the street, twice: the graph must reject those), and the
// corrected poses must undo most of the drift; one lap (no revisit) closes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/common/lie.hpp"
#include "estimator/odometry/loop_closure.hpp"
#include "estimator/odometry/loop_closure_worker.hpp"

namespace emvlio::odometry {
namespace {

struct Block {
  Eigen::Vector2d min, max;
  double height;
};

// A 60 x 60 m town: a central block the walk goes round and buildings of varied sizes and
// heights around it, so every stretch of the walk sees a different skyline.
std::vector<Block> town() {
  std::vector<Block> b{{{-10, -10}, {10, 10}, 12.0}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 14; ++i) {
    const double angle = i * 2 * M_PI / 14 + 0.2 * u(rng), r = 27.0 + 4.0 * u(rng);
    const Eigen::Vector2d c(r * std::cos(angle), r * std::sin(angle));
    const Eigen::Vector2d half(2.0 + 4.0 * u(rng), 2.0 + 4.0 * u(rng));
    b.push_back({c - half, c + half, 3.0 + 15.0 * u(rng)});
  }
  return b;
}

// What a keyframe at T_world_imu sees, in its IMU frame: the ground within 20 m on a 0.7 m
// grid and every wall face turned towards it within 30 m on a 0.5 m grid, 1 cm of noise.
common::PointVector observe(const std::vector<Block>& blocks, const Eigen::Isometry3d& T_world_imu, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.f, 0.01f);
  const Eigen::Vector3d o = T_world_imu.translation();
  const Eigen::Isometry3d T_imu_world = T_world_imu.inverse();
  common::PointVector out;
  auto add = [&](const Eigen::Vector3d& w) {
    const Eigen::Vector3d p = T_imu_world * w;
    out.emplace_back(static_cast<float>(p.x()) + noise(rng), static_cast<float>(p.y()) + noise(rng),
                     static_cast<float>(p.z()) + noise(rng));
  };
  for (double x = std::floor(o.x()) - 20; x <= o.x() + 20; x += 0.7)
    for (double y = std::floor(o.y()) - 20; y <= o.y() + 20; y += 0.7)
      if (std::hypot(x - o.x(), y - o.y()) < 20.0) add({x, y, 0.0});
  for (const auto& b : blocks)
    for (int axis = 0; axis < 2; ++axis)
      for (int side = 0; side < 2; ++side) {
        const double fixed = side ? b.max[axis] : b.min[axis];
        if ((side ? o[axis] - fixed : fixed - o[axis]) <= 0) continue;  // faces away
        const int other = 1 - axis;
        for (double s = b.min[other]; s <= b.max[other]; s += 0.5)
          for (double z = 0.25; z <= b.height; z += 0.5) {
            Eigen::Vector3d w;
            w[axis] = fixed, w[other] = s, w[2] = z;
            if ((w - o).norm() < 30.0) add(w);
          }
      }
  return out;
}

struct Walk {
  std::vector<Eigen::Isometry3d> truth, odometry;
  std::vector<common::Timestamp> stamps;
};

// Laps around the central block on a 30 x 30 m square, a keyframe every metre and second;
// the odometry drifts 0.5 % in length and 0.05 deg of yaw per keyframe.
Walk walk(int laps) {
  Walk w;
  Eigen::Isometry3d T = common::make_isometry(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-15, -15, 1.8));
  Eigen::Isometry3d O = T;
  const double bias = 0.05 * M_PI / 180.0;
  for (int k = 0; k < laps * 120; ++k) {
    w.truth.push_back(T);
    w.odometry.push_back(O);
    w.stamps.push_back(static_cast<common::Timestamp>(k) * 1'000'000'000LL);
    const double turn = k % 30 == 29 ? M_PI / 2 : 0.0;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
    step.linear() = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d measured = step;
    measured.translation() *= 1.005;
    measured.linear() = Eigen::AngleAxisd(turn + bias, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T = T * step;
    O = O * measured;
  }
  return w;
}

LoopClosureParams enabled() {
  LoopClosureParams p;
  p.enabled = true;
  return p;
}

LoopClosure run(const Walk& w, const std::vector<Block>& blocks, LoopClosureParams params = enabled()) {
  LoopClosure lc(params, registration::ScanMatchParams{}, map::MapParams{}, 0.2);
  std::mt19937 rng(1);
  for (std::size_t k = 0; k < w.truth.size(); ++k)
    lc.add_keyframe(w.stamps[k], w.odometry[k], {}, observe(blocks, w.truth[k], rng));
  return lc;
}

double mean_error(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i].translation() - b[i].translation()).norm();
  return s / static_cast<double>(a.size());
}

TEST(LoopClosure, TwoLapsAreClosedAndTheDriftUndone) {
  const auto blocks = town();
  const Walk w = walk(2);
  const LoopClosure lc = run(w, blocks);
  std::vector<Eigen::Isometry3d> corrected;
  for (std::size_t k = 0; k < lc.keyframes(); ++k) corrected.push_back(lc.corrected(k));
  int accepted = 0, rejected_off = 0;
  for (const auto& l : lc.loops()) {
    const Eigen::Isometry3d truth = w.truth[static_cast<std::size_t>(l.from)].inverse() * w.truth[static_cast<std::size_t>(l.to)];
    const Eigen::Isometry3d err = truth.inverse() * l.T_from_to;
    const bool off = err.translation().norm() > 0.3 || common::rotation_angle(err.linear()) > 2.0 * M_PI / 180.0;
    rejected_off += !l.accepted && off;
    if (!l.accepted) continue;  // the graph's check caught it
    EXPECT_LT(err.translation().norm(), 0.3) << l.from << " -> " << l.to << " (" << l.source << ") rms " << l.rms_m
                                             << " inliers " << l.inlier_fraction << " min eig " << l.min_relative_eigenvalue;
    EXPECT_LT(common::rotation_angle(err.linear()), 2.0 * M_PI / 180.0) << l.from << " -> " << l.to;
    ++accepted;
  }
  const double before = mean_error(w.odometry, w.truth), after = mean_error(corrected, w.truth);
  const double end_before = (w.odometry.back().translation() - w.truth.back().translation()).norm();
  const double end_after = (corrected.back().translation() - w.truth.back().translation()).norm();
  std::printf("%zu verified loops (%d accepted, %d rejected by the graph and off the truth) of %d candidates; "
              "mean error %.3f -> %.3f m, end %.3f -> %.3f m\n",
              lc.loops().size(), accepted, rejected_off, lc.candidates_tried(), before, after, end_before, end_after);
  EXPECT_GE(accepted, 10);
  EXPECT_LT(after, 0.5 * before);
  EXPECT_LT(end_after, 0.2);
  // correct() carries a keyframe's correction to the poses after it.
  EXPECT_TRUE(lc.correct(w.stamps.back(), w.odometry.back()).isApprox(corrected.back(), 1e-9));
}

// A loop that agrees with the graph (chi2 at the current poses within solve_min_chi2) waits
// for the next solve: the second lap's loops mostly agree once the first closed it, so far
// fewer solves give the same corrected walk to within the loops' own noise.
TEST(LoopClosure, LoopsThatAgreeWithTheGraphDoNotSolveItAgain) {
  const auto blocks = town();
  const Walk w = walk(2);
  LoopClosureParams every = enabled();
  every.solve_min_chi2 = 0.0;
  const LoopClosure lazy = run(w, blocks), eager = run(w, blocks, every);
  ASSERT_EQ(lazy.loops().size(), eager.loops().size());
  std::vector<Eigen::Isometry3d> a, b;
  for (std::size_t k = 0; k < lazy.keyframes(); ++k) a.push_back(lazy.corrected(k)), b.push_back(eager.corrected(k));
  std::printf("solves %d (every loop: %d); mean error %.4f m (every loop: %.4f m), apart by %.4f m on average\n",
              lazy.solves(), eager.solves(), mean_error(a, w.truth), mean_error(b, w.truth), mean_error(a, b));
  EXPECT_EQ(eager.solves(), static_cast<int>(eager.loops().size()));
  EXPECT_LT(lazy.solves(), eager.solves() / 2);
  EXPECT_LT(mean_error(a, b), 0.02);
  EXPECT_LT(mean_error(a, w.truth), mean_error(b, w.truth) + 0.02);
}

TEST(LoopClosure, OneLapWithoutARevisitClosesNothing) {
  const Walk w = walk(1);
  Walk short_walk;
  for (std::size_t k = 0; k < 100; ++k) {  // stops before the start comes back into view
    short_walk.truth.push_back(w.truth[k]);
    short_walk.odometry.push_back(w.odometry[k]);
    short_walk.stamps.push_back(w.stamps[k]);
  }
  const LoopClosure lc = run(short_walk, town());
  EXPECT_TRUE(lc.loops().empty());
  for (std::size_t k = 0; k < lc.keyframes(); ++k) EXPECT_TRUE(lc.corrected(k).isApprox(short_walk.odometry[k], 1e-9)) << k;
}

TEST(LoopClosure, DisabledKeepsTheOdometry) {
  LoopClosureParams off;  // the default while it runs on the estimator's thread
  EXPECT_FALSE(off.enabled);
  const Walk w = walk(2);
  const LoopClosure lc = run(w, town(), off);
  EXPECT_TRUE(lc.loops().empty());
  EXPECT_EQ(lc.candidates_tried(), 0);
  EXPECT_TRUE(lc.corrected(lc.keyframes() - 1).isApprox(w.odometry.back(), 1e-9));
}

// On its own thread the loop closure gives exactly what it gives in line (the same loops, the
// same corrected poses to the bit), whatever the timing; an error in the thread reaches the
// reader.
TEST(LoopClosureWorker, GivesTheSameAnswerAsInLineAndPassesErrorsOn) {
  const auto blocks = town();
  const Walk two = walk(2);
  Walk w;
  for (std::size_t k = 0; k < 150; ++k) {  // past the start once: a few loops
    w.truth.push_back(two.truth[k]);
    w.odometry.push_back(two.odometry[k]);
    w.stamps.push_back(two.stamps[k]);
  }
  LoopClosure in_line = run(w, blocks);
  in_line.solve_pending();  // as drained() does at the end
  LoopClosureWorker worker(std::make_unique<LoopClosure>(enabled(), registration::ScanMatchParams{}, map::MapParams{}, 0.2));
  std::mt19937 rng(1);  // the same observations as run()
  for (std::size_t k = 0; k < w.truth.size(); ++k) worker.submit(w.stamps[k], w.odometry[k], {}, observe(blocks, w.truth[k], rng));
  const LoopClosure& threaded = worker.drained();
  ASSERT_GT(in_line.loops().size(), 0u);
  ASSERT_EQ(threaded.loops().size(), in_line.loops().size());
  for (std::size_t i = 0; i < in_line.loops().size(); ++i) {
    EXPECT_EQ(threaded.loops()[i].from, in_line.loops()[i].from);
    EXPECT_EQ(threaded.loops()[i].to, in_line.loops()[i].to);
    EXPECT_TRUE(threaded.loops()[i].T_from_to.matrix() == in_line.loops()[i].T_from_to.matrix());
  }
  for (std::size_t k = 0; k < in_line.keyframes(); ++k)
    EXPECT_TRUE(threaded.corrected(k).matrix() == in_line.corrected(k).matrix()) << k;
  EXPECT_GT(worker.cpu_ms(), 0.0);

  LoopClosureWorker failing(std::make_unique<LoopClosure>(enabled(), registration::ScanMatchParams{}, map::MapParams{}, 0.2));
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::nan("");
  failing.submit(0, nan, {}, {});
  EXPECT_THROW(failing.drained(), std::invalid_argument);
}

}  // namespace
}  // namespace emvlio::odometry
