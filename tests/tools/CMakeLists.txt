# The CLI's contract, checked on the real binary.
add_test(NAME cli.help_lists_subcommands COMMAND emvlio --help)
set_tests_properties(cli.help_lists_subcommands PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "serve.*\n.*run.*\n.*sim.*\n.*eval.*\n.*render.*\n.*bench")
add_test(NAME cli.unknown_command_exits_2
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> -DARGS=frobnicate -DEXPECT_RC=2
          -DEXPECT_STDERR=unknown\ command -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.unknown_option_exits_2
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> "-DARGS=eval|--frob" -DEXPECT_RC=2
          -DEXPECT_STDERR=unknown\ option -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.bad_config_names_key_and_line
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio>
          "-DARGS=run|--scenario|x|--out|${PROJECT_BINARY_DIR}/test_output/cli_bad|--rig|${CMAKE_CURRENT_SOURCE_DIR}/bad_rig.yaml"
          -DEXPECT_RC=1 "-DEXPECT_STDERR=bad_rig.yaml:3: lidar.min_range_m"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.unknown_command_exits_2 cli.unknown_option_exits_2
  cli.bad_config_names_key_and_line PROPERTIES LABELS unit)
foreach(cmd serve run sim eval render bench register sweep pose-graph)
  add_test(NAME cli.${cmd}_help COMMAND emvlio ${cmd} --help)
  set_tests_properties(cli.${cmd}_help PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "usage: emvlio ${cmd}")
endforeach()

# OSMesa and libGL must never share a process (GL dispatch breaks): the shipped binary is
# checked for the GLVND front libraries.
add_test(NAME cli.binary_does_not_link_libgl
  COMMAND sh -c "! ldd $<TARGET_FILE:emvlio> | grep -E 'libGL\\.so|libOpenGL\\.so'")
add_test(NAME layering.include_rule COMMAND ${PROJECT_SOURCE_DIR}/tools/check_layering.sh)
set_tests_properties(cli.binary_does_not_link_libgl layering.include_rule PROPERTIES LABELS unit)

# A scenario whose faults name cameras by role runs on a rig given by name whose camera ids
# differ (ncd_multi: cam0 / cam3 / cam4 with roles front / right / left).
add_test(NAME cli.scenario_faults_by_role_on_a_named_rig
  COMMAND emvlio run --scenario ci_faults --scenario-set duration_s=3 --rig ncd_multi
          --cameras left,front --out ${PROJECT_BINARY_DIR}/test_output/cli_roles)
set_tests_properties(cli.scenario_faults_by_role_on_a_named_rig PROPERTIES LABELS render TIMEOUT 300
  PASS_REGULAR_EXPRESSION "results in")

# emvlio register on the real scan pair, unrelated scans and a missing file (register_check.cmake).
add_test(NAME cli.register_real_scans
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> -DREAL=${PROJECT_SOURCE_DIR}/../shared/data/real
          -DOUT=${PROJECT_BINARY_DIR}/test_output -P ${CMAKE_CURRENT_SOURCE_DIR}/register_check.cmake)
set_tests_properties(cli.register_real_scans PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 120)

# emvlio bench lvio (the paper's Table II) on a few seconds of ci_quad (bench_lvio_check.cmake).
add_test(NAME cli.bench_lvio_table
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> -DOUT=${PROJECT_BINARY_DIR}/test_output
          -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_lvio_check.cmake)
set_tests_properties(cli.bench_lvio_table PROPERTIES LABELS integration TIMEOUT 600)

# emvlio tracks on the real EuRoC sample (tracks_check.cmake).
add_test(NAME cli.tracks_real_frames
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> -DREAL=${PROJECT_SOURCE_DIR}/../shared/data/real
          -DOUT=${PROJECT_BINARY_DIR}/test_output -P ${CMAKE_CURRENT_SOURCE_DIR}/tracks_check.cmake)
set_tests_properties(cli.tracks_real_frames PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 120)

# emvlio rig import-ouster and import-asl (rig_import_check.cmake).
add_test(NAME cli.rig_import_ouster_and_asl
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:emvlio> -DREAL=${PROJECT_SOURCE_DIR}/../shared/data/real
          -DOUT=${PROJECT_BINARY_DIR}/test_output -P ${CMAKE_CURRENT_SOURCE_DIR}/rig_import_check.cmake)
