# howl_client_core: connection, prediction and interpolation; no GL. Linked by howl-bot and howl.
file(GLOB HOWL_CLIENT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
if(HOWL_CLIENT_CORE_SOURCES)
  add_library(howl_client_core STATIC ${HOWL_CLIENT_CORE_SOURCES})
  target_link_libraries(howl_client_core PUBLIC howl_common)
  # The bots' decisions, shared by howl-bot and the graphical client's embedded bots.
  add_library(howl_bot_brain STATIC ${CMAKE_CURRENT_SOURCE_DIR}/bot/brain.cpp)
  target_link_libraries(howl_bot_brain PUBLIC howl_client_core)
  add_executable(howl-bot ${CMAKE_CURRENT_SOURCE_DIR}/bot/main.cpp)
  target_link_libraries(howl-bot PRIVATE howl_bot_brain CLI11::CLI11)
endif()

if(HOWL_BUILD_CLIENT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
