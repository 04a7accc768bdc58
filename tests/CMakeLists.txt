include(GoogleTest)
# One test binary per layer; every *.cpp in the folder belongs to it.
function(slosh_test_binary name dir libs)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${libs} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SLOSH_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    SLOSH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  slosh_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
slosh_test_binary(slosh_core_tests core slosh_core)
# the core tests also reach the engine's internal headers (core/src), to test its internal updates
# directly (tests/core/test_symplectic_update.cpp)
target_include_directories(slosh_core_tests PRIVATE ${CMAKE_SOURCE_DIR}/core/src)
slosh_test_binary(slosh_io_tests io "slosh_io;${HDF5_C_LIBRARIES}")
slosh_test_binary(slosh_api_tests api slosh_api)
# the command-line runner, driven as a user drives it (the real slosh binary)
slosh_test_binary(slosh_cli_tests cli "slosh_io;nlohmann_json::nlohmann_json")
target_compile_definitions(slosh_cli_tests PRIVATE SLOSH_CLI_PATH="$<TARGET_FILE:slosh>")
add_dependencies(slosh_cli_tests slosh)
target_include_directories(slosh_io_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
# the service: integration tests against the real sloshd (started as a child process)
slosh_test_binary(slosh_server_tests server "slosh_server;httplib::httplib;${HDF5_C_LIBRARIES}")
target_include_directories(slosh_server_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(slosh_server_tests PRIVATE SLOSHD_PATH="$<TARGET_FILE:sloshd>")
# tests/support: the helpers of the tests that start a real sloshd (support/sloshd_process.hpp)
target_include_directories(slosh_server_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(slosh_server_tests sloshd)
# the numerics schema checked into api/openapi.yaml is the one the table makes
add_test(NAME slosh_openapi_numerics_current
         COMMAND slosh_openapi_numerics --check ${CMAKE_SOURCE_DIR}/api/openapi.yaml)
# the examples (examples/curl, examples/screen_tanks.py, the C++ client) against a real sloshd,
# which tests/examples/run_examples.sh starts on an ephemeral port and always stops
foreach(example curl curl_synthetic screen_tanks cpp_client)
  add_test(NAME slosh_example_${example}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/run_examples.sh ${example}
                   $<TARGET_FILE:sloshd> $<TARGET_FILE:slosh_client_example>
                   ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/../shared)
  set_tests_properties(slosh_example_${example} PROPERTIES
    TIMEOUT 180 SKIP_RETURN_CODE 77 LABELS examples)
endforeach()
# the Dockerfile, checked without a Docker engine
add_test(NAME slosh_dockerfile
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_dockerfile.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(slosh_dockerfile PROPERTIES LABELS examples)

# Long physics checks, not in the default run (scripts/test.sh excludes the label): ctest -L long
add_test(NAME slosh_long_free_decay
         COMMAND slosh_core_tests --gtest_filter=*SphFreeDecay*nx120_beta4*)
set_tests_properties(slosh_long_free_decay PROPERTIES LABELS long ENVIRONMENT SLOSH_LONG_TESTS=1
                     TIMEOUT 1800)

# Reliability (docs/reliability.md), in the default run: a bounded load test of a real sloshd
# (tests/reliability/load_test.cpp; 20 s of load here, the documented figures come from
# --duration 60), the fault tests (kill -9 during a run and during the result write, restart,
# SIGTERM drain) in tests/reliability/test_faults.cpp, slow and idle clients (header and body
# timeouts, connection limits) in tests/reliability/test_slow_clients.cpp, and a full disk (a
# tmpfs the test mounts as root; skipped elsewhere) in tests/reliability/test_full_disk.cpp.
add_executable(slosh_load_test ${CMAKE_CURRENT_SOURCE_DIR}/reliability/load_test.cpp)
target_link_libraries(slosh_load_test PRIVATE httplib::httplib nlohmann_json::nlohmann_json
                      Threads::Threads)
target_include_directories(slosh_load_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
slosh_warnings(slosh_load_test)
add_dependencies(slosh_load_test sloshd)
add_test(NAME slosh_reliability_load
         COMMAND slosh_load_test --sloshd $<TARGET_FILE:sloshd> --duration 20 --clients 200)
set_tests_properties(slosh_reliability_load PROPERTIES LABELS reliability TIMEOUT 120)
# status latency while 256 slow connections are open (docs/reliability.md has the figures of
# the default 10 s header timeout); here with a 4 s one, so that it takes about 12 s, and the
# bound checked (every status request under header_timeout / 2)
add_executable(slosh_slow_clients ${CMAKE_CURRENT_SOURCE_DIR}/reliability/slow_clients.cpp)
target_link_libraries(slosh_slow_clients PRIVATE httplib::httplib nlohmann_json::nlohmann_json
                      Threads::Threads)
target_include_directories(slosh_slow_clients PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
slosh_warnings(slosh_slow_clients)
add_dependencies(slosh_slow_clients sloshd)
add_test(NAME slosh_reliability_slow_clients
         COMMAND slosh_slow_clients --sloshd $<TARGET_FILE:sloshd> --slow 256 --header-timeout 4
                 --requests 100 --check)
set_tests_properties(slosh_reliability_slow_clients PROPERTIES LABELS reliability TIMEOUT 120)
add_executable(slosh_reliability_tests ${CMAKE_CURRENT_SOURCE_DIR}/reliability/test_faults.cpp
                                       ${CMAKE_CURRENT_SOURCE_DIR}/reliability/test_slow_clients.cpp
                                       ${CMAKE_CURRENT_SOURCE_DIR}/reliability/test_full_disk.cpp)
target_link_libraries(slosh_reliability_tests PRIVATE httplib::httplib
                      nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES} GTest::gtest
                      GTest::gtest_main)
target_include_directories(slosh_reliability_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_include_directories(slosh_reliability_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(slosh_reliability_tests PRIVATE SLOSHD_PATH="$<TARGET_FILE:sloshd>")
slosh_warnings(slosh_reliability_tests)
add_dependencies(slosh_reliability_tests sloshd)
gtest_discover_tests(slosh_reliability_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS reliability)

# The fuzz targets' seed corpora and every input that once made them fail (fuzz/corpus,
# fuzz/regressions), replayed through the same entry functions without libFuzzer, so they run
# in every build, the sanitizer builds included (docs/fuzzing-and-sanitizers.md).
foreach(target record job)
  add_executable(slosh_fuzz_replay_${target} ${CMAKE_SOURCE_DIR}/fuzz/fuzz_${target}.cpp
                                             ${CMAKE_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(slosh_fuzz_replay_${target} PRIVATE slosh_api)
  slosh_warnings(slosh_fuzz_replay_${target})
  add_test(NAME slosh_fuzz_replay_${target}
           COMMAND slosh_fuzz_replay_${target} ${CMAKE_SOURCE_DIR}/fuzz/corpus/${target}
                   ${CMAKE_SOURCE_DIR}/fuzz/regressions/${target})
  set_tests_properties(slosh_fuzz_replay_${target} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()

# The validation benches (bench/, docs/accuracy.md): unit tests of their helpers (default run),
# every bench in --smoke mode (a few seconds; label bench) and in --quick mode (minutes; label
# long, so only with ctest -L long or -L bench).
slosh_test_binary(slosh_bench_tests bench slosh_bench_support)
add_test(NAME slosh_bench_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/run_benches.sh
                 $<TARGET_FILE:bench_validate> $<TARGET_FILE:bench_speed_vs_accuracy>
                 ${CMAKE_SOURCE_DIR}/../shared --smoke)
set_tests_properties(slosh_bench_smoke PROPERTIES LABELS bench TIMEOUT 120 SKIP_RETURN_CODE 77)
# bench_paper end to end on 0.3 s (its table and the cache-line round trips; no timing asserted)
add_test(NAME slosh_bench_paper_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_bench_paper.sh
                 $<TARGET_FILE:bench_paper> ${CMAKE_SOURCE_DIR}/../shared)
set_tests_properties(slosh_bench_paper_smoke PROPERTIES LABELS bench TIMEOUT 120 SKIP_RETURN_CODE 77)
add_test(NAME slosh_bench_ensemble_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_ensemble_bench.sh
                 $<TARGET_FILE:bench_ensemble>)
set_tests_properties(slosh_bench_ensemble_smoke PROPERTIES LABELS bench TIMEOUT 120)
# bench_validate exits 3 when a claim of its case fails (a few seconds; CI runs label bench)
add_test(NAME slosh_bench_validate_claims
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_validate_claims.sh
                 $<TARGET_FILE:bench_validate>)
set_tests_properties(slosh_bench_validate_claims PROPERTIES LABELS bench TIMEOUT 120 SKIP_RETURN_CODE 77)
# the linear-regime claims at the --quick resolutions (20-40 across, about 20 s on 2 cores): every
# run succeeds and the frequency and forced-amplitude errors shrink with resolution
add_test(NAME slosh_bench_validate_linear_quick
         COMMAND $<TARGET_FILE:bench_validate> linear --quick --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/validate_linear_quick)
set_tests_properties(slosh_bench_validate_linear_quick PROPERTIES LABELS bench TIMEOUT 600)
add_test(NAME slosh_bench_converge_smoke
         COMMAND $<TARGET_FILE:bench_converge> --smoke)
set_tests_properties(slosh_bench_converge_smoke PROPERTIES LABELS bench TIMEOUT 120)
# bench_converge --cache: a study run again reads its levels and gives the same figures
add_test(NAME slosh_bench_converge_cache
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_converge_cache.sh
                 $<TARGET_FILE:bench_converge> ${CMAKE_CURRENT_BINARY_DIR}/converge_cache)
set_tests_properties(slosh_bench_converge_cache PROPERTIES LABELS bench TIMEOUT 120)
# the ensemble tables of docs/ensembles.md are the files bench_ensemble wrote (default run); an
# ensemble of another seed agrees with them within its sampling error (label long, minutes)
add_test(NAME slosh_ensemble_docs
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_ensemble_docs.py ${CMAKE_SOURCE_DIR})
# the violent chart's table (docs/accuracy.md section 9) and the violent rows of api/src/resolution.cpp
# are the file bench_speed_vs_accuracy violent wrote
add_test(NAME slosh_violent_docs_current
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_violent_docs.py ${CMAKE_SOURCE_DIR})
# the table of the speed-accuracy sweeps (docs/accuracy.md section 5) is docs/speed_linear.csv and
# docs/speed_faltinsen.csv, and the potential family's claims hold there
add_test(NAME slosh_speed_docs
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_speed_docs.py ${CMAKE_SOURCE_DIR})
# the floating-point instructions per eight entries of docs/performance.md's table of the pipes'
# floors are those of this build's AVX-512 pair loop (objdump; the counts are GCC's code)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME slosh_pair_loop_floor_docs
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_pair_loop_floor.py ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/core/CMakeFiles/slosh_core.dir/src/sph/pair_forces_avx512.cpp.o)
  # bench_pipes, which the floors' model rests on, runs and prints each of its figures
  add_test(NAME slosh_bench_pipes_smoke
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_bench_pipes.py
                   $<TARGET_FILE:bench_pipes> ${CMAKE_SOURCE_DIR})
  set_tests_properties(slosh_bench_pipes_smoke PROPERTIES LABELS bench TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
# bench_pass, the pair loop's passes alone on a fixed state, runs for every preset and prints
# each pass's figures
add_test(NAME slosh_bench_pass_smoke
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_bench_pass.py $<TARGET_FILE:bench_pass>)
set_tests_properties(slosh_bench_pass_smoke PROPERTIES LABELS bench TIMEOUT 120)
# the potential model against the converged SPH reference of case (i), docs/potential.md section 5
# (about 6 s of CPU)
add_test(NAME slosh_potential_violent
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_potential_violent.py
                 $<TARGET_FILE:bench_potential> ${CMAKE_SOURCE_DIR})
set_tests_properties(slosh_potential_violent PROPERTIES LABELS bench TIMEOUT 300)
# the convergence tables of docs/convergence.md are the file bench_converge wrote
add_test(NAME slosh_convergence_docs
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_convergence_docs.py ${CMAKE_SOURCE_DIR})
add_test(NAME slosh_ensemble_rerun
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_ensemble_docs.py ${CMAKE_SOURCE_DIR}
                 --rerun $<TARGET_FILE:bench_ensemble>)
set_tests_properties(slosh_ensemble_rerun PROPERTIES LABELS long TIMEOUT 1800)
add_test(NAME slosh_bench_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/run_benches.sh
                 $<TARGET_FILE:bench_validate> $<TARGET_FILE:bench_speed_vs_accuracy>
                 ${CMAKE_SOURCE_DIR}/../shared --quick)
set_tests_properties(slosh_bench_quick PROPERTIES LABELS "bench;long" TIMEOUT 1800
                     SKIP_RETURN_CODE 77)

# The web page (server/web, GET /) end to end in Debian's headless chromium through chromedriver
# (tests/web, Python standard library only): uploads El Centro, runs a short job from the form,
# checks the drawn canvases and the shown peaks against the API; screenshots go to
# tests/web_artifacts in the build tree. Skips (77) without the record, chromium or chromedriver.
add_test(NAME slosh_web_page
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/test_web_page.py
                 --sloshd $<TARGET_FILE:sloshd> --shared ${CMAKE_SOURCE_DIR}/../shared
                 --artifacts ${CMAKE_CURRENT_BINARY_DIR}/web_artifacts)
set_tests_properties(slosh_web_page PROPERTIES LABELS web TIMEOUT 120 SKIP_RETURN_CODE 77)

# Slurm (docs/slurm.md): a single-node Slurm started by the test itself (MUNGE, slurmctld and
# slurmd from tests/slurm/slurm.conf.in, under a temporary directory, on free ports), a 4-task
# campaign through slosh campaign run / slurm and sloshd --executor slurm / local, results
# compared bit for bit; skipped (77) without slurm-wlm and munge or without root. About 30 s.
add_test(NAME slosh_slurm_routes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run_slurm_test.sh $<TARGET_FILE:slosh>
                 $<TARGET_FILE:sloshd> ${CMAKE_SOURCE_DIR})
set_tests_properties(slosh_slurm_routes PROPERTIES LABELS slurm TIMEOUT 300 SKIP_RETURN_CODE 77)
