granval_unit_test(test_sph
  test_kernels.cpp
  test_neighbours.cpp
  test_tait.cpp
  test_integrator.cpp
  test_case.cpp
  test_surface_profile.cpp
  test_water_solver.cpp
  test_soil_solver.cpp
  test_two_fluid_solver.cpp)
target_link_libraries(test_sph PRIVATE granval::sph)
target_compile_definitions(test_sph PRIVATE GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
