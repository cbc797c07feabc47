# gravitas_plant: the hardware interface and the simulated tendon-driven hand-controller.
add_library(gravitas_plant INTERFACE)
target_include_directories(gravitas_plant INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(gravitas_plant INTERFACE Eigen3::Eigen)
