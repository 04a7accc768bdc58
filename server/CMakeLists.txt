# slosh_server: the HTTP service. Routes, the job registry and queue, the worker threads and the
# data directory; handlers validate through slosh_api and never run physics themselves.

# api/openapi.yaml is compiled into the library, regenerated whenever the file changes
set(openapi_yaml ${PROJECT_SOURCE_DIR}/api/openapi.yaml)
set(openapi_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/openapi_yaml.cpp)
add_custom_command(
  OUTPUT ${openapi_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${openapi_yaml} -DOUTPUT=${openapi_cpp}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${openapi_yaml} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding api/openapi.yaml"
  VERBATIM)

# server/web/ (the page served at GET /: plain HTML, CSS and JavaScript, no build step) is compiled
# in the same way, regenerated whenever one of its files changes
set(web_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/app.css
              ${CMAKE_CURRENT_SOURCE_DIR}/web/app.js)
set(web_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/web_assets.cpp)
string(REPLACE ";" "|" web_list "${web_files}")
add_custom_command(
  OUTPUT ${web_cpp}
  COMMAND ${CMAKE_COMMAND} -DFILES=${web_list} -DOUTPUT=${web_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web.cmake
  COMMENT "Embedding server/web"
  VERBATIM)

add_library(slosh_server
  src/auth.cpp
  src/config.cpp
  src/executor.cpp
  src/executor_slurm.cpp
  src/http_server.cpp
  src/ids.cpp
  src/jobs.cpp
  src/job_files.cpp
  src/job_queue.cpp
  src/records.cpp
  src/routes.cpp
  src/service.cpp
  ${openapi_cpp}
  ${web_cpp}
)
target_include_directories(slosh_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_server PUBLIC slosh_api httplib::httplib nlohmann_json::nlohmann_json
                                          Threads::Threads)
slosh_warnings(slosh_server)

# sloshd: the server program
add_executable(sloshd sloshd_main.cpp)
target_link_libraries(sloshd PRIVATE slosh_server)
slosh_warnings(sloshd)
