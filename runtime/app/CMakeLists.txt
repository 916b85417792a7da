# The application on top of the control library: scenario files, the closed-loop runner, the
# paper's reproduction, figures (gnuplot), the report, and the `remora` command line. The
# built-in vehicles reach it through one registry (src/vehicle_registry.cpp).
# libmatio: `--mat`, MATLAB-readable results (src/mat_file.cpp).
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# md4c: the report's Markdown to HTML (src/report.cpp), GitHub's tables.
pkg_check_modules(MD4C_HTML REQUIRED IMPORTED_TARGET md4c-html)
add_library(remora_app STATIC
  src/vehicle_registry.cpp src/scenario.cpp src/shortest_decimal.cpp src/time_series.cpp src/runner.cpp src/campaign_summary.cpp src/paper.cpp src/paper_explanations.cpp
  src/figures.cpp src/report.cpp src/progress.cpp src/dynamics_command.cpp src/mat_file.cpp
  src/statistics.cpp src/campaign.cpp src/campaign_figures.cpp src/indicators.cpp src/reading.cpp
  src/report_templates.cpp src/lane_engines.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_templates_embedded.cpp)
# Campaigns on SIMD lanes (closed_loop_lanes.h): the built-in vehicles' engines are compiled for
# AVX2 in their own file, which runs only where the processor has it (src/lane_engines.cpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(remora_app PRIVATE src/lanes_avx2.cpp)
  set_source_files_properties(src/lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "${REMORA_SIMD_FLAGS}")
  target_compile_definitions(remora_app PRIVATE REMORA_LANES_AVX2)
endif()
# The report's prose: templates/report/*.mustache, embedded as string literals at build time
# (cmake/EmbedReportTemplates.cmake), so that `remora` reads no template file when it runs.
file(GLOB _report_templates CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}"
     "${PROJECT_SOURCE_DIR}/templates/report/*.mustache")
list(TRANSFORM _report_templates PREPEND "${PROJECT_SOURCE_DIR}/" OUTPUT_VARIABLE _report_template_paths)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_templates_embedded.cpp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/report_templates_embedded.cpp
          "-DTEMPLATES=${_report_templates}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedReportTemplates.cmake
  DEPENDS ${_report_template_paths} ${PROJECT_SOURCE_DIR}/cmake/EmbedReportTemplates.cmake
  COMMENT "Embedding the report's templates (templates/report)" VERBATIM)
target_include_directories(remora_app PUBLIC ${MUSTACHE_INCLUDE_DIR})
# The Python module (runtime/python) links it into a shared library.
set_target_properties(remora_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(remora_app PRIVATE REMORA_VERSION="${PROJECT_VERSION}")
target_include_directories(remora_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(remora_app PUBLIC remora_control remora_vehicle_file remora_io
                                        nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE ${REMORA_BUILT_IN_VEHICLES} remora_simd remora_warnings PkgConfig::MATIO
                              PkgConfig::MD4C_HTML)

add_executable(remora cli/main.cpp)
target_link_libraries(remora PRIVATE remora_app CLI11::CLI11 remora_warnings)
target_compile_definitions(remora PRIVATE
  REMORA_SCENARIOS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
  REMORA_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
# Where the README's commands find it: build/runtime/remora.
set_target_properties(remora PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/runtime)
