# granval::core: what every part shares: errors, atomic output files, the profile-series contract
# (HDF5), collapse duration as the paper defines it, and the case-file schema machinery.
add_library(granval_core
  src/atomic_file.cpp
  src/h5.cpp
  src/profile_series.cpp
  src/collapse.cpp
  src/schema.cpp
  src/validation_keys.cpp
  src/json.cpp
  src/format.cpp
  src/hash.cpp
  src/cpu_load.cpp)
add_library(granval::core ALIAS granval_core)
target_include_directories(granval_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(granval_core
  PUBLIC granval_hdf5 PkgConfig::TOMLPP
  PRIVATE granval_warnings granval_optim)
target_compile_definitions(granval_core PUBLIC GRANVAL_VERSION="${PROJECT_VERSION}")
