add_executable(bench_paper bench_paper.cpp)
target_link_libraries(bench_paper PRIVATE slosh_io slosh_core)
slosh_warnings(bench_paper)
