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
