# slosh_io: record files in, result files out (JSON, CSV, HDF5 + XDMF) written all or nothing,
# child processes.
add_library(slosh_io
  src/atomic_files.cpp
  src/process.cpp
  src/record_reader.cpp
  src/result_json.cpp
  src/result_hdf5.cpp
)
target_include_directories(slosh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(slosh_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(slosh_io PUBLIC slosh_core nlohmann_json::nlohmann_json PRIVATE ${HDF5_C_LIBRARIES})
slosh_warnings(slosh_io)
