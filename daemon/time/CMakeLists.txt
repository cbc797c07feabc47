# gravitas_time: the one grammar of durations (unit spellings, sums such as "1h 30min") that the
# daemon's config and flags and the CLI's relative times share.
add_library(gravitas_time duration.cpp)
target_include_directories(gravitas_time PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_time PRIVATE gravitas_warnings)
