# libFuzzer targets (docs/fuzzing-and-sanitizers.md), configured with -DSLOSH_FUZZ=ON in a build
# of their own with clang:
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
#         -DSLOSH_FUZZ=ON -DSLOSH_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target slosh_fuzz_record slosh_fuzz_job
# The layers the targets reach (core, io, api) get libFuzzer's coverage instrumentation and
# ASan + UBSan; UBSan does not recover, so undefined behaviour is a crash with its input kept.
# The normal build replays the same entry functions on fuzz/corpus and fuzz/regressions
# (tests/CMakeLists.txt, slosh_fuzz_replay_*).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SLOSH_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(slosh_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all
                          -fno-omit-frame-pointer -g)
foreach(lib slosh_core slosh_io slosh_api)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${slosh_fuzz_sanitizers})
endforeach()

foreach(target record job)
  add_executable(slosh_fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(slosh_fuzz_${target} PRIVATE slosh_api)
  target_compile_options(slosh_fuzz_${target} PRIVATE -fsanitize=fuzzer ${slosh_fuzz_sanitizers})
  target_link_options(slosh_fuzz_${target} PRIVATE -fsanitize=fuzzer ${slosh_fuzz_sanitizers})
  slosh_warnings(slosh_fuzz_${target})
endforeach()
