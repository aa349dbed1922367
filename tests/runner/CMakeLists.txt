emvlio_add_test(emvlio_runner_tests
  SOURCES run_config_test.cpp
  LIBS emvlio_runner)
