# Every dependency is a Debian 12 package; nothing is vendored or downloaded.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(cereal REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(ENET REQUIRED IMPORTED_TARGET libenet)
find_package(CLI11 CONFIG REQUIRED)
# Debian builds cpp-httplib as a shared library (libcpp-httplib.so) rather than header-only, and
# its class layouts depend on the CPPHTTPLIB_*_SUPPORT macros it was built with: pkg-config
# carries both the library and those macros.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# glTF images: libpng and libjpeg-turbo, both fuzzed continuously upstream.
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
# stb_image_write, for the generators' textures and the fuzz seeds.
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

if(HOWL_BUILD_CLIENT)
  find_package(glfw3 REQUIRED)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
  pkg_check_modules(OPENAL REQUIRED IMPORTED_TARGET openal)
endif()

if(HOWL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
endif()
