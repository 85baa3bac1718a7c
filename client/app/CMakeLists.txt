# howl: the graphical client. Platform (GLFW), a thin GL layer (libepoxy), the renderer, camera,
# HUD (Dear ImGui with Debian's bundled GLFW/OpenGL3 backends) and the game loop.
file(GLOB HOWL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(howl ${HOWL_APP_SOURCES})
target_link_libraries(howl PRIVATE howl_common howl_anim glfw PkgConfig::EPOXY PkgConfig::IMGUI
  PkgConfig::STB OpenGL::GL CLI11::CLI11 nlohmann_json::nlohmann_json)
# The network game needs the client session, and the local match (server and bots in-process).
target_link_libraries(howl PRIVATE howl_local_match howl_client_core)
target_compile_definitions(howl PRIVATE HOWL_SHADER_DIR="${HOWL_ASSET_DIR}/shaders")
