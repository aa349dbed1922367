// Pieces of issue #15 without a socket: the worker's frames, the elastic connection threads,
// and queued jobs across a restart.
#include <atomic>
#include <filesystem>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "server/http_task_queue.hpp"
#include "server/job_json.hpp"
#include "server/job_manager.hpp"
#include "server/job_store.hpp"
#include "server/worker_protocol.hpp"
#include "tests/server/test_support.hpp"

namespace emvlio::server {
namespace {

odometry::OdometrySnapshot sample_snapshot() {
  odometry::OdometrySnapshot s;
  s.version = 7;
  s.stamp = 2'500'000'000;
  s.scans_processed = 25;
  s.health = odometry::Health::kDegraded;
  common::StampedPose pose;
  pose.stamp = s.stamp;
  pose.T_world_imu.translation() = Eigen::Vector3d(1.5, -2.25, 0.125);
  s.trajectory.push_back(pose);
  s.map_points.push_back(common::Point(1.f, 2.f, 3.f));
  s.stage_timings["total"] = {25, 11.5, 10.25, 19.0};
  s.cameras = {{"cam0", odometry::Health::kOk, 120, "ok", ""}, {"cam1", odometry::Health::kFailed, 0, "blind", "dark"}};
  s.vio = {"tracking", 1, 1, 2, 240, "features 4 < 10"};
  return s;
}

TEST(WorkerProtocol, SnapshotMessagesRoundTripWithEverythingTheServerShows) {
  const auto s = sample_snapshot();
  const std::string bytes = encode_frame(FrameKind::kSnapshot, encode_snapshot_message(s, 0.25, 2.5)) +
                            encode_frame(FrameKind::kStage, encode_stage_message("features", 0.003)) +
                            encode_frame(FrameKind::kError, "boom");
  FrameReader reader(1 << 20);
  for (char c : bytes) reader.feed(&c, 1);  // byte by byte: frames come out whole anyway
  auto f = reader.next();
  ASSERT_TRUE(f);
  ASSERT_EQ(f->kind, FrameKind::kSnapshot);
  const SnapshotMessage m = decode_snapshot_message(f->payload);
  EXPECT_EQ(m.fraction, 0.25);
  EXPECT_EQ(m.sensor_time_s, 2.5);
  EXPECT_EQ(m.snapshot.scans_processed, 25);
  EXPECT_EQ(m.snapshot.health, odometry::Health::kDegraded);
  EXPECT_EQ(m.snapshot.trajectory.back().T_world_imu.translation(), s.trajectory.back().T_world_imu.translation());
  EXPECT_EQ(m.snapshot.stage_timings.at("total").p95_ms, 19.0);
  ASSERT_EQ(m.snapshot.cameras.size(), 2u);
  EXPECT_EQ(m.snapshot.cameras[1].health, odometry::Health::kFailed);
  EXPECT_EQ(m.snapshot.cameras[1].reason, "dark");
  EXPECT_EQ(m.snapshot.vio.last_failure, "features 4 < 10");
  EXPECT_EQ(m.snapshot.vio.resets, 2);
  f = reader.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(decode_stage_message(f->payload), std::make_pair(std::string("features"), 0.003));
  f = reader.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->kind, FrameKind::kError);
  EXPECT_EQ(f->payload, "boom");
  EXPECT_FALSE(reader.next());
  EXPECT_EQ(reader.pending_bytes(), 0u);
}

TEST(WorkerProtocol, HostileFramesAreErrorsNotAllocations) {
  FrameReader reader(1000);
  const std::string huge = std::string("S") + std::string("\xff\xff\xff\x7f", 4);  // 2 GiB claimed
  EXPECT_THROW(reader.feed(huge.data(), huge.size()), std::runtime_error);
  FrameReader other(1000);
  EXPECT_THROW(other.feed("Q\0\0\0\0", 5), std::runtime_error);  // unknown kind
  EXPECT_THROW(decode_snapshot_message("short"), std::runtime_error);
  std::string bad_extras = encode_snapshot_message(sample_snapshot(), 0.5, 1.0);
  bad_extras[2 * sizeof(double) + 4] = '[';  // the extras JSON no longer parses as an object
  EXPECT_ANY_THROW(decode_snapshot_message(bad_extras));
  EXPECT_THROW(decode_stage_message(encode_stage_message("../etc", 0.1)), std::runtime_error);
  EXPECT_THROW(decode_stage_message(encode_stage_message("total", -1.0)), std::runtime_error);
}

void hold_until(const std::atomic<bool>& release) {
  while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

TEST(ElasticTaskQueue, SlowTasksDoNotDelayOthersUpToTheCap) {
  std::atomic<bool> release{false}, quick{false};
  ElasticTaskQueue queue(2, 8);
  for (int i = 0; i < 6; ++i) queue.enqueue([&] { hold_until(release); });  // six "slow clients"
  queue.enqueue([&] { quick = true; });
  for (int i = 0; i < 5000 && !quick; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(quick) << "a seventh task must get a thread of its own while six are held";
  // Seven at least; one more when a task arrived before a started thread was waiting.
  EXPECT_GE(queue.threads(), 7u);
  EXPECT_LE(queue.threads(), 8u);
  release = true;
  queue.shutdown();
}

TEST(ElasticTaskQueue, BeyondTheCapTasksWaitForAThread) {
  std::atomic<bool> release{false}, waited{false};
  ElasticTaskQueue queue(1, 3);
  for (int i = 0; i < 3; ++i) queue.enqueue([&] { hold_until(release); });
  queue.enqueue([&] { waited = true; });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(waited) << "every thread is held: the fourth task must wait";
  EXPECT_EQ(queue.threads(), 3u);
  release = true;
  for (int i = 0; i < 5000 && !waited; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(waited);
  queue.shutdown();
}

TEST(JobManagerRestart, QueuedJobsAreQueuedAgainAndRunInOrder) {
  const std::string dir = testing::test_dir("restart_queued");
  std::vector<std::string> ids;
  {
    JobStore store(dir + "/jobs.sqlite");
    for (int i = 0; i < 3; ++i) {
      JobInfo info;
      info.id = make_job_id(store.next_sequence());
      info.spec.input = "ci_fake";
      info.state = i == 0 ? JobState::kRunning : JobState::kQueued;
      store.put(info);
      std::filesystem::create_directories(dir + "/jobs/" + info.id);  // as submit() leaves it
      ids.push_back(info.id);
    }
  }
  JobStore store(dir + "/jobs.sqlite");
  testing::FakeRunner runner;
  Metrics metrics;
  JobManagerOptions options;
  options.data_dir = dir;
  JobManager jobs(options, store, runner, metrics);
  EXPECT_EQ(jobs.get(ids[0])->state, JobState::kInterrupted);
  EXPECT_EQ(jobs.get(ids[1])->state, JobState::kQueued);
  EXPECT_EQ(jobs.get(ids[2])->state, JobState::kQueued);
  jobs.start();
  for (int i = 0; i < 2000 && jobs.get(ids[2])->state != JobState::kCompleted; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(jobs.get(ids[1])->state, JobState::kCompleted);
  EXPECT_EQ(jobs.get(ids[2])->state, JobState::kCompleted);
  EXPECT_LE(jobs.get(ids[1])->started_unix_ms, jobs.get(ids[2])->started_unix_ms);  // oldest first
  jobs.shutdown();
}

}  // namespace
}  // namespace emvlio::server
