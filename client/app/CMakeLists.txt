# howl: the graphical client. Platform (GLFW), a thin GL layer (libepoxy), the renderer, camera,
# HUD (Dear ImGui with Debian's bundled GLFW/OpenGL3 backends) and the game loop live in
# howl_app; the game binary is main.cpp with the player's flags. The check tool
# (tests/check, howl-check) drives the same loop through a FrameHook.
file(GLOB HOWL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HOWL_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(howl_app STATIC ${HOWL_APP_SOURCES})
target_link_libraries(howl_app PUBLIC howl_common howl_anim glfw PkgConfig::EPOXY PkgConfig::IMGUI
  OpenGL::GL CLI11::CLI11 nlohmann_json::nlohmann_json)
# The network game needs the client session, and the local match (server and bots in-process).
target_link_libraries(howl_app PUBLIC howl_local_match howl_client_core howl_tick_anim)
target_link_libraries(howl_app PUBLIC howl_audio)
target_compile_definitions(howl_app PRIVATE HOWL_SHADER_DIR="${HOWL_ASSET_DIR}/shaders")

add_executable(howl ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(howl PRIVATE howl_app)
