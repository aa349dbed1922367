# emvlio rig import-ouster (a 4-beam legacy metadata file onto the ouster_os1_64 preset: its
# table lowest first, columns and rate from lidar_mode, the preset's other keys kept; a table
# whose pixels_per_column disagrees exits 1 naming the key) and import-asl (the real EuRoC
# sample, where present: two cameras, no LiDAR).
file(WRITE ${OUT}/ouster_meta.json
  "{\"prod_line\": \"OS-1-64\", \"lidar_mode\": \"2048x10\", \"beam_altitude_angles\": [10.5, 3.25, -3.0, -11.0], \"beam_azimuth_angles\": [3.1, 0.9, -1.2, -3.4]}")
execute_process(COMMAND ${CMD} rig import-ouster ${OUT}/ouster_meta.json --rig ouster_os1_64 --out ${OUT}/ouster_rig.yaml
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import-ouster exited ${rc}: ${o}${e}")
endif()
file(READ ${OUT}/ouster_rig.yaml rig)
foreach(want "name: ouster_os1_64" "rings: 4" "columns: 2048" "vertical_angles_deg: \\[-11\\.0, -3\\.0, 3\\.25, 10\\.5\\]"
        "max_range_m: 120")
  if(NOT rig MATCHES "${want}")
    message(FATAL_ERROR "import-ouster: '${want}' not in the rig:\n${rig}")
  endif()
endforeach()
file(WRITE ${OUT}/ouster_bad.json
  "{\"lidar_data_format\": {\"pixels_per_column\": 128}, \"beam_intrinsics\": {\"beam_altitude_angles\": [1.0, 2.0]}}")
execute_process(COMMAND ${CMD} rig import-ouster ${OUT}/ouster_bad.json --out ${OUT}/ouster_bad.yaml
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 1 OR NOT "${o}${e}" MATCHES "lidar_data_format.pixels_per_column: 128")
  message(FATAL_ERROR "bad metadata: exit ${rc}: ${o}${e}")
endif()
if(EXISTS ${OUT}/ouster_bad.yaml)
  message(FATAL_ERROR "a rig was written from a bad metadata file")
endif()

set(euroc "${REAL}/euroc_v1_01_micro")
if(EXISTS "${euroc}/mav0/imu0/data.csv")
  execute_process(COMMAND ${CMD} rig import-asl ${euroc}/mav0 --out ${OUT}/asl_rig.yaml
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  file(READ ${OUT}/asl_rig.yaml rig)
  if(NOT rc EQUAL 0 OR NOT rig MATCHES "present: false" OR NOT rig MATCHES "id: cam1")
    message(FATAL_ERROR "import-asl exited ${rc}: ${o}${e}\n${rig}")
  endif()
else()
  message("no real data at ${euroc}: import-asl not checked")
endif()
