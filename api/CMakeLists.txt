# slosh_api: the contract. The job document becomes a validated, typed JobSpec here, once.
add_library(slosh_api
  src/job.cpp
  src/runner.cpp
  src/resolution.cpp
  src/default_job.cpp
  src/numerics_table.cpp
)
target_include_directories(slosh_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_api PUBLIC slosh_io slosh_core nlohmann_json::nlohmann_json)
slosh_warnings(slosh_api)

# The numerics schema in openapi.yaml is generated from the table (src/numerics_table.cpp) and
# checked in, so that the file stays the whole contract: `cmake --build build --target
# openapi_numerics` rewrites it, and the test slosh_openapi_numerics_current fails while it is stale.
add_executable(slosh_openapi_numerics tools/openapi_numerics.cpp)
target_link_libraries(slosh_openapi_numerics PRIVATE slosh_api)
slosh_warnings(slosh_openapi_numerics)
add_custom_target(openapi_numerics
  COMMAND slosh_openapi_numerics ${CMAKE_CURRENT_SOURCE_DIR}/openapi.yaml
  COMMENT "Writing the numerics schema of api/openapi.yaml from the table"
  VERBATIM)
