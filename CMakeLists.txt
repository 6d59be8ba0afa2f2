cmake_minimum_required(VERSION 3.25)
project(skinbake VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SKINBAKE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKINBAKE_WERROR "Treat compiler warnings as errors" ON)
option(SKINBAKE_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra)
# GCC 12 reports -Wrestrict on std::string concatenation at -O2/-O3 where nothing overlaps
# (GCC bug 105329, fixed in 13): a false positive, silenced for those compilers only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(SKINBAKE_WERROR)
  add_compile_options(-Werror)
endif()
if(SKINBAKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(pugixml REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake package for it names /usr/include/opencv4 as an
# include directory, which does not exist unless the (large) OpenCV headers are installed.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of assets in render manifests
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(lib)
add_subdirectory(cli)
add_subdirectory(examples)
include(cmake/packaging.cmake)
option(SKINBAKE_BUILD_BENCH "Build the benchmarks in bench/" ON)
if(SKINBAKE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(SKINBAKE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
