// Slow clients (issue #15, finding 2) against the real `emvlio serve` binary: 64 connections
// that send a request head one line a second hold their connections, and /livez still answers
// at once (with the old fixed pool of 24 threads it timed out for as long as they stayed).
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <atomic>

#include "tests/server/server_process.hpp"

namespace emvlio::server {
namespace {

using testing::ServerProcess;
using testing::test_dir;

const std::string kBin = EMVLIO_BIN;

int connect_to(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

int port_of(const std::string& url) { return std::stoi(url.substr(url.rfind(':') + 1)); }

TEST(SlowClients, SixtyFourSlowlorisConnectionsDoNotStarveLivez) {
  const std::string dir = test_dir("slow_clients");
  ServerProcess server(kBin, dir, dir, {});
  const int port = port_of(server.url());
  std::vector<int> slow;
  for (int i = 0; i < 64; ++i) {
    const int fd = connect_to(port);
    ASSERT_GE(fd, 0);
    const std::string head = "GET /livez HTTP/1.1\r\nHost: 127.0.0.1\r\n";
    ASSERT_EQ(send(fd, head.data(), head.size(), MSG_NOSIGNAL), static_cast<ssize_t>(head.size()));
    slow.push_back(fd);
  }
  httplib::Client cli(server.url());
  cli.set_connection_timeout(2, 0);
  cli.set_read_timeout(2, 0);
  int answered = 0;
  for (int round = 0; round < 6; ++round) {
    for (int fd : slow) send(fd, "X-Slow: 1\r\n", 11, MSG_NOSIGNAL);  // still sending, never done
    const auto r = cli.Get("/livez");
    if (r && r->status == 200) ++answered;
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  }
  EXPECT_EQ(answered, 6) << "/livez must answer while slow clients hold 64 connections";
  for (int fd : slow) close(fd);
}

// Finding 7: the listen backlog was httplib's 5 (a burst of 200 clients waited on SYN
// retransmits); `ss` shows a listening socket's backlog as its Send-Q.
TEST(SlowClients, TheListenBacklogIsTheConfiguredOne) {
  if (std::system("command -v ss > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ss (iproute2) here";
  const std::string dir = test_dir("listen_backlog");
  ServerProcess server(kBin, dir, dir, {"listen_backlog=300"});
  const std::string out = dir + "/ss.txt";
  ASSERT_EQ(std::system(("ss -Hltn 'sport = :" + std::to_string(port_of(server.url())) + "' > " + out).c_str()), 0);
  std::istringstream line(testing::slurp(out));
  std::string state;
  long recv_q = -1, send_q = -1;
  line >> state >> recv_q >> send_q;
  EXPECT_EQ(state, "LISTEN") << testing::slurp(out);
  std::ifstream somaxconn("/proc/sys/net/core/somaxconn");
  long cap = 4096;
  somaxconn >> cap;
  EXPECT_EQ(send_q, std::min(300L, cap)) << testing::slurp(out);
}

// A claimed Content-Length over max_body_bytes is refused from the head alone: 413 at once
// (it held the thread until the read timeout while httplib skipped the body that never came).
TEST(SlowClients, AnOverLimitContentLengthIs413WithoutWaitingForTheBody) {
  const std::string dir = test_dir("slow_clients_413");
  ServerProcess server(kBin, dir, dir + "/datasets", {});
  const int fd = connect_to(port_of(server.url()));
  ASSERT_GE(fd, 0);
  const std::string head = "POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                           "Content-Length: 1000000000\r\n\r\n{";
  ASSERT_EQ(send(fd, head.data(), head.size(), 0), static_cast<ssize_t>(head.size()));
  timeval limit{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  const auto start = std::chrono::steady_clock::now();
  char buf[512] = {};
  const ssize_t n = recv(fd, buf, sizeof buf - 1, 0);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  close(fd);
  ASSERT_GT(n, 0) << "no answer within 2 s";
  EXPECT_EQ(std::string(buf).substr(0, 12), "HTTP/1.1 413") << buf;
  EXPECT_LT(waited, 1.0);
}

// A chunked body over max_body_bytes is 413 too, at the chunk that passes the limit (it was
// read whole and answered 400); a small chunked body is still a job. Raw sockets, 2 s each.
std::string chunked_exchange(int port, const std::string& body) {
  const int fd = connect_to(port);
  if (fd < 0) return "";
  timeval limit{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
  std::string out = "POST /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                    "Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n";
  char size[32];
  for (std::size_t at = 0; at < body.size(); at += 16384) {
    const std::string piece = body.substr(at, 16384);
    std::snprintf(size, sizeof size, "%zx\r\n", piece.size());
    out += size + piece + "\r\n";
  }
  out += "0\r\n\r\n";
  for (std::size_t done = 0; done < out.size();) {
    const ssize_t n = send(fd, out.data() + done, out.size() - done, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may stop reading once it has answered
    done += static_cast<std::size_t>(n);
  }
  char buf[512] = {};
  const ssize_t n = recv(fd, buf, sizeof buf - 1, 0);
  close(fd);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
}

TEST(SlowClients, AnOverLimitChunkedBodyIs413AndASmallOneIsAccepted) {
  const std::string dir = test_dir("slow_clients_chunked");
  ServerProcess server(kBin, dir, dir + "/datasets", {});
  const int port = port_of(server.url());
  const std::string big = chunked_exchange(port, std::string(200000, ' '));
  EXPECT_EQ(big.substr(0, 12), "HTTP/1.1 413") << big;
  const std::string small = chunked_exchange(
      port, R"({"input": {"scenario": "ci_quad"}, "cameras": "none", "scenario_config": {"duration_s": 1}})");
  EXPECT_EQ(small.substr(0, 12), "HTTP/1.1 202") << small;
}

}  // namespace
}  // namespace emvlio::server
