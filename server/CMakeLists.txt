file(GLOB HOWL_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER HOWL_SERVER_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
#The server library is linked by howl - server and by the client's embedded server; it never
#links GL or GLFW.
add_library(howl_server STATIC ${HOWL_SERVER_SOURCES})
target_link_libraries(howl_server PUBLIC howl_common)
add_executable(howl-server main.cpp)
target_link_libraries(howl-server PRIVATE howl_server CLI11::CLI11)
