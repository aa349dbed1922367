# emvlio_server: jobs, store, HTTP API, SSE, render worker, exports. httplib lives in the
# http_*.cpp files, nlohmann_json in job_json.cpp, trajectory_view.cpp and job_compare.cpp, SQLite in job_store.cpp.
emvlio_add_library(emvlio_server
  SOURCES
    job.cpp server_params.cpp job_json.cpp job_resolver.cpp job_store.cpp metrics.cpp
    snapshot_file.cpp job_exports.cpp job_manager.cpp job_execution.cpp render_worker.cpp
    http_server.cpp http_job_routes.cpp http_guards.cpp http_task_queue.cpp server_app.cpp snapshot_scene.cpp
    worker_protocol.cpp process_job_runner.cpp camera_frame.cpp trajectory_view.cpp camera_panel.cpp job_compare.cpp
    http_view_routes.cpp
  PUBLIC emvlio_io emvlio_runner emvlio_odometry emvlio_render emvlio_export Threads::Threads
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json SQLite::SQLite3)

# The shipped job runner: the estimator on scenarios (simulator), folders and bags.
emvlio_add_library(emvlio_server_estimator
  SOURCES estimator_job_runner.cpp job_worker.cpp worker_sandbox.cpp camera_capture.cpp
  PUBLIC emvlio_server emvlio_runner emvlio_sim)
