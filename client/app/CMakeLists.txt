# howl: the graphical client. Platform (GLFW), a thin GL layer (libepoxy), the renderer, camera,
# HUD (Dear ImGui with Debian's bundled GLFW/OpenGL3 backends) and the game loop.
file(GLOB HOWL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(howl ${HOWL_APP_SOURCES})
target_link_libraries(howl PRIVATE howl_common glfw PkgConfig::EPOXY PkgConfig::IMGUI
  PkgConfig::STB OpenGL::GL CLI11::CLI11 nlohmann_json::nlohmann_json)

# The animation library and the network session land separately; link them when they exist so
# the client builds at every step.
if(TARGET howl_anim)
  get_target_property(howl_anim_sources howl_anim SOURCES)
  if(howl_anim_sources)
    target_link_libraries(howl PRIVATE howl_anim)
    target_compile_definitions(howl PRIVATE HOWL_HAVE_ANIM=1)
  endif()
endif()
if(TARGET howl_client_core)
  get_target_property(howl_core_sources howl_client_core SOURCES)
  if(howl_core_sources)
    target_link_libraries(howl PRIVATE howl_client_core)
  endif()
endif()
if(TARGET howl_server)
  target_link_libraries(howl PRIVATE howl_server)
  target_compile_definitions(howl PRIVATE HOWL_HAVE_SERVER=1)
endif()
target_compile_definitions(howl PRIVATE HOWL_SHADER_DIR="${HOWL_ASSET_DIR}/shaders")
