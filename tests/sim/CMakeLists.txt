emvlio_add_test(emvlio_sim_tests
  SOURCES trajectory_test.cpp imu_test.cpp lidar_test.cpp source_test.cpp linkage_test.cpp
    campus_test.cpp
  LIBS emvlio_sim)
# Rendering through OSMesa: the camera model and the fault windows on real frames.
emvlio_add_test(emvlio_sim_camera_tests
  SOURCES camera_test.cpp sim_io_test.cpp
  LIBS emvlio_sim
  LABELS render)
# Same scenario and seed => byte-identical files from the real binary (folder with a camera,
# bag without).
add_test(NAME sim.cli_same_seed_same_bytes_folder
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> -DOUT=${PROJECT_BINARY_DIR}/test_output/sim_cli_folder
          -DSCENARIO=ci_quad -DFORMAT=folder -DCAMERAS=front
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_determinism.cmake)
add_test(NAME sim.cli_same_seed_same_bytes_bag
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> -DOUT=${PROJECT_BINARY_DIR}/test_output/sim_cli_bag
          -DSCENARIO=ci_faults -DFORMAT=bag -DCAMERAS=none
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_determinism.cmake)
set_tests_properties(sim.cli_same_seed_same_bytes_folder PROPERTIES LABELS render TIMEOUT 300)
set_tests_properties(sim.cli_same_seed_same_bytes_bag PROPERTIES LABELS unit TIMEOUT 300)
# emvlio_sim uses the estimator's plain types and io, not its estimation: no Ceres or PCL.
add_test(NAME sim.link_has_no_ceres_or_pcl
  COMMAND ${CMAKE_COMMAND} -DTARGET=emvlio_sim
          -DLINK_TXT=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/emvlio_sim_tests.dir/link.txt
          -P ${PROJECT_SOURCE_DIR}/tests/tools/no_heavy_link.cmake)
set_tests_properties(sim.link_has_no_ceres_or_pcl PROPERTIES LABELS unit)
