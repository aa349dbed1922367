#include "server/process_job_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include "estimator/io/atomic_file.hpp"
#include "server/job_json.hpp"
#include "server/unique_fd.hpp"
#include "server/worker_protocol.hpp"

namespace emvlio::server {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kProgressFd = 3;  // the worker's end of the progress pipe

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::vector<std::string> worker_command(const WorkerProcessOptions& o, const JobContext& ctx) {
  std::vector<std::string> args{o.executable,   "worker",
                                "--job-dir",    ctx.job_dir,
                                "--config-dir", o.config_dir,
                                "--progress-fd", std::to_string(kProgressFd),
                                "--playback-rate", number(ctx.playback_rate),
                                "--snapshot-period", number(ctx.snapshot_period_s)};
  for (const auto& root : ctx.dataset_roots) {
    args.push_back("--root");
    args.push_back(root);
  }
  return args;
}

// In the forked child: only async-signal-safe calls until exec (the server has threads).
[[noreturn]] void exec_worker(char* const* argv, int progress_fd, int log_fd, pid_t server,
                              const rlimit* memory_limit) {
  setpgid(0, 0);                      // Ctrl-C on the server's terminal is the server's to handle
  prctl(PR_SET_PDEATHSIG, SIGKILL);   // a server killed with -9 takes its workers along
  if (getppid() != server) _exit(127);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);  // the server blocks SIGTERM in all its threads
  const int devnull = open("/dev/null", O_RDONLY);
  if (devnull < 0 || dup2(devnull, 0) < 0 || dup2(log_fd, 1) < 0 || dup2(log_fd, 2) < 0) _exit(127);
  if (progress_fd == kProgressFd) {
    if (fcntl(kProgressFd, F_SETFD, 0) < 0) _exit(127);  // dup2 onto itself keeps O_CLOEXEC
  } else if (dup2(progress_fd, kProgressFd) < 0) {
    _exit(127);
  }
  close_range(kProgressFd + 1, ~0U, 0);  // no listening socket or database handle leaks in
  if (memory_limit != nullptr && setrlimit(RLIMIT_AS, memory_limit) != 0) _exit(127);
  execv(argv[0], argv);
  _exit(127);
}

