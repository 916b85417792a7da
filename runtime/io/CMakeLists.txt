# The file formats the application writes and reads: the CSV codec (csv.h). fmt only; not part of
# the control library and not installed as public headers.
add_library(remora_io STATIC src/csv.cpp)
target_include_directories(remora_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(remora_io PUBLIC fmt::fmt PRIVATE remora_warnings)
set_target_properties(remora_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
