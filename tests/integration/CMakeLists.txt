# Integration tests: real processes over loopback UDP, driven by Python scripts in this folder.
# Each test_<name>.py is one CTest test labelled "integration", plus the labels in
# HOWL_INTEGRATION_LABELS_<name>.
set(HOWL_INTEGRATION_LABELS_rig rig)
set(HOWL_INTEGRATION_LABELS_sound audio)
file(GLOB scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(script ${scripts})
  get_filename_component(name ${script} NAME_WE)
  string(REPLACE "test_" "" name ${name})
  add_test(NAME integration.${name}
    COMMAND ${Python3_EXECUTABLE} ${script} --bin-dir ${CMAKE_BINARY_DIR}/bin
      --source-dir ${CMAKE_SOURCE_DIR})
  set_tests_properties(integration.${name} PROPERTIES
    LABELS "integration;${HOWL_INTEGRATION_LABELS_${name}}" TIMEOUT 300)
endforeach()
