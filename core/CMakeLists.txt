# slosh_core: the physics. No HTTP, no JSON, no files.
add_library(slosh_core
  src/accelerogram.cpp
  src/params.cpp
  src/result.cpp
  src/sph.cpp
  src/free_surface.cpp
  src/run.cpp
  src/linear_model.cpp
  src/code_check.cpp
  src/series.cpp
)
target_include_directories(slosh_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_core PUBLIC Eigen3::Eigen)
slosh_warnings(slosh_core)
