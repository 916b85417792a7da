# The file formats and file writing that the generator and the application share: the CSV codec
# (csv.h) and the writer of a set of files that appear together or not at all (file_set.h).
# fmt only; not part of the control library and not installed as public headers.
add_library(remora_io STATIC src/csv.cpp src/file_set.cpp)
target_include_directories(remora_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(remora_io PUBLIC fmt::fmt PRIVATE remora_warnings)
set_target_properties(remora_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
