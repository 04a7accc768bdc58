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
slosh_test_binary(slosh_io_tests io "slosh_io;${HDF5_C_LIBRARIES}")
slosh_test_binary(slosh_api_tests api slosh_api)
target_include_directories(slosh_io_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
