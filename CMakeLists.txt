cmake_minimum_required(VERSION 3.25)
project(granval VERSION 0.1.0 DESCRIPTION "Granular collapse: SPH model against laboratory footage" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANVAL_BUILD_TESTS "Build the GoogleTest suites (ctest labels unit, regression, validation)" ON)
option(GRANVAL_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
find_package(CLI11 2.1 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus>=3.0)

# Warnings for every granval target; the build stays free of warnings (README.md, "Developing").
add_library(granval_warnings INTERFACE)
target_compile_options(granval_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # Designated initialisers leave the remaining members at their defaults, on purpose.
  -Wno-missing-field-initializers>
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
add_library(granval_optim INTERFACE)
# -fno-trapping-math: GCC turns the kernels' clamp max(0, 1 - q/2)^n into a branch around the product and,
# under the default -ftrapping-math, may not if-convert it (the product could raise a floating-point
# exception the branch avoided), so the `omp simd` pair loops stay scalar on every target without AVX-512's
# masked arithmetic (AVX2, SSE): 3.9x slower water steps on a Zen 3 (docs/benchmarks.md). granval never
# traps on floating-point exceptions (NaNs are caught by checking the fields), so nothing is lost.
target_compile_options(granval_optim INTERFACE
  $<$<CONFIG:Release>:-O3 -fno-math-errno -fno-trapping-math>
  $<$<BOOL:${GRANVAL_NATIVE}>:-march=native>)

# The HDF5 C library as one imported target.
add_library(granval_hdf5 INTERFACE)
target_include_directories(granval_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(granval_hdf5 INTERFACE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_definitions(granval_hdf5 INTERFACE ${HDF5_DEFINITIONS})

add_subdirectory(libcore)
add_subdirectory(libsph)
add_subdirectory(libvision)
add_subdirectory(libcompare)
add_subdirectory(libstudy)
add_subdirectory(apps)

# The installed package: headers, the static libraries, the `granval` executable and granvalConfig.cmake, so a
# lab's own tools can find_package(granval) and link granval::vision (docs/install.md).
include(CMakePackageConfigHelpers)
foreach(lib core sph vision compare study)
  set_target_properties(granval_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
# The build-setting targets travel with the static libraries' link interface ($<LINK_ONLY:...>).
set_target_properties(granval_warnings PROPERTIES EXPORT_NAME build_warnings)
set_target_properties(granval_optim PROPERTIES EXPORT_NAME build_optimisation)
set_target_properties(granval_hdf5 PROPERTIES EXPORT_NAME hdf5)
install(TARGETS granval_core granval_sph granval_vision granval_compare granval_study
                granval_warnings granval_optim granval_hdf5
        EXPORT granvalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS granval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir libcore libsph libvision libcompare libstudy)
  install(DIRECTORY ${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
set(granval_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/granval)
install(EXPORT granvalTargets NAMESPACE granval:: DESTINATION ${granval_cmake_dir})
configure_package_config_file(cmake/granvalConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/granvalConfig.cmake
                              INSTALL_DESTINATION ${granval_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/granvalConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/granvalConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/granvalConfigVersion.cmake
        DESTINATION ${granval_cmake_dir})

option(GRANVAL_BUILD_BENCHMARKS "Build the benchmark programs (bench/)" ON)
if(GRANVAL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(GRANVAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()
