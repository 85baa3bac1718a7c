# howl_client_core: connection, prediction and interpolation; no GL. Linked by howl-bot and howl.
file(GLOB HOWL_CLIENT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
if(HOWL_CLIENT_CORE_SOURCES)
  add_library(howl_client_core STATIC ${HOWL_CLIENT_CORE_SOURCES})
  target_link_libraries(howl_client_core PUBLIC howl_common)
  # Bots (their decisions and the session they drive), shared by howl-bot, the local match and
  # the tests.
  add_library(howl_bot_brain STATIC ${CMAKE_CURRENT_SOURCE_DIR}/bot/brain.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/bot/bot_player.cpp)
  target_link_libraries(howl_bot_brain PUBLIC howl_client_core)
  # The local match: the real server and bots over the in-memory network, in one thread. No GL.
  add_library(howl_local_match STATIC ${CMAKE_CURRENT_SOURCE_DIR}/local/local_match.cpp)
  target_link_libraries(howl_local_match PUBLIC howl_bot_brain howl_server)
  add_executable(howl-bot ${CMAKE_CURRENT_SOURCE_DIR}/bot/main.cpp)
  target_link_libraries(howl-bot PRIVATE howl_bot_brain CLI11::CLI11)
  # howl-demo: plays a demo file headless and reports its rounds.
  add_executable(howl-demo ${CMAKE_CURRENT_SOURCE_DIR}/demo/main.cpp)
endif()

# howl_rig_check: the scripted arena walk, the rig metrics and their reports, shared by howl-rig
# and the tests. howl-rig: for people bringing their own model (prints a joint tree, checks a rig
# profile). No GL; neither howl nor howl-server links them.
add_library(howl_rig_check STATIC ${CMAKE_CURRENT_SOURCE_DIR}/rig/scripted_walk.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rig/rig_metrics.cpp ${CMAKE_CURRENT_SOURCE_DIR}/rig/rig_report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rig/skeleton_listing.cpp)
target_link_libraries(howl_rig_check PUBLIC howl_anim howl_common)
add_executable(howl-rig ${CMAKE_CURRENT_SOURCE_DIR}/rig/main.cpp)
target_link_libraries(howl-rig PRIVATE howl_rig_check CLI11::CLI11)

# howl_tick_anim: players animated on fixed server ticks from the snapshots (the local player
# from its confirmed and predicted ticks), with their footfalls and live fidelity figures. No GL:
# howl, howl-bot --animate and howl-demo share it.
add_library(howl_tick_anim STATIC ${CMAKE_CURRENT_SOURCE_DIR}/anim/tick_animator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/anim/own_animator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/anim/fidelity_report.cpp)
target_link_libraries(howl_tick_anim PUBLIC howl_rig_check howl_client_core)
if(TARGET howl-demo)
  target_link_libraries(howl-demo PRIVATE howl_tick_anim CLI11::CLI11)
  target_link_libraries(howl-bot PRIVATE howl_tick_anim)
endif()

# howl_audio: sound through OpenAL (the WAV reader, the events-to-sounds choice, the device).
# Only the graphical client links it; the server and howl-bot never do.
if(HOWL_BUILD_CLIENT)
  add_library(howl_audio STATIC ${CMAKE_CURRENT_SOURCE_DIR}/audio/wav_file.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/audio/game_sounds.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/audio/audio_device.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/audio/sound_bank.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/audio/sound_system.cpp)
  target_link_libraries(howl_audio PUBLIC howl_anim howl_common PkgConfig::OPENAL)
endif()

if(HOWL_BUILD_CLIENT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
