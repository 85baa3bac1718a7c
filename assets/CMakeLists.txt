# Generator programs: each assets/generators/<name>.cpp becomes howl-gen-<name>, which writes
# glTF files (howl-gen-sounds: WAV files) into a directory given as its first argument. Their
# output is committed under assets/levels, assets/characters and assets/sounds; the asset unit
# tests regenerate it and compare bytes.
file(GLOB HOWL_GENERATORS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generators/*.cpp)
set(targets "")
foreach(gen ${HOWL_GENERATORS})
  get_filename_component(name ${gen} NAME_WE)
  add_executable(howl-gen-${name} ${gen})
  target_link_libraries(howl-gen-${name} PRIVATE howl_common)
  list(APPEND targets howl-gen-${name})
endforeach()
set(HOWL_GENERATOR_TARGETS ${targets} CACHE INTERNAL "asset generator executables")
