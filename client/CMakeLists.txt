# howl_client_core: connection, prediction and interpolation; no GL. Linked by howl-bot and howl.
file(GLOB HOWL_CLIENT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
if(HOWL_CLIENT_CORE_SOURCES)
  add_library(howl_client_core STATIC ${HOWL_CLIENT_CORE_SOURCES})
  target_link_libraries(howl_client_core PUBLIC howl_common)
  file(GLOB HOWL_BOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bot/*.cpp)
  add_executable(howl-bot ${HOWL_BOT_SOURCES})
  target_link_libraries(howl-bot PRIVATE howl_client_core CLI11::CLI11)
endif()

if(HOWL_BUILD_CLIENT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
