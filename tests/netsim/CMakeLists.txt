# howl-netsim: a UDP proxy that adds latency, jitter, loss, duplication and reordering between
# real clients and a real server, for integration tests and manual play over a bad network.
add_executable(howl-netsim main.cpp)
target_link_libraries(howl-netsim PRIVATE CLI11::CLI11)
# The link model is header-only and shared with the in-memory transport.
target_include_directories(howl-netsim PRIVATE ${CMAKE_SOURCE_DIR})