// The worker as a child process; the destructor kills and reaps one still running, so no
// path out of run() leaves a process or a zombie behind.
class WorkerProcess {
 public:
  WorkerProcess(const std::vector<std::string>& args, int progress_fd, int log_fd,
                std::int64_t memory_limit_mb) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    rlimit limit{};
    limit.rlim_cur = limit.rlim_max = static_cast<rlim_t>(memory_limit_mb) << 20;
    const pid_t server = getpid();
    pid_ = fork();
    if (pid_ < 0) throw_errno("cannot start the job's worker process");
    if (pid_ == 0) exec_worker(argv.data(), progress_fd, log_fd, server, memory_limit_mb > 0 ? &limit : nullptr);
  }
  ~WorkerProcess() {
    if (reaped_) return;
    kill(pid_, SIGKILL);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  void send(int sig) {
    if (!reaped_) kill(pid_, sig);
  }
  // True once the worker has ended; its wait status is then in status().
  bool reap() {
    if (reaped_) return true;
    const pid_t r = waitpid(pid_, &status_, WNOHANG);
    if (r == pid_) reaped_ = true;
    return reaped_;
  }
  int status() const { return status_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The last line the worker wrote to worker.log, short and printable (it may quote a file).
std::string log_tail(const std::string& job_dir) {
  std::string text;
  try {
    text = io::read_file(job_dir + "/worker.log");
  } catch (const std::exception&) {
    return "";
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::string line = text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  if (line.size() > 300) line = line.substr(0, 300) + "...";
  for (char& c : line)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return line;
}

std::string signal_text(int sig) {
  const char* d = sigdescr_np(sig);
  return "signal " + std::to_string(sig) + (d != nullptr ? std::string(" (") + d + ")" : std::string());
}

// One job's worker from start to end: forwards its messages, asks it to stop on cancel, kills
// it at the wall-time limit or when its messages are corrupt, and says how it ended.
class WorkerSession {
 public:
  WorkerSession(const WorkerProcessOptions& o, const JobContext& ctx)
      : options_(o), ctx_(ctx), reader_(o.max_message_bytes) {}

  JobResult run(const JobSpec& spec) {
    JobInfo info;
    info.id = ctx_.job_id;
    info.spec = spec;
    io::write_file_atomically(ctx_.job_dir + "/job.json", job_record_to_json(info));
    int pipe_fds[2];
    if (pipe2(pipe_fds, O_CLOEXEC) != 0) throw_errno("cannot create the job's progress pipe");
    UniqueFd read_end(pipe_fds[0]), write_end(pipe_fds[1]);
    UniqueFd log(open((ctx_.job_dir + "/worker.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (log.get() < 0) throw_errno("cannot create " + ctx_.job_dir + "/worker.log");
    if (fcntl(read_end.get(), F_SETFL, O_NONBLOCK) != 0) throw_errno("cannot set up the progress pipe");
    WorkerProcess worker(worker_command(options_, ctx_), write_end.get(), log.get(), options_.memory_limit_mb);
    write_end.reset();  // EOF on the pipe then means the worker (and only it) is gone
    log.reset();
    started_ = Clock::now();
    watch(worker, read_end.get());
    return outcome(worker.status());
  }

 private:
  void watch(WorkerProcess& worker, int fd) {
    bool eof = false;
    while (!worker.reap() || !eof) {
      if (!eof) eof = read_available(fd, 100);
      else std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (corrupt_ && !kill_sent_) kill_now(worker);
      if (ctx_.canceled() && !term_sent_) {
        worker.send(SIGTERM);
        term_sent_ = true;
        term_at_ = Clock::now();
      }
      if (term_sent_ && !kill_sent_ && seconds_since(term_at_) > options_.kill_grace_s) kill_now(worker);
      if (options_.timeout_s > 0 && !kill_sent_ && seconds_since(started_) > options_.timeout_s) {
        timed_out_ = true;
        kill_now(worker);
      }
    }
  }

  void kill_now(WorkerProcess& worker) {
    worker.send(SIGKILL);
    kill_sent_ = true;
  }

  // Reads what the pipe holds (waiting up to timeout_ms); true at EOF.
  bool read_available(int fd, int timeout_ms) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return false;
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n == 0) return true;
      if (n < 0) return errno != EINTR && errno != EAGAIN;
      if (corrupt_) continue;  // drain, ignore: the worker is being killed
      try {
        reader_.feed(buf, static_cast<std::size_t>(n));
        while (auto frame = reader_.next()) handle(*frame);
      } catch (const std::exception& e) {
        corrupt_ = true;
        error_ = std::string("the worker's progress messages were corrupt: ") + e.what();
      }
    }
  }

  void handle(const Frame& frame) {
    switch (frame.kind) {
      case FrameKind::kSnapshot: {
        SnapshotMessage m = decode_snapshot_message(frame.payload);
        last_ = std::make_shared<const odometry::OdometrySnapshot>(std::move(m.snapshot));
        ctx_.publish(last_, m.fraction, m.sensor_time_s);
        break;
      }
      case FrameKind::kStage: {
        const auto [stage, seconds] = decode_stage_message(frame.payload);
        if (ctx_.observe_stage) ctx_.observe_stage(stage, seconds);
        break;
      }
      case FrameKind::kCamera: {
        auto camera = std::make_shared<const CameraFrame>(decode_camera_frame(frame.payload));
        if (ctx_.publish_camera) ctx_.publish_camera(std::move(camera));
        break;
      }
      case FrameKind::kError:
        error_ = frame.payload.substr(0, 4096);
        break;
    }
  }

  JobResult outcome(int status) {
    if (corrupt_) throw std::runtime_error(error_);
    if (timed_out_)
      throw std::runtime_error("timeout: the job ran longer than job_timeout_s = " + number(options_.timeout_s) + " s");
    if (term_sent_ && ctx_.canceled()) {
      if (WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 2)) throw JobCanceled();
    }
    if (WIFSIGNALED(status)) throw std::runtime_error("the worker died: " + signal_text(WTERMSIG(status)));
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 0) return {last_};
    if (code == 1 && !error_.empty()) throw std::runtime_error(error_);
    const std::string said = error_.empty() ? log_tail(ctx_.job_dir) : error_;
    const std::string why = said.empty() ? std::string() : ": " + said;
    if (code == 127) throw std::runtime_error("the worker could not be started (" + options_.executable + ")" + why);
    throw std::runtime_error("the worker exited with code " + std::to_string(code) + why);
  }

  const WorkerProcessOptions& options_;
  const JobContext& ctx_;
  FrameReader reader_;
  SnapshotPtr last_;
  std::string error_;
  Clock::time_point started_, term_at_;
  bool term_sent_ = false, kill_sent_ = false, timed_out_ = false, corrupt_ = false;
};

}  // namespace

ProcessJobRunner::ProcessJobRunner(WorkerProcessOptions options, std::unique_ptr<JobRunner> checker)
    : options_(std::move(options)), checker_(std::move(checker)) {}

WorkerProcessOptions worker_process_options(const ServerParams& params, std::string executable,
                                            std::string config_dir) {
  WorkerProcessOptions o;
  o.executable = std::move(executable);
  o.config_dir = std::move(config_dir);
  o.memory_limit_mb = params.job_memory_limit_mb;
  o.timeout_s = params.job_timeout_s;
  o.kill_grace_s = params.job_kill_grace_s;
  return o;
}

JobResult ProcessJobRunner::run(const JobSpec& spec, const JobContext& context) {
  return WorkerSession(options_, context).run(spec);
}

}  // namespace emvlio::server
