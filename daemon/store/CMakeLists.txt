# gravitas_store: the SQLite history of calibration cycles, verdicts and fault events.
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

add_library(gravitas_store
  calibration_versions.cpp
  connection.cpp
  database_path.cpp
  drift.cpp
  fault_tracker.cpp
  history_file.cpp
  history_reader.cpp
  history_writer.cpp
  joint_columns.cpp
  json_columns.cpp
  rebaseline_marks.cpp
  retention.cpp
  retention_worker.cpp
  schema.cpp
  severity.cpp
  store_error.cpp
  transaction.cpp
  where_clause.cpp)
target_include_directories(gravitas_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_store
  PUBLIC gravitas_calibration gravitas_diagnostics gravitas_estimator gravitas_report gravitas_time
    nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 Threads::Threads gravitas_warnings)
