add_executable(slosh slosh_main.cpp campaign.cpp)
target_link_libraries(slosh PRIVATE slosh_api Threads::Threads)
slosh_warnings(slosh)
