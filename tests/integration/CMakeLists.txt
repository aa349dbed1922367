# End-to-end LIO runs on simulator scenarios (no cameras).
emvlio_add_test(emvlio_lio_ci_tests
  SOURCES lio_ci_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS integration
  TIMEOUT 600)
emvlio_add_test(emvlio_lio_slow_tests
  SOURCES lio_slow_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS slow
  TIMEOUT 3600)
# The visual frontend in a run with all three cameras (renders: ~20 s).
emvlio_add_test(emvlio_visual_frontend_run_tests
  SOURCES visual_frontend_run_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS integration
  TIMEOUT 600)
# The multi-camera VIO coupled with the LIO (renders three cameras: ~1 min).
emvlio_add_test(emvlio_vio_run_tests
  SOURCES vio_run_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS integration
  TIMEOUT 900)
emvlio_add_test(emvlio_vio_slow_tests
  SOURCES vio_slow_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS slow
  TIMEOUT 3600)
# Scans without ring and time fields (issue #16): derived, through emvlio sim and run.
emvlio_add_test(emvlio_point_times_run_tests
  SOURCES point_times_run_test.cpp
  LIBS emvlio_io
  LABELS integration
  TIMEOUT 600)
target_compile_definitions(emvlio_point_times_run_tests PRIVATE EMVLIO_BIN="$<TARGET_FILE:emvlio>")
add_dependencies(emvlio_point_times_run_tests emvlio)
# The VIO alone on the real EuRoC micro sequence in the ASL layout (skips without ../shared).
emvlio_add_test(emvlio_asl_run_tests
  SOURCES asl_run_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS integration
  TIMEOUT 600)
# A LiDAR outage bridged by the VIO and handed back (issue #21): ci_quad here, quad_medium slow.
emvlio_add_test(emvlio_lidar_outage_tests
  SOURCES lidar_outage_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS integration
  TIMEOUT 600)
emvlio_add_test(emvlio_lidar_outage_slow_tests
  SOURCES lidar_outage_slow_test.cpp
  LIBS emvlio_runner emvlio_sim
  LABELS slow
  TIMEOUT 1800)
