#pragma once
// Everything `emvlio serve` can be told, loaded from config/server.yaml (io::load_params_file)
// with --set overrides and the --host/--port/--data-dir/--token flags on top. Defaults are the
// member initializers below and nowhere else.
#include <string>
#include <vector>

#include "estimator/common/params.hpp"
#include "render/scene.hpp"

namespace emvlio::server {

struct ServerParams {
  std::string host = "127.0.0.1";  // loopback unless a token is set (see check_bind_rule)
  int port = 8080;                 // 0: an ephemeral port (tests)
  std::string data_dir = "./emvlio-data";  // SQLite db + one directory per job
  // Bearer token for the API; required when host is not a loopback address. Empty: no auth.
  std::string token;
  // Host header names served besides the bound address (and, for a loopback bind, localhost,
  // 127.0.0.1, [::1]): a guard against DNS rebinding. Empty with a non-loopback bind: any.
  std::vector<std::string> allowed_hosts;
  // Folders or bags given by POST /api/jobs must canonicalize to a path inside one of these.
  std::vector<std::string> dataset_roots{"../shared/data"};
  std::string config_dir;  // estimator.yaml, rigs/, scenarios/; empty: the built-in default
  std::string web_dir;     // the status page; empty: the built-in default

  int max_concurrent_jobs = 1;  // jobs running at once, each in its own worker process
  // A worker's address-space limit (RLIMIT_AS) [MiB]; 0: none. A job allocating beyond it
  // fails "out of memory" instead of pushing the machine (and the server) into the OOM killer.
  // A ci_quad job with cameras maps ~1.3 GiB of address space for ~260 MB resident.
  int job_memory_limit_mb = 8192;
  double job_timeout_s = 0.0;     // a job's wall-time limit; 0: none
  double job_kill_grace_s = 1.0;  // from SIGTERM to SIGKILL when a job is canceled or stopped
  int max_queued_jobs = 8;      // waiting jobs beyond that; more gives 429
  int http_threads = 8;         // connection threads started with the server
  // Connection threads at most (one per open connection, started on demand): slow or idle
  // clients must outnumber this before other requests wait. SSE streams count too.
  int max_connection_threads = 256;
  int listen_backlog = 512;  // connections the kernel queues before accept (capped by somaxconn)
  int max_sse_streams = 16;     // open event streams; more gives 503
  double sse_heartbeat_s = 10.0;  // a comment line on an idle stream at this period
  int max_events_per_job = 2000;  // event history kept for Last-Event-ID resume

  int max_body_bytes = 65536;      // POST bodies above this give 413
  double read_timeout_s = 5.0;     // headers and body must arrive within this
  double write_timeout_s = 5.0;
  double keep_alive_timeout_s = 5.0;

  int max_image_side_px = 2048;    // snapshot.png width/height limit
  int default_image_width = 960;
  int default_image_height = 540;
  int render_cache_entries = 64;   // (version, view, size) PNGs kept in memory
  // A running job's snapshot.png may be this old [s]: renders per (job, view, size) are
  // bounded to one per this period however many viewers poll (0: always the newest).
  double live_snapshot_max_age_s = 1.0;
  // Minimum wall time between snapshots a running job publishes (the runner may skip others).
  double snapshot_period_s = 0.5;
  // Sensor-time playback speed of a job (1 = real time; 0 = as fast as possible).
  double playback_rate = 0.0;
  render::RenderParams render;  // snapshot and mesh-export look (colormap, point budget, ...)

  template <class V>
  void visit(V& v) {
    v.field("host", host);
    v.field("port", port, common::Limits<int>{0, 65535});
    v.field("data_dir", data_dir);
    v.field("token", token);
    v.field("allowed_hosts", allowed_hosts);
    v.field("dataset_roots", dataset_roots);
    v.field("config_dir", config_dir);
    v.field("web_dir", web_dir);
    v.field("max_concurrent_jobs", max_concurrent_jobs, common::Limits<int>{1, 64});
    v.field("job_memory_limit_mb", job_memory_limit_mb, common::Limits<int>{0, 1 << 22});
    v.field("job_timeout_s", job_timeout_s, common::Limits<double>{0.0, 30.0 * 24 * 3600});
    v.field("job_kill_grace_s", job_kill_grace_s, common::Limits<double>{0.0, 60.0});
    v.field("max_queued_jobs", max_queued_jobs, common::Limits<int>{0, 10000});
    v.field("http_threads", http_threads, common::Limits<int>{2, 256});
    v.field("max_connection_threads", max_connection_threads, common::Limits<int>{4, 4096});
    v.field("listen_backlog", listen_backlog, common::Limits<int>{1, 65535});
    v.field("max_sse_streams", max_sse_streams, common::Limits<int>{1, 1024});
    v.field("sse_heartbeat_s", sse_heartbeat_s, common::Limits<double>{0.05, 3600.0});
    v.field("max_events_per_job", max_events_per_job, common::Limits<int>{10, 1000000});
    v.field("max_body_bytes", max_body_bytes, common::Limits<int>{256, 64 << 20});
    v.field("read_timeout_s", read_timeout_s, common::Limits<double>{0.1, 600.0});
    v.field("write_timeout_s", write_timeout_s, common::Limits<double>{0.1, 600.0});
    v.field("keep_alive_timeout_s", keep_alive_timeout_s, common::Limits<double>{0.0, 600.0});
    v.field("max_image_side_px", max_image_side_px, common::Limits<int>{16, 8192});
    v.field("default_image_width", default_image_width, common::Limits<int>{16, 8192});
    v.field("default_image_height", default_image_height, common::Limits<int>{16, 8192});
    v.field("render_cache_entries", render_cache_entries, common::Limits<int>{1, 10000});
    v.field("live_snapshot_max_age_s", live_snapshot_max_age_s, common::Limits<double>{0.0, 3600.0});
    v.field("snapshot_period_s", snapshot_period_s, common::Limits<double>{0.0, 3600.0});
    v.field("playback_rate", playback_rate, common::Limits<double>{0.0, 1000.0});
    v.section("render", render);
    v.require(max_connection_threads >= http_threads + max_sse_streams, "max_connection_threads",
              "must be at least http_threads + max_sse_streams");
    v.require(default_image_width <= max_image_side_px && default_image_height <= max_image_side_px,
              "default_image_width", "default image size must not exceed max_image_side_px");
  }
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool is_loopback_host(const std::string& host);

// Throws std::invalid_argument when the server would listen beyond loopback without a token.
void check_bind_rule(const ServerParams& params);

}  // namespace emvlio::server
