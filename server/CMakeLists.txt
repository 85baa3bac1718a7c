file(GLOB HOWL_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER HOWL_SERVER_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
#The server library is linked by howl - server and by the client's embedded server; it never
#links GL or GLFW.
add_library(howl_server STATIC ${HOWL_SERVER_SOURCES})
target_link_libraries(howl_server PUBLIC howl_common)
# howl_agones: the Agones SDK sidecar client, only for howl-server (the client's embedded server
# never talks to Agones, so it links no HTTP).
file(GLOB HOWL_AGONES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/agones/*.cpp)
add_library(howl_agones STATIC ${HOWL_AGONES_SOURCES})
target_link_libraries(howl_agones PUBLIC howl_common PRIVATE PkgConfig::HTTPLIB)
add_executable(howl-server main.cpp)
target_link_libraries(howl-server PRIVATE howl_server howl_agones CLI11::CLI11)
