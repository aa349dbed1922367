# render tests. Pure maths: label unit. GL (OSMesa llvmpipe): label render.
add_library(emvlio_render_test_util STATIC test_util.cpp)
target_link_libraries(emvlio_render_test_util PUBLIC emvlio_render PRIVATE emvlio_warnings)
target_compile_definitions(emvlio_render_test_util PRIVATE
  EMVLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EMVLIO_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test_output")

emvlio_add_test(emvlio_render_unit_tests
  SOURCES colormap_test.cpp view_camera_test.cpp png_test.cpp lens_test.cpp point_splat_test.cpp feature_overlay_test.cpp
    jpeg_test.cpp
  LIBS emvlio_render
  LABELS unit)

emvlio_add_test(emvlio_render_params_tests
  SOURCES params_test.cpp
  LIBS emvlio_render emvlio_io
  LABELS unit)

emvlio_add_test(emvlio_render_gl_tests
  SOURCES snapshot_test.cpp mesh_renderer_test.cpp
  LIBS emvlio_render emvlio_render_test_util
  LABELS render)

add_executable(render_test_helper render_test_helper.cpp)
target_link_libraries(render_test_helper PRIVATE emvlio_render emvlio_render_test_util emvlio_warnings)
set_target_properties(render_test_helper PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

emvlio_add_test(emvlio_render_process_tests
  SOURCES process_determinism_test.cpp
  LIBS emvlio_render emvlio_render_test_util
  LABELS render)
target_compile_definitions(emvlio_render_process_tests PRIVATE
  RENDER_TEST_HELPER="$<TARGET_FILE:render_test_helper>")
add_dependencies(emvlio_render_process_tests render_test_helper)

# OpenCV (-> libGLX, libGLdispatch) and OSMesa in one executable, as in the server.
emvlio_add_test(emvlio_render_opencv_tests
  SOURCES opencv_link_test.cpp
  LIBS emvlio_render emvlio_render_test_util opencv_core
  LABELS render)

# Export: the test re-imports the files with assimp (the library only exports).
emvlio_add_test(emvlio_render_export_tests
  SOURCES export_test.cpp
  LIBS emvlio_export emvlio_io assimp::assimp
  LABELS unit)

# The CLI, two processes: byte-identical PNGs across LP_NUM_THREADS, and a glb export.
add_test(NAME render.cli_snapshot_bytes_across_processes
  COMMAND ${CMAKE_COMMAND} -DEMVLIO=$<TARGET_FILE:emvlio>
          -DOUT=${PROJECT_BINARY_DIR}/test_output/render_cli
          -DFRAME=${PROJECT_SOURCE_DIR}/../shared/data/real/ouster_os0_128/frame_0000.pcd
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_render.cmake)
set_tests_properties(render.cli_snapshot_bytes_across_processes PROPERTIES LABELS render)
