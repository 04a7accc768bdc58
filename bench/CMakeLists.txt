add_executable(bench_paper bench_paper.cpp)
target_link_libraries(bench_paper PRIVATE slosh_io nlohmann_json::nlohmann_json)
target_compile_definitions(bench_paper PRIVATE SLOSH_CLI_PATH="$<TARGET_FILE:slosh>"
                           SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_dependencies(bench_paper slosh)
slosh_warnings(bench_paper)
# what the floating-point pipes take per cycle on AVX-512 (docs/performance.md, the pipes' floors)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_executable(bench_pipes bench_pipes.cpp)
  target_link_libraries(bench_pipes PRIVATE slosh_core)  # (its loops are assembly: no -m flags)
  slosh_warnings(bench_pipes)
endif()

# Validation and speed-against-accuracy benches (docs/accuracy.md). Data and record paths are
# command-line arguments; their defaults are relative to the project, in ../shared beside it
# (SLOSH_SHARED_DIR).
add_library(slosh_bench_support STATIC
  support/analysis.cpp
  support/cases.cpp
  support/pareto.cpp
  support/svg.cpp
)
target_include_directories(slosh_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slosh_bench_support PUBLIC slosh_io slosh_core)
slosh_warnings(slosh_bench_support)
add_executable(bench_validate validate.cpp)
target_link_libraries(bench_validate PRIVATE slosh_bench_support)
target_compile_definitions(bench_validate PRIVATE SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
slosh_warnings(bench_validate)
add_executable(bench_speed_vs_accuracy speed_vs_accuracy.cpp)
target_link_libraries(bench_speed_vs_accuracy PRIVATE slosh_bench_support nlohmann_json::nlohmann_json)
target_compile_definitions(bench_speed_vs_accuracy PRIVATE SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                           SLOSH_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
slosh_warnings(bench_speed_vs_accuracy)
# The ensemble spread (docs/ensembles.md): members against resolutions and output intervals.
add_executable(bench_ensemble ensemble_spread.cpp)
target_link_libraries(bench_ensemble PRIVATE slosh_api)
target_include_directories(bench_ensemble PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_ensemble PRIVATE SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
slosh_warnings(bench_ensemble)
# The converged reference of the violent regime (docs/convergence.md): ensembles of the most
# consistent scheme at resolutions each twice the last, Richardson estimates.
add_executable(bench_converge converge.cpp)
target_link_libraries(bench_converge PRIVATE slosh_api)
target_include_directories(bench_converge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_converge PRIVATE SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
slosh_warnings(bench_converge)
# The potential-flow model's convergence, validation and cost (docs/potential.md).
add_executable(bench_potential potential.cpp)
target_link_libraries(bench_potential PRIVATE slosh_bench_support slosh_api)
target_compile_definitions(bench_potential PRIVATE SLOSH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                           SLOSH_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
slosh_warnings(bench_potential)
# The pair loop's passes alone on a fixed state, in cycles per block of eight list entries
# (docs/performance.md); it reaches the engine's internal header of the pair loop.
add_executable(bench_pass bench_pass.cpp)
target_link_libraries(bench_pass PRIVATE slosh_api slosh_core)
target_include_directories(bench_pass PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core/src)
slosh_warnings(bench_pass)
