# emvlio serve: the job server (server/server_params.hpp names every key, unit and limit).
# Command-line flags (--host --port --data-dir --token) and --set key=value override these.
host: 127.0.0.1            # loopback; any other address requires a token
port: 8080
data_dir: ./emvlio-data    # jobs.sqlite + jobs/<id>/ artifacts
token: ""                  # bearer token for /api and /metrics; empty: none (loopback only)
dataset_roots:             # folders and bags must lie inside one of these (canonicalized)
  - ../shared/data
max_concurrent_jobs: 1      # each job runs in its own `emvlio worker` process
job_memory_limit_mb: 8192   # a worker's address-space limit; 0: none
job_timeout_s: 0.0          # a job's wall-time limit; 0: none
job_kill_grace_s: 1.0       # SIGTERM, then SIGKILL after this, on cancel or shutdown
max_queued_jobs: 8
max_sse_streams: 16
max_connection_threads: 256 # one thread per open connection, started on demand, at most this
sse_heartbeat_s: 10.0
max_body_bytes: 65536
read_timeout_s: 5.0
write_timeout_s: 5.0
render_cache_entries: 64
snapshot_period_s: 0.5
playback_rate: 0.0         # 1: sensor time paced to real time; 0: as fast as possible
