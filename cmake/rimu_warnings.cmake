# rimu_warnings: the warning set every rimu target uses (clean in our code).
add_library(rimu_warnings INTERFACE)
target_compile_options(rimu_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough)

# RIMU_CORE_FLAGS: extra compile options for the libraries under core/ (after the build
# type's, so "-O1" wins over -O0). The dev preset sets -O1: the simulator and the RM engine
# are what most tests spend their time in, and at -O0 they run 3-5x slower; the sanitizers
# stay on. Empty elsewhere. tools/CMakeLists.txt gives it to rimu-sim and rimuctl too.
set(RIMU_CORE_FLAGS "" CACHE STRING "Extra compile options for the core/ libraries (the dev preset: -O1)")
set(RIMU_CORE_DIR "${PROJECT_SOURCE_DIR}/core")

# rimu_add_library(NAME DIR DEPS...): a static library from every .cpp directly in DIR.
# Folders own their file lists this way, so adding a source never touches a shared file.
function(rimu_add_library name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT _src)  # header-only so far
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
    return()
  endif()
  add_library(${name} STATIC ${_src})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARGN} PRIVATE rimu_warnings)
  cmake_path(IS_PREFIX RIMU_CORE_DIR "${dir}" NORMALIZE _in_core)
  if(_in_core AND RIMU_CORE_FLAGS)
    separate_arguments(_core_flags UNIX_COMMAND "${RIMU_CORE_FLAGS}")
    target_compile_options(${name} PRIVATE ${_core_flags})
  endif()
endfunction()

# rimu_add_gtest(NAME DIR DEPS... [COST N] [OPTIMISED]): one test program from every .cpp in
# DIR (tests and their helpers). COST: ctest starts tests of a higher cost first (-j2 on a
# clean tree has no timings yet), so that the long ones do not end the run alone. OPTIMISED:
# the test program's own code gets RIMU_CORE_FLAGS too (the dev preset: -O1, the sanitizers
# on) — for the tests of core/ whose own loops are Eigen arithmetic (a synthetic rotation, an
# RK4 of the vehicle, the simulator driven in-process): at -O0 under ASan they ran 4-6x
# slower (rm_test 46 → 11 s, sim_test 51 → 8 s, eval_test 27 → 18 s of CPU) for ~50 s more
# compiling. The inline Eigen functions the core/ libraries do not inline are then -O1 in the
# test's objects too, where the linker may take them from.
function(rimu_add_gtest name dir)
  cmake_parse_arguments(G "OPTIMISED" "COST" "" ${ARGN})
  if(NOT G_COST)
    set(G_COST 0)
  endif()
  file(GLOB _src CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(${name} ${_src})
  target_link_libraries(${name} PRIVATE ${G_UNPARSED_ARGUMENTS} GTest::gtest_main GTest::gmock rimu_warnings)
  target_compile_definitions(${name} PRIVATE
    RIMU_SHARED_DIR="${RIMU_SHARED_DIR}" RIMU_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    RIMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(G_OPTIMISED AND RIMU_CORE_FLAGS)
    separate_arguments(_core_flags UNIX_COMMAND "${RIMU_CORE_FLAGS}")
    target_compile_options(${name} PRIVATE ${_core_flags})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST ${G_COST})
endfunction()
