# libFuzzer harnesses, one per parser that reads untrusted bytes: the wire protocol and the server
# query protocol (network), the level and character loaders (glTF/GLB files), the rig profile
# loader (JSON), the demo file parser, and the client's sound (WAV) and config (JSON) readers. Built only in a clang build
# configured with -DHOWL_BUILD_FUZZERS=ON -DHOWL_SANITIZE=ON; see tests/fuzz/README.md.
if(NOT HOWL_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "HOWL_BUILD_FUZZERS needs clang (CXX=clang++); the fuzz harnesses are skipped")
  return()
endif()
if(NOT HOWL_SANITIZE)
  # The libraries below get coverage instrumentation; its runtime hooks come with the ASan
  # runtime, so without HOWL_SANITIZE every other program in this tree would fail to link.
  message(FATAL_ERROR "HOWL_BUILD_FUZZERS needs HOWL_SANITIZE=ON")
endif()

# libFuzzer steers by the coverage of the code under test, and nearly all of it (Decode, the
# Cereal and tinygltf templates, nlohmann::json) is compiled into these two libraries, not into
# the harnesses. In this build tree they carry the coverage instrumentation; other programs that
# link them still work because the ASan runtime supplies no-op coverage hooks.
# Stack-depth coverage is off: its feature is a depth measured from the stack's starting address,
# whose alignment moves with the length of the command line and environment, so the same inputs
# would steer differently from another folder or machine.
set(HOWL_FUZZ_COVERAGE -fno-sanitize-coverage=stack-depth)
foreach(lib howl_common howl_anim)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${HOWL_FUZZ_COVERAGE})
endforeach()

# Adds harness `fuzz_<name>` from fuzz_<name>.cpp and its CTest test `fuzz.<name>`: a bounded
# run over a scratch copy of corpus/fuzz_<name>/, so CI never writes into the source tree.
function(howl_add_fuzzer name)
  set(target fuzz_${name})
  add_executable(${target} ${target}.cpp fuzz_frames.hpp)
  target_link_libraries(${target} PRIVATE ${ARGN})
  target_compile_definitions(${target} PRIVATE HOWL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined ${HOWL_FUZZ_COVERAGE})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME fuzz.${name}
    COMMAND ${CMAKE_COMMAND} -DHARNESS=$<TARGET_FILE:${target}>
      -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work/${target} -DRUNS=100000
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" TIMEOUT 900)
endfunction()

howl_add_fuzzer(protocol howl_common)
howl_add_fuzzer(query howl_common)
howl_add_fuzzer(level howl_common)
howl_add_fuzzer(rig_profile howl_anim)
howl_add_fuzzer(skinned_model howl_anim)
howl_add_fuzzer(demo howl_common)
# The client's own files: its sounds and its config (the sources alone, without OpenAL or GL).
howl_add_fuzzer(wav howl_common)
target_sources(fuzz_wav PRIVATE ${CMAKE_SOURCE_DIR}/client/audio/wav_file.cpp)
howl_add_fuzzer(config howl_common)
target_sources(fuzz_config PRIVATE ${CMAKE_SOURCE_DIR}/client/app/settings.cpp)

# Writes the seed corpora (valid messages of every type, query requests and replies, self-contained
# levels, rig profiles and
# a skinned model).
add_executable(howl-fuzz-seeds seeds.cpp)
target_link_libraries(howl-fuzz-seeds PRIVATE howl_common)
target_compile_definitions(howl-fuzz-seeds PRIVATE HOWL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
