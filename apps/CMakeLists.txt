add_executable(granval
  main.cpp
  cmd_simulate.cpp
  cmd_cases.cpp
  cmd_extract.cpp
  cmd_render.cpp
  cmd_calibrate.cpp
  cmd_compare.cpp
  cmd_profile.cpp
  cmd_report.cpp
  cmd_validate.cpp
  cmd_sweep.cpp)
target_link_libraries(granval PRIVATE granval::sph granval::vision granval::compare granval::study granval::core CLI11::CLI11 granval_warnings
  granval_optim)
