add_subdirectory(vehicle_file)

# The runtime: links the generated model, Eigen, fmt — never GiNaC.
add_library(remora_runtime STATIC dynamics_command.cpp guidance.cpp current.cpp metrics.cpp
            uncertainty.cpp scenario.cpp time_series.cpp runner.cpp paper.cpp
            figures.cpp report.cpp progress.cpp)  # issue 4: figures, report, progress
target_compile_definitions(remora_runtime PRIVATE REMORA_VERSION="${PROJECT_VERSION}")
target_include_directories(remora_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:include/remora>)  # issue 5: installed headers
target_link_libraries(remora_runtime PUBLIC micro_auv bluerov2_heavy remora_vehicle_file Eigen3::Eigen fmt::fmt
                      nlohmann_json::nlohmann_json PRIVATE $<BUILD_INTERFACE:remora_warnings>)

add_executable(remora cli/main.cpp)
target_link_libraries(remora PRIVATE remora_runtime CLI11::CLI11 remora_warnings)
target_compile_definitions(remora PRIVATE REMORA_SCENARIOS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
                           REMORA_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")  # issue 4: gnuplot scripts
