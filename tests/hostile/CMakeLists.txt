# howl-hostile: a misbehaving client that attacks a real howl-server (garbage datagrams, malformed
# messages, silent connections, cheating inputs, connection floods) and reports what it saw as
# JSON lines. Driven by tests/integration/test_hostile.py.
add_executable(howl-hostile hostile_main.cpp hostile_peer.cpp hostile_peer.hpp scenarios.cpp
  scenarios.hpp)
target_link_libraries(howl-hostile PRIVATE howl_common CLI11::CLI11)
