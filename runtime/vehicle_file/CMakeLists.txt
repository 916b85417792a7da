# The vehicle-file and YAML readers: yaml-cpp only (no GiNaC, no Eigen). Used by the generator
# (remora-gen) and by the application (vehicle files at run time, scenario files); not part of
# the control library and not installed as public headers.
add_library(remora_vehicle_file STATIC src/yaml_reader.cpp src/vehicle_file.cpp)
target_include_directories(remora_vehicle_file PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
target_link_libraries(remora_vehicle_file PUBLIC yaml-cpp PRIVATE $<BUILD_INTERFACE:remora_warnings>)
set_target_properties(remora_vehicle_file PROPERTIES POSITION_INDEPENDENT_CODE ON)
