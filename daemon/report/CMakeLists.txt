# gravitas_report: the calibration JSON contract and the human tables of calibration results.
add_library(gravitas_report
  calibration_json.cpp
  calibration_table.cpp
  check_json.cpp
  text_table.cpp
  trace_names.cpp
  trial_table.cpp)
target_include_directories(gravitas_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_report
  PUBLIC gravitas_estimator nlohmann_json::nlohmann_json
  PRIVATE gravitas_warnings)
