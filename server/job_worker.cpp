#include "server/job_worker.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <new>
#include <system_error>

#include "estimator/io/atomic_file.hpp"
#include "server/estimator_job_runner.hpp"
#include "server/job_json.hpp"
#include "server/worker_protocol.hpp"
#include "server/worker_sandbox.hpp"

namespace emvlio::server {

namespace {

// Writes whole frames; a pipe the server closed (EPIPE) stops the job: nobody is listening.
class ProgressPipe {
 public:
  ProgressPipe(int fd, std::atomic<bool>& stop) : fd_(fd), stop_(stop) {}

  void send(FrameKind kind, const std::string& payload) {
    if (broken_) return;
    const std::string frame = encode_frame(kind, payload);
    std::size_t done = 0;
    while (done < frame.size()) {
      const ssize_t n = write(fd_, frame.data() + done, frame.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        broken_ = true;
        stop_ = true;
        return;
      }
      done += static_cast<std::size_t>(n);
    }
  }

 private:
  int fd_;
  std::atomic<bool>& stop_;
  bool broken_ = false;
};

// The worker's RLIMIT_AS in MiB; 0 when it has none.
std::uint64_t memory_limit_mb() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return 0;
  return limit.rlim_cur >> 20;
}

std::string out_of_memory_message() {
  const std::uint64_t limit = memory_limit_mb();
  return limit == 0 ? std::string("out of memory")
                    : "out of memory (the job's memory limit, job_memory_limit_mb, is " + std::to_string(limit) + " MB)";
}

// What a job may read: its inputs, the config, the system's libraries and the kernel's
// self-description (thread and CPU counts); what it may write: its own directory.
SandboxResult confine(const JobWorkerArgs& args) {
  std::vector<std::string> read_only = args.dataset_roots;
  read_only.insert(read_only.end(), {args.config_dir, "/usr", "/lib", "/lib64", "/proc", "/sys", "/dev/urandom"});
  return confine_worker(read_only, {args.job_dir, "/dev/null"});
}

}  // namespace

int run_job_worker(const JobWorkerArgs& args, std::atomic<bool>& stop) {
  ProgressPipe pipe(args.progress_fd, stop);
  if (args.sandbox) {
    const SandboxResult sandbox = confine(args);
    std::fprintf(stderr, "emvlio worker: %s%s\n", sandbox.confined ? "confined: " : "not confined: ",
                 sandbox.note.c_str());
  }
  try {
    const JobInfo info = job_record_from_json(io::read_file(args.job_dir + "/job.json"));
    JobContext ctx;
    ctx.job_id = info.id;
    ctx.job_dir = args.job_dir;
    ctx.cancel = &stop;
    ctx.snapshot_period_s = args.snapshot_period_s;
    ctx.playback_rate = args.playback_rate;
    ctx.dataset_roots = args.dataset_roots;
    ctx.publish = [&pipe](SnapshotPtr s, double fraction, double sensor_s) {
      if (s) pipe.send(FrameKind::kSnapshot, encode_snapshot_message(*s, fraction, sensor_s));
    };
    ctx.observe_stage = [&pipe](const std::string& stage, double seconds) {
      pipe.send(FrameKind::kStage, encode_stage_message(stage, seconds));
    };
    ctx.publish_camera = [&pipe](CameraFramePtr frame) {
      if (frame) pipe.send(FrameKind::kCamera, encode_camera_frame(*frame));
    };
    EstimatorJobRunner runner(args.config_dir);
    runner.run(info.spec, ctx);
    return kWorkerCompleted;
  } catch (const JobCanceled&) {
    return kWorkerCanceled;
  } catch (const std::bad_alloc&) {
    pipe.send(FrameKind::kError, out_of_memory_message());
  } catch (const std::system_error& e) {
    // Under RLIMIT_AS a thread's stack is the first mapping to fail: EAGAIN from std::thread.
    const bool memory = memory_limit_mb() > 0 && (e.code() == std::errc::resource_unavailable_try_again ||
                                                  e.code() == std::errc::not_enough_memory);
    pipe.send(FrameKind::kError, memory ? out_of_memory_message() + ": " + e.what() : std::string(e.what()));
  } catch (const std::exception& e) {
    pipe.send(FrameKind::kError, e.what());
  } catch (...) {
    pipe.send(FrameKind::kError, "unknown error");
  }
  return kWorkerFailed;
}

}  // namespace emvlio::server
