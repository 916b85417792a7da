# remora_add_vehicle(NAME FILE [FORM factored|expanded])
#
# Generates the model of the vehicle file FILE at build time with remora-gen and compiles it into
# a static library target NAME (headers under <NAME>/params.hpp and <NAME>/model.hpp, namespace
# remora::NAME). FILE's `name:` field must be NAME. FORM is remora-gen's --form (default
# factored: Kirchhoff's body-frame form where it is proved equal to Lagrange's). Editing the vehicle file, a template or the
# generator regenerates the model on the next build.
#
# Works in Remora's own tree (generator target remora-gen, templates from the source tree) and
# from an installed Remora: find_package(Remora) sets REMORA_TEMPLATES_DIR to the
# installed templates and includes this file; the generator is then the imported
# Remora::remora-gen, and banners show FILE relative to the calling project's source folder.
set(REMORA_TEMPLATE_FILES banner.mustache params.hpp.mustache model.hpp.mustache model.cpp.mustache
                          signature.mustache)

function(remora_add_vehicle name file)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "FORM" "")
  set(form_option)
  if(ARG_FORM)
    set(form_option --form ${ARG_FORM})
  endif()
  if(NOT IS_ABSOLUTE "${file}")
    set(file "${CMAKE_CURRENT_SOURCE_DIR}/${file}")
  endif()
  if(NOT DEFINED REMORA_TEMPLATES_DIR)
    set(REMORA_TEMPLATES_DIR "${PROJECT_SOURCE_DIR}/templates")
  endif()
  if(TARGET remora-gen)
    set(generator remora-gen)
  else()
    set(generator Remora::remora-gen)
  endif()
  set(out "${CMAKE_CURRENT_BINARY_DIR}/generated")
  set(outputs "${out}/${name}/params.hpp" "${out}/${name}/model.hpp" "${out}/${name}/model.cpp")
  list(TRANSFORM REMORA_TEMPLATE_FILES PREPEND "${REMORA_TEMPLATES_DIR}/" OUTPUT_VARIABLE templates)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${generator} "${file}" --out "${out}" --templates "${REMORA_TEMPLATES_DIR}"
            --source-root "${PROJECT_SOURCE_DIR}" --expect-name "${name}" ${form_option} --quiet
    DEPENDS ${generator} "${file}" ${templates}
    COMMENT "remora-gen: deriving the ${name} model from ${file}"
    VERBATIM)
  add_library(${name} STATIC "${out}/${name}/model.cpp")
  target_include_directories(${name} PUBLIC "$<BUILD_INTERFACE:${out}>")
  target_link_libraries(${name} PUBLIC Eigen3::Eigen)
  target_compile_features(${name} PUBLIC cxx_std_17)
  # Where the generated headers and the vehicle file are (read by Remora's install rules).
  set_target_properties(${name} PROPERTIES REMORA_GENERATED_DIR "${out}/${name}"
                                           REMORA_VEHICLE_FILE "${file}")
endfunction()
