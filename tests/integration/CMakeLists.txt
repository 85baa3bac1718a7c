# Integration tests: real processes over loopback UDP, driven by Python scripts in this folder.
# Each test_<name>.py is one CTest test labelled "integration", plus the labels in
# HOWL_INTEGRATION_LABELS_<name>. A script made of independent parts lists them in
# HOWL_INTEGRATION_PARTS_<name>: each part is its own test, integration.<name>.<part>, run with
# --part, so that CTest runs them in parallel. Every test binds only ports the OS picks and runs
# its X server on a display Xvfb picks, so none needs a RESOURCE_LOCK.
set(HOWL_INTEGRATION_LABELS_rig rig)
set(HOWL_INTEGRATION_LABELS_sound audio)
# Played as a person (real X input, the screen read back): label "person", left out of the
# default run until its pass rate over many runs is measured (scripts/test.sh --person).
set(HOWL_INTEGRATION_LABELS_play_as_person person)
set(HOWL_INTEGRATION_PARTS_play_as_person clean lag)
set(HOWL_INTEGRATION_PARTS_hostile garbage-udp malformed no-hello idle speed invalid-input flood
  per-address)
set(HOWL_INTEGRATION_PARTS_tick_rates 30 60 128)
set(HOWL_INTEGRATION_PARTS_netcode loss5 loss25)
set(HOWL_INTEGRATION_PARTS_connection_lifecycle connect-fail lost shutdown disconnect menus
  intermission)
file(GLOB scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(script ${scripts})
  get_filename_component(name ${script} NAME_WE)
  string(REPLACE "test_" "" name ${name})
  set(command ${Python3_EXECUTABLE} ${script} --bin-dir ${CMAKE_BINARY_DIR}/bin
    --source-dir ${CMAKE_SOURCE_DIR})
  set(labels "integration;${HOWL_INTEGRATION_LABELS_${name}}")
  if(HOWL_INTEGRATION_PARTS_${name})
    foreach(part ${HOWL_INTEGRATION_PARTS_${name}})
      add_test(NAME integration.${name}.${part} COMMAND ${command} --part ${part})
      set_tests_properties(integration.${name}.${part} PROPERTIES LABELS "${labels}" TIMEOUT 300)
    endforeach()
  else()
    add_test(NAME integration.${name} COMMAND ${command})
    set_tests_properties(integration.${name} PROPERTIES LABELS "${labels}" TIMEOUT 300)
  endif()
endforeach()

# The long soaks, label "soak" only (scripts/test.sh --soak; the default run leaves them out with
# -LE soak): a full server, 62 bots coming and going and 2 animating watchers, for three minutes.
add_test(NAME soak.players64
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_soak_short.py
    --bin-dir ${CMAKE_BINARY_DIR}/bin --source-dir ${CMAKE_SOURCE_DIR} --bots 62 --duration 180)
set_tests_properties(soak.players64 PROPERTIES LABELS "soak" TIMEOUT 900)
