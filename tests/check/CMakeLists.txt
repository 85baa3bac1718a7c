# howl-check: the client loop (howl_app) driven by the check mode for the screenshot tests:
# fixed steps, a counted number of frames, a PNG of the last one, scripted fire and staged
# scenes. Test scaffolding, so it lives here rather than in the game. Driven by
# tests/integration/test_client_screenshot.py.
if(TARGET howl_app)
  add_executable(howl-check main.cpp check_mode.cpp check_mode.hpp scene.cpp scene.hpp)
  target_link_libraries(howl-check PRIVATE howl_app PkgConfig::STB CLI11::CLI11)
endif()
