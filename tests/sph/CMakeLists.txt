granval_unit_test(test_sph
  test_kernels.cpp
  test_neighbours.cpp
  test_tait.cpp
  test_integrator.cpp
  test_case.cpp
  test_surface_profile.cpp
  test_water_solver.cpp
  test_soil_solver.cpp
  test_two_fluid_solver.cpp
  test_pair_loops.cpp
  test_checkpoint.cpp
  test_run_loop.cpp)
target_link_libraries(test_sph PRIVATE granval::sph)
# The run loop is private to libsph/src; its guards are tested with a stand-in solver.
target_include_directories(test_sph PRIVATE ${PROJECT_SOURCE_DIR}/libsph/src)
# Readers of other codes' particle files (granval profile): their own small executable, quick to build.
granval_unit_test(test_sph_io test_particle_snapshots.cpp)
target_link_libraries(test_sph_io PRIVATE granval::sph)
target_compile_definitions(test_sph PRIVATE GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every `omp simd` loop of libsph must vectorise in the build the tests run (Release, GCC): compiling
# libsph/src/run.cpp, the one TU that instantiates the solvers, writes GCC's vectorisation report
# (libsph/CMakeLists.txt); check-vectorised.sh reads it. The second test feeds the checker an empty report,
# so the check itself is shown to fail when a loop is missing.
if(GRANVAL_SPH_VECTORISATION_REPORT)
  set(vec_root ${PROJECT_SOURCE_DIR}/libsph/include)
  add_test(NAME Sph.EveryOmpSimdLoopVectorises
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-vectorised.sh ${vec_root}
                   ${GRANVAL_SPH_VECTORISATION_REPORT})
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/empty_vectorisation_report.txt "")
  add_test(NAME Sph.VectorisationCheckFailsWhenALoopIsNotVectorised
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-vectorised.sh ${vec_root}
                   ${CMAKE_CURRENT_BINARY_DIR}/empty_vectorisation_report.txt)
  set_tests_properties(Sph.EveryOmpSimdLoopVectorises Sph.VectorisationCheckFailsWhenALoopIsNotVectorised
                       PROPERTIES LABELS unit)
  set_tests_properties(Sph.VectorisationCheckFailsWhenALoopIsNotVectorised PROPERTIES
                       PASS_REGULAR_EXPRESSION "NOT VECTORISED: granval/sph/operators/wcsph.hpp")
endif()
