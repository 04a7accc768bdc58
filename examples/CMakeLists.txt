# Examples a user copies: the curl scripts and screen_tanks.py need no build; the C++ client of
# the HTTP API does (httplib client and nlohmann-json only, none of the slosh libraries).
add_executable(slosh_client_example cpp_client/client.cpp)
target_link_libraries(slosh_client_example PRIVATE httplib::httplib nlohmann_json::nlohmann_json)
slosh_warnings(slosh_client_example)
