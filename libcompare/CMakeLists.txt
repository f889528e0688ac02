# granval::compare: alignment, metrics, uncertainty, scores and the HTML/SVG report (`granval compare` as one
# library call). Testable without the command line.
add_library(granval_compare
  src/align.cpp
  src/metrics.cpp
  src/uncertainty.cpp
  src/compare.cpp
  src/tolerances.cpp
  src/scores.cpp
  src/svg.cpp
  src/report.cpp
  src/report_index.cpp
  src/pipeline.cpp
  src/snapshots.cpp)
add_library(granval::compare ALIAS granval_compare)
target_include_directories(granval_compare PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(granval_compare
  PUBLIC granval::core
  PRIVATE granval_warnings granval_optim)

# The commit is looked up at every build (not only at configure time) and the header rewritten only if it changed.
set(build_info_hpp ${CMAKE_CURRENT_BINARY_DIR}/generated/granval/compare/build_info.hpp)
add_custom_target(granval_compare_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.hpp.in -DOUTPUT=${build_info_hpp}
          -DBUILD_TYPE=$<IF:$<CONFIG:>,${CMAKE_BUILD_TYPE},$<CONFIG>>
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${build_info_hpp}
  COMMENT "Recording the commit for the report's reproducibility facts")
add_dependencies(granval_compare granval_compare_build_info)
