# emvlio_runner: the run layer above the estimator, used by tools/ (the emvlio CLI), server/
# and the integration tests alike: the run configuration, opening an input (bag, folder,
# scenario; camera subset; ground truth), the run loop with its observer, and the artifacts.
emvlio_add_library(emvlio_runner
  SOURCES run_config.cpp run_input.cpp run_loop.cpp run_artifacts.cpp run_manifest.cpp sha256.cpp sweep.cpp
  PUBLIC emvlio_io emvlio_eval emvlio_odometry emvlio_sim
  PRIVATE nlohmann_json::nlohmann_json)
