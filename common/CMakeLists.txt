# howl_common: shared by the server, the client and the bots. No window, GL or socket code
# except the small ENet wrapper in net/.
file(GLOB HOWL_COMMON_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/world/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/net/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/demo/*.cpp)
add_library(howl_common STATIC ${HOWL_COMMON_SOURCES})
target_include_directories(howl_common PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(howl_common SYSTEM PUBLIC ${STB_INCLUDE_DIR})
target_compile_definitions(howl_common PUBLIC GLM_FORCE_XYZW_ONLY
  HOWL_ASSET_DIR="${HOWL_ASSET_DIR}")
target_link_libraries(howl_common PUBLIC glm::glm cereal::cereal TinyGLTF::TinyGLTF
  nlohmann_json::nlohmann_json PkgConfig::ENET PkgConfig::PNG PkgConfig::TURBOJPEG Threads::Threads)

# howl_anim: FABRIK, skeletons, rig profiles, gait, tail and aim. Used by the client, the
# animation tests and the benchmarks.
file(GLOB HOWL_ANIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/anim/*.cpp)
add_library(howl_anim STATIC ${HOWL_ANIM_SOURCES})
target_link_libraries(howl_anim PUBLIC howl_common)