set_tests_properties(cli.rig_import_ouster_and_asl PROPERTIES LABELS unit TIMEOUT 120)

# emvlio sweep (local -j 2 and as a Slurm array run by hand) and run --manifest (issue #18).
add_test(NAME cli.sweep_local_and_slurm_array
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_check.sh $<TARGET_FILE:emvlio> ${PROJECT_BINARY_DIR}/test_output/sweep)
set_tests_properties(cli.sweep_local_and_slurm_array PROPERTIES LABELS integration TIMEOUT 600)
# The same sweep as a job array on a single-node Slurm started by the test (label cluster;
# also slow, so scripts/test runs it only with --slow; skipped where Slurm cannot start).
add_test(NAME cluster.sweep_as_a_slurm_array
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_check.sh $<TARGET_FILE:emvlio> ${PROJECT_BINARY_DIR}/test_output/slurm)
set_tests_properties(cluster.sweep_as_a_slurm_array PROPERTIES LABELS "cluster;slow" TIMEOUT 900 SKIP_RETURN_CODE 77)

# emvlio pose-graph on a drifted g2o square with a true and a false loop (issue #17).
add_test(NAME cli.pose_graph_rejects_a_false_loop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pose_graph_check.sh $<TARGET_FILE:emvlio> ${PROJECT_BINARY_DIR}/test_output/pose_graph)
set_tests_properties(cli.pose_graph_rejects_a_false_loop PROPERTIES LABELS unit TIMEOUT 120)

# Loop closure in a run (issue #17): ci_campus's loop round a block with
# lio.loop_closure.enabled; every accepted loop within 0.3 m / 2 deg of the ground truth,
# trajectory_optimized.tum, loops.json, pose_graph.g2o, map_optimized.pcd and
# evaluation_optimized.json written, and the written graph solved again by emvlio pose-graph.
set(_lc ${PROJECT_BINARY_DIR}/test_output/loop_closure)
add_test(NAME cli.run_with_loop_closure
  COMMAND sh -c "rm -rf '${_lc}' && $<TARGET_FILE:emvlio> run --scenario ci_campus --cameras none --set lio.loop_closure.enabled=true --out '${_lc}' > /dev/null && python3 '${CMAKE_CURRENT_SOURCE_DIR}/loop_closure_check.py' '${_lc}' && $<TARGET_FILE:emvlio> pose-graph '${_lc}/pose_graph.g2o' --out '${_lc}/resolved.g2o' --json '${_lc}/resolved.json' && grep -q VERTEX_SE3 '${_lc}/resolved.g2o'")
set_tests_properties(cli.run_with_loop_closure PROPERTIES LABELS integration TIMEOUT 600)

# campus_loop (1 km, issue #17's loop-closure scenario), LIO only with loop closure, on the
# default rig and the VLP-16 layout: zero false loops (every accepted loop within 0.3 m / 2 deg
# of the simulator's relative pose) on both. Default rig: the issue's end error <= 0.2 m, and
# ATE <= 0.7 x the LIO's as a regression guard (measured 0.63; the issue asks 0.5, not met:
# estimator/odometry/README.md "Loop closure"). VLP-16: the graph must not make ATE worse.
foreach(_rig sim_default sim_vlp16)
  set(_out ${PROJECT_BINARY_DIR}/test_output/campus_loop_${_rig})
  if(_rig STREQUAL sim_default)
    set(_bounds --max-ate-ratio 0.7 --max-end-error 0.2)
  else()
    set(_bounds --max-ate-ratio 1.0)
  endif()
  string(REPLACE ";" " " _bounds "${_bounds}")
  add_test(NAME cli.campus_loop_closure_${_rig}
    COMMAND sh -c "rm -rf '${_out}' && $<TARGET_FILE:emvlio> run --scenario campus_loop --rig ${_rig} --cameras none --set lio.loop_closure.enabled=true --out '${_out}' > /dev/null && python3 '${CMAKE_CURRENT_SOURCE_DIR}/loop_closure_check.py' '${_out}' ${_bounds}")
  set_tests_properties(cli.campus_loop_closure_${_rig} PROPERTIES LABELS "integration;slow" TIMEOUT 1500)
endforeach()
