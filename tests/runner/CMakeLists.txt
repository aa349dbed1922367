emvlio_add_test(emvlio_runner_tests
  SOURCES run_config_test.cpp run_loop_test.cpp run_manifest_test.cpp sweep_test.cpp
  LIBS emvlio_runner nlohmann_json::nlohmann_json)
