# The targets, from the bottom up:
#   vehicle_file/  remora_vehicle_file  the vehicle-file and YAML readers (yaml-cpp only)
#   io/            remora_io            the CSV codec and the atomic file set (fmt only), shared
#                                       by the generator and the application
#   control/       remora_control       the control library a user links (Eigen and fmt only;
#                                       Remora::control, the only installed headers)
#   simd/          remora_simd          draws in SIMD lanes (xsimd, header only; the app's
#                                       campaign lanes, the tests and benchmarks use it)
#   app/           remora_app, remora   the application: scenarios, runs, the paper, figures
#   python/        remora_python        the Python module `remora` (pybind11, NumPy) on the app
add_subdirectory(vehicle_file)
add_subdirectory(io)
add_subdirectory(control)
add_subdirectory(simd)
add_subdirectory(app)
option(REMORA_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(REMORA_BUILD_PYTHON)
  add_subdirectory(python)
endif()
