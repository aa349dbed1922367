# emvlio_eval: trajectory evaluation exactly as evo defines it (APE/RPE, association, Umeyama).
# Metrics, not I/O: the estimator's plain types in, numbers and JSON out.
emvlio_add_library(emvlio_eval
  SOURCES evaluation.cpp evaluation_json.cpp
  PUBLIC emvlio_common
  PRIVATE nlohmann_json::nlohmann_json)
