# gravitas_common: what every layer may use and that belongs to none of them (bounded reading of
# input files).
add_library(gravitas_common bounded_file.cpp)
target_include_directories(gravitas_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_common PRIVATE gravitas_warnings)
