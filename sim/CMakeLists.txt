# emvlio_sim: the deterministic multi-camera + LiDAR + IMU simulator (Embree ray casting,
# cameras through render/'s MeshRenderer, their lens tables from vision/'s camera models).
# Embree stays inside ray_caster.cpp.
emvlio_add_library(emvlio_sim
  SOURCES
    bspline.cpp trajectory.cpp texture.cpp world.cpp world_assembler.cpp world_facade.cpp
    world_quad.cpp world_simple.cpp world_campus.cpp ray_caster.cpp imu_synth.cpp lidar_synth.cpp camera_synth.cpp
    scenario.cpp simulation.cpp scan_prefetcher.cpp sim_source.cpp preview.cpp
  PUBLIC emvlio_common emvlio_vision emvlio_io emvlio_render
  PRIVATE embree Threads::Threads)
target_compile_definitions(emvlio_sim PRIVATE
  EMVLIO_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
