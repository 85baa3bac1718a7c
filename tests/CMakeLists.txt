# Unit tests, one binary per area (tests/unit/<area>/ -> howl-unit-<area>); CTest labels: unit +
# area.
set(HOWL_UNIT_LIBS_world howl_common)
set(HOWL_UNIT_LIBS_sim howl_common)
set(HOWL_UNIT_LIBS_net howl_common)
# The Agones tests stand up an in-process HTTP sidecar, hence httplib itself.
set(HOWL_UNIT_LIBS_server howl_server howl_agones PkgConfig::HTTPLIB howl_common)
# howl_rig_check: the scripted walk and the rig metrics the gait tests measure with.
set(HOWL_UNIT_LIBS_anim howl_rig_check howl_anim howl_common)
# The client's core without GL: favourites and the server browser (over loopback sockets).
set(HOWL_UNIT_LIBS_client howl_client_core)
# The HUD's match feedback, the settings file and the follow camera (client/app, but without GL)
# are tested with the client's core.
set(HOWL_UNIT_EXTRA_SOURCES_client ${CMAKE_SOURCE_DIR}/client/app/match_feedback.cpp
  ${CMAKE_SOURCE_DIR}/client/app/settings.cpp ${CMAKE_SOURCE_DIR}/client/app/camera.cpp)
# Netcode in-process and deterministic: the real server and bots over the in-memory network.
set(HOWL_UNIT_LIBS_netcode howl_local_match howl_tick_anim)
# Sound (client/audio): the WAV reader, the events-to-sounds choice and OpenAL on a loopback
# device; built with the graphical client, as OpenAL is.
set(HOWL_UNIT_LIBS_audio howl_audio)
set(HOWL_UNIT_AREAS world sim net server anim client netcode)
if(TARGET howl_audio)
  list(APPEND HOWL_UNIT_AREAS audio)
endif()
set(HOWL_UNIT_AREAS_WITH_ASSET_TESTS world anim audio)
foreach(area ${HOWL_UNIT_AREAS})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/*.cpp)
  if(sources)
    add_executable(howl-unit-${area} ${sources} ${HOWL_UNIT_EXTRA_SOURCES_${area}})
    target_link_libraries(howl-unit-${area} PRIVATE ${HOWL_UNIT_LIBS_${area}} GTest::gtest_main)
    target_compile_definitions(howl-unit-${area} PRIVATE HOWL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    # Asset tests (world: the arena, anim: the characters, audio: the sounds) run the generators, so they must be
    # built first.
    if(area IN_LIST HOWL_UNIT_AREAS_WITH_ASSET_TESTS)
      foreach(gen ${HOWL_GENERATOR_TARGETS})
        add_dependencies(howl-unit-${area} ${gen})
      endforeach()
    endif()
    gtest_discover_tests(howl-unit-${area} DISCOVERY_TIMEOUT 60)
    # Labels "unit" and the area. gtest_discover_tests' PROPERTIES flattens a list value, so the
    # labels go on the discovered tests (the list it names howl-unit-<area>_TESTS) afterwards.
    set(labels_script ${CMAKE_CURRENT_BINARY_DIR}/howl-unit-${area}_labels.cmake)
    file(WRITE ${labels_script}
      "if(howl-unit-${area}_TESTS)\n"
      "  set_tests_properties(\${howl-unit-${area}_TESTS} PROPERTIES LABELS \"unit;${area}\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_script})
  endif()
endforeach()

# howl-bench: Google Benchmark suite over the real code paths.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(bench_sources)
  add_executable(howl-bench ${bench_sources})
  target_link_libraries(howl-bench PRIVATE howl_anim howl_local_match howl_tick_anim howl_common
    benchmark::benchmark_main)
  target_compile_definitions(howl-bench PRIVATE HOWL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # A bounded smoke run so the suite keeps building and running; figures come from a full run.
  add_test(NAME bench.smoke COMMAND howl-bench --benchmark_min_time=0.01)
  set_tests_properties(bench.smoke PROPERTIES LABELS "bench")
  # The same for the real-process figures: a real server and 64 bots for two short runs, each
  # beside its network floor, so the script and what it parses keep working.
  add_test(NAME bench.server_load
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench/server_load.py
      --bin-dir ${CMAKE_BINARY_DIR}/bin --source-dir ${CMAKE_SOURCE_DIR} --seconds 2 --runs 2
      --floor --floor-min-time 0.02)
  set_tests_properties(bench.server_load PROPERTIES LABELS "bench" TIMEOUT 180)
endif()

# rig.bars.<name>: `howl-rig check` on each committed rig must meet every gait bar (exit 0).
file(GLOB rig_profiles CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/characters/*.rig.json)
foreach(profile ${rig_profiles})
  get_filename_component(file ${profile} NAME)
  string(REPLACE ".rig.json" "" name ${file})
  add_test(NAME rig.bars.${name} COMMAND howl-rig check ${profile})
  set_tests_properties(rig.bars.${name} PROPERTIES LABELS "rig;integration" TIMEOUT 120)
endforeach()

add_subdirectory(netsim)
add_subdirectory(fuzz)
add_subdirectory(hostile)
add_subdirectory(check)
add_subdirectory(integration)

