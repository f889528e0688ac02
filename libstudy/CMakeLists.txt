# granval::study: studies made of granval's own commands run as child processes: `granval validate`
# (simulate + extract + compare) and `granval sweep` (a parameter grid, resumable, ranked by its scores).
add_library(granval_study
  src/process.cpp
  src/sweep.cpp)
add_library(granval::study ALIAS granval_study)
target_include_directories(granval_study PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(granval_study
  PUBLIC granval::compare
  PRIVATE granval_warnings granval_optim)
