# The symbolic derivation and code emission: the only code that links GiNaC.
add_library(remora_symbolic STATIC
  symbols.cpp kinematics.cpp energies.cpp generalized_forces.cpp lagrange.cpp
  forward_dynamics.cpp body_frame.cpp form_check.cpp derivation.cpp expression_graph.cpp factoring.cpp common_operands.cpp cse.cpp
  parameter_hoisting.cpp
  printer.cpp line_breaking.cpp function_spec.cpp function_body.cpp render.cpp output_files.cpp
  emit.cpp)
target_include_directories(remora_symbolic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${MUSTACHE_INCLUDE_DIR})
target_link_libraries(remora_symbolic PUBLIC remora_vehicle_file PkgConfig::GINAC fmt::fmt
                      PRIVATE remora_io OpenSSL::Crypto remora_warnings)

add_executable(remora-gen main.cpp)
target_link_libraries(remora-gen PRIVATE remora_symbolic CLI11::CLI11 remora_warnings)
target_compile_definitions(remora-gen PRIVATE
  REMORA_VERSION="${PROJECT_VERSION}"
  REMORA_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/templates")
