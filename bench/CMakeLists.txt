# Benchmarks are programs that print figures (docs/benchmarks.md), not tests.
add_executable(bench_sph bench_sph.cpp)
target_link_libraries(bench_sph PRIVATE granval::sph granval_warnings granval_optim)
add_executable(bench_vision bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE granval::vision granval_warnings granval_optim)
add_executable(bench_compare bench_compare.cpp)
target_link_libraries(bench_compare PRIVATE granval::compare granval_warnings granval_optim)
add_executable(bench_two_fluid bench_two_fluid.cpp)
target_link_libraries(bench_two_fluid PRIVATE granval::sph granval_warnings granval_optim)
