# Server tests: pieces without HTTP, then real HTTP on 127.0.0.1 with an ephemeral port.
emvlio_add_test(server_unit_test SOURCES server_unit_test.cpp worker_protocol_test.cpp job_views_unit_test.cpp
  LIBS emvlio_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json LABELS unit server)
emvlio_add_test(server_http_test SOURCES http_api_test.cpp bad_input_test.cpp job_views_http_test.cpp
  LIBS emvlio_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json LABELS server TIMEOUT 120)
emvlio_add_test(server_estimator_job_test SOURCES estimator_job_test.cpp
  LIBS emvlio_server_estimator PkgConfig::HTTPLIB LABELS server integration TIMEOUT 900)

# The CLI's bind rule on the real binary: a public address without a token is refused.
add_test(NAME cli.serve_refuses_public_bind_without_token
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> "-DARGS=serve|--host|0.0.0.0|--port|0"
          -DEXPECT_RC=1 "-DEXPECT_STDERR=without a token"
          -P ${PROJECT_SOURCE_DIR}/tests/tools/expect_exit.cmake)
add_test(NAME cli.serve_rejects_bad_config_key
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> "-DARGS=serve|--set|max_concurrent_jobs=0"
          -DEXPECT_RC=1 "-DEXPECT_STDERR=max_concurrent_jobs"
          -P ${PROJECT_SOURCE_DIR}/tests/tools/expect_exit.cmake)
# A token file that is missing or empty is an error, never "no authentication".
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/empty_token "\n")
add_test(NAME cli.serve_token_file_missing
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> "-DARGS=serve|--host|0.0.0.0|--token-file|/nonexistent/token"
          -DEXPECT_RC=2 "-DEXPECT_STDERR=--token-file: /nonexistent/token: cannot open the file"
          -P ${PROJECT_SOURCE_DIR}/tests/tools/expect_exit.cmake)
add_test(NAME cli.serve_token_file_empty
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio>
          "-DARGS=serve|--host|0.0.0.0|--token-file|${CMAKE_CURRENT_BINARY_DIR}/empty_token"
          -DEXPECT_RC=2 "-DEXPECT_STDERR=holds no token" -P ${PROJECT_SOURCE_DIR}/tests/tools/expect_exit.cmake)
set_tests_properties(cli.serve_refuses_public_bind_without_token cli.serve_rejects_bad_config_key
  cli.serve_token_file_missing cli.serve_token_file_empty PROPERTIES LABELS "unit;server")

# `emvlio run` (the real binary) and a server job on the same bag and folder: same results.
emvlio_add_test(server_cli_parity_test SOURCES cli_server_parity_test.cpp
  LIBS emvlio_server_estimator PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  LABELS server integration TIMEOUT 900)
target_compile_definitions(server_cli_parity_test PRIVATE EMVLIO_BIN="$<TARGET_FILE:emvlio>")
add_dependencies(server_cli_parity_test emvlio)

# The fuzz findings' bags as server jobs: failed jobs with a message, a server that stays up.
emvlio_add_test(server_fuzz_regression_job_test SOURCES fuzz_regression_job_test.cpp
  LIBS emvlio_server_estimator PkgConfig::HTTPLIB LABELS server TIMEOUT 600)

# Hostile dataset folders (issue #15): non-UTF-8 errors, symlinks out of the roots, FIFOs.
emvlio_add_test(server_hostile_dataset_test SOURCES hostile_dataset_test.cpp
  LIBS emvlio_server_estimator PkgConfig::HTTPLIB nlohmann_json::nlohmann_json SQLite::SQLite3
  LABELS server TIMEOUT 600)
target_compile_definitions(server_hostile_dataset_test PRIVATE EMVLIO_BIN="$<TARGET_FILE:emvlio>")
add_dependencies(server_hostile_dataset_test emvlio)

# Jobs in worker processes (issue #15, deliver 1), against the real `emvlio serve` binary.
emvlio_add_test(server_worker_process_test SOURCES worker_process_test.cpp
  LIBS emvlio_server PkgConfig::HTTPLIB nlohmann_json::nlohmann_json LABELS server TIMEOUT 600)
target_compile_definitions(server_worker_process_test PRIVATE EMVLIO_BIN="$<TARGET_FILE:emvlio>")
add_dependencies(server_worker_process_test emvlio)

# Slow clients (issue #15, finding 2), against the real `emvlio serve` binary.
emvlio_add_test(server_slow_clients_test SOURCES slow_clients_test.cpp
  LIBS emvlio_server PkgConfig::HTTPLIB LABELS server TIMEOUT 120)
target_compile_definitions(server_slow_clients_test PRIVATE EMVLIO_BIN="$<TARGET_FILE:emvlio>")
add_dependencies(server_slow_clients_test emvlio)

# The worker's Landlock sandbox (issue #15, deliver 4), in a forked child process.
emvlio_add_test(server_worker_sandbox_test SOURCES worker_sandbox_test.cpp
  LIBS emvlio_server_estimator LABELS unit server)
