emvlio_add_test(emvlio_eval_tests
  SOURCES evaluation_metrics_test.cpp evaluation_property_test.cpp
  LIBS emvlio_eval emvlio_io nlohmann_json::nlohmann_json)
# emvlio eval on the real binary (hand cases through files, JSON, exit codes).
emvlio_add_test(emvlio_eval_cli_tests
  SOURCES evaluation_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(emvlio_eval_cli_tests PRIVATE EMVLIO_BIN="$<TARGET_FILE:emvlio>")
add_dependencies(emvlio_eval_cli_tests emvlio)
