include(GoogleTest)

# Unit tests, one binary per area; CTest labels: unit + area.
set(HOWL_UNIT_LIBS_core howl_server howl_common)
set(HOWL_UNIT_LIBS_anim howl_anim howl_common)
foreach(area core anim)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/*.cpp)
  if(sources)
    add_executable(howl-unit-${area} ${sources})
    target_link_libraries(howl-unit-${area} PRIVATE ${HOWL_UNIT_LIBS_${area}} GTest::gtest_main)
    target_compile_definitions(howl-unit-${area} PRIVATE HOWL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    # Asset tests run the generators, so they must be built first.
    foreach(gen ${HOWL_GENERATOR_TARGETS})
      add_dependencies(howl-unit-${area} ${gen})
    endforeach()
    gtest_discover_tests(howl-unit-${area} PROPERTIES LABELS "unit;${area}"
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# howl-bench: Google Benchmark suite over the real code paths.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(bench_sources)
  add_executable(howl-bench ${bench_sources})
  target_link_libraries(howl-bench PRIVATE howl_anim howl_common benchmark::benchmark_main)
  target_compile_definitions(howl-bench PRIVATE HOWL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # A bounded smoke run so the suite keeps building and running; figures come from a full run.
  add_test(NAME bench.smoke COMMAND howl-bench --benchmark_min_time=0.01)
  set_tests_properties(bench.smoke PROPERTIES LABELS "bench")
endif()

add_subdirectory(netsim)
add_subdirectory(fuzz)
add_subdirectory(hostile)
add_subdirectory(integration)

# Netcode in-process and deterministic: the real server and bots over the in-memory network.
if(TARGET howl_local_match)
  add_executable(howl-unit-netcode ${CMAKE_CURRENT_SOURCE_DIR}/unit/netcode/test_netcode_sim.cpp)
  target_link_libraries(howl-unit-netcode PRIVATE howl_local_match GTest::gtest_main)
  target_compile_definitions(howl-unit-netcode PRIVATE HOWL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(howl-unit-netcode PROPERTIES LABELS "unit;netcode" DISCOVERY_TIMEOUT 60)
endif()
