# gravitas_pace: the wall-clock pacing of a 1 kHz loop (PacedHardware, a HardwareInterface
# decorator), its statistics and the real-time thread it runs on. The daemon's, because the
# clock is I/O; usable by any runner that has a plant::HardwareInterface.
add_library(gravitas_pace STATIC pace_settings.cpp pace_statistics.cpp paced_hardware.cpp
  paced_run.cpp realtime_thread.cpp)
target_include_directories(gravitas_pace PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(gravitas_pace PUBLIC gravitas_plant PRIVATE Threads::Threads gravitas_warnings)
