cmake_minimum_required(VERSION 3.25)
project(rimu VERSION 0.1.0 DESCRIPTION "Rotation-modulated MEMS IMU host daemon" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RIMU_BUILD_TESTS "Build the test suite" ON)
option(RIMU_BUILD_BENCH "Build the Google Benchmarks in bench/" ON)
option(RIMU_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(RIMU_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RIMU_SANITIZE_THREAD "Build with ThreadSanitizer (the `tsan` preset; not with RIMU_SANITIZE)" OFF)

include(GNUInstallDirs)
include(cmake/rimu_warnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)  # rimuctl, rimu-sim command lines (header-only)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)  # the control socket's cookies (crypto_auth)

if(RIMU_SANITIZE AND RIMU_SANITIZE_THREAD)
  message(FATAL_ERROR "RIMU_SANITIZE (ASan + UBSan) and RIMU_SANITIZE_THREAD (TSan) exclude each other")
endif()
if(RIMU_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Programs linked -no-pie: ASan's instrumented globals give a PIE rimud ~1.4 M relative
  # relocations, which took half of its 0.2 s start; the tests start rimud, rimu-sim and
  # rimuctl some thousand times. (The code stays -fPIE; only the link is fixed-address.)
  add_link_options($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
if(RIMU_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Where the built programs land, so tests can find the real binaries.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(RIMU_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The project's shared/ folder (spec, test data)")
add_compile_definitions(RIMU_VERSION="${PROJECT_VERSION}")

add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(config)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(packaging)  # install layout beyond the programs, and the Debian package (CPack)

if(RIMU_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIMU_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(RIMU_BUILD_BENCH)
  add_subdirectory(bench)
endif()


