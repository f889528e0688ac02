# granval::sph: the SPH collapse solver. Models and loops are header templates over <Dim, Real>;
# the run loop (src/run.cpp) instantiates 2D in double and float.
add_library(granval_sph
  src/case.cpp
  src/case_schema.cpp
  src/solver_inputs.cpp
  src/output.cpp
  src/particle_snapshots.cpp
  src/snapshot_csv.cpp
  src/snapshot_vtk.cpp
  src/snapshot_tecplot.cpp
  src/run.cpp)
add_library(granval::sph ALIAS granval_sph)
target_include_directories(granval_sph PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(granval_sph PUBLIC granval::core OpenMP::OpenMP_CXX PRIVATE granval_warnings granval_optim)
# GCC's vectorisation report of the TU that instantiates every solver: tests/sph checks from it that each
# `omp simd` loop of these headers vectorised in the code granval really runs.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(GRANVAL_SPH_VECTORISATION_REPORT ${CMAKE_CURRENT_BINARY_DIR}/run_vectorisation.txt
      CACHE INTERNAL "GCC vectorisation report of libsph/src/run.cpp")
  set_source_files_properties(src/run.cpp PROPERTIES
    COMPILE_OPTIONS "-fopt-info-vec-optimized-missed=${GRANVAL_SPH_VECTORISATION_REPORT}")
  # GCC appends to the report: each compile of run.cpp must start from an empty one.
  set_property(TARGET granval_sph PROPERTY RULE_LAUNCH_COMPILE
    "sh ${CMAKE_CURRENT_SOURCE_DIR}/fresh-report-launcher.sh ${GRANVAL_SPH_VECTORISATION_REPORT}")
endif()
