#pragma once
// `emvlio serve` as a real child process on 127.0.0.1:ephemeral, for the tests of issue #15
// that need the shipped binary (worker processes, slow clients).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/test_support.hpp"

extern char** environ;

namespace emvlio::server::testing {

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `emvlio serve` as a child process; the port is read from its log line.
class ServerProcess {
 public:
  ServerProcess(const std::string& bin, const std::string& dir, const std::string& data_root,
                const std::vector<std::string>& sets) {
    log_ = dir + "/serve.log";
    std::vector<std::string> args{bin, "serve", "--port", "0", "--quiet", "--data-dir", dir + "/data",
                                  "--set", "dataset_roots=[" + data_root + "]"};
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    EXPECT_EQ(posix_spawn(&pid_, bin.c_str(), &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    const std::regex listening("listening on (http://127\\.0\\.0\\.1:[0-9]+)/");
    for (int i = 0; i < 200 && url_.empty(); ++i) {
      std::smatch m;
      const std::string text = slurp(log_);
      if (std::regex_search(text, m, listening)) url_ = m[1];
      else std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_FALSE(url_.empty()) << slurp(log_);
  }
  ~ServerProcess() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    wait();
  }
  const std::string& url() const { return url_; }
  pid_t pid() const { return pid_; }
  // Waits for the server to exit; its wait status.
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
  std::string log_, url_;
};

}  // namespace emvlio::server::testing
