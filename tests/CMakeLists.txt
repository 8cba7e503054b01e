# tests/: mirrors the source folders; integration/ drives the real binaries.
find_package(GTest REQUIRED)
include(GoogleTest)
# tests/support/: what the test programs share — running the real binaries (run_process,
# BackgroundProcess), loopback ports reserved without a race (free_port). Linked by every
# test program.
rimu_add_library(rimu_test_support ${CMAKE_CURRENT_SOURCE_DIR}/support Threads::Threads)
target_compile_definitions(rimu_test_support PRIVATE RIMU_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
# OPTIMISED (cmake/rimu_warnings.cmake): the tests of core/ whose own code is Eigen arithmetic
# (rm, sim, eval) -O1 in the dev preset, as the libraries they test.
rimu_add_gtest(core_test ${CMAKE_CURRENT_SOURCE_DIR}/core rimu_core rimu_test_support)
rimu_add_gtest(rm_test ${CMAKE_CURRENT_SOURCE_DIR}/core/rm rimu_rm rimu_sim rimu_test_support OPTIMISED)
rimu_add_gtest(eval_test ${CMAKE_CURRENT_SOURCE_DIR}/core/eval rimu_eval rimu_sim rimu_test_support OPTIMISED)
rimu_add_gtest(clock_test ${CMAKE_CURRENT_SOURCE_DIR}/core/clock rimu_clock rimu_test_support)
rimu_add_gtest(sim_test ${CMAKE_CURRENT_SOURCE_DIR}/core/sim rimu_sim rimu_xbus rimu_test_support OPTIMISED)
rimu_add_gtest(xbus_test ${CMAKE_CURRENT_SOURCE_DIR}/drivers/xbus rimu_xbus nlohmann_json::nlohmann_json rimu_test_support)
rimu_add_gtest(transport_test ${CMAKE_CURRENT_SOURCE_DIR}/drivers/transport rimu_transport rimu_hotplug rimu_test_support)
rimu_add_gtest(reed_test ${CMAKE_CURRENT_SOURCE_DIR}/drivers/reed rimu_reed rimu_test_support)
rimu_add_gtest(session_test ${CMAKE_CURRENT_SOURCE_DIR}/drivers/session rimu_session rimu_test_support)
rimu_add_gtest(config_test ${CMAKE_CURRENT_SOURCE_DIR}/config rimu_config rimu_test_support)
rimu_add_gtest(daemon_test ${CMAKE_CURRENT_SOURCE_DIR}/daemon rimu_daemon rimu_test_support)
rimu_add_gtest(metrics_test ${CMAKE_CURRENT_SOURCE_DIR}/daemon/metrics rimu_metrics rimu_daemon rimu_test_support)
rimu_add_gtest(service_test ${CMAKE_CURRENT_SOURCE_DIR}/daemon/service rimu_service rimu_test_support)
# COST: the real binaries' end-to-end runs take seconds to minutes each under ASan; started
# first, the unit tests fill the gaps after them.
rimu_add_gtest(integration_test ${CMAKE_CURRENT_SOURCE_DIR}/integration rimu_xbus rimu_sim rimu_session nlohmann_json::nlohmann_json rimu_test_support
               COST 100)
if(TARGET integration_test)
  add_dependencies(integration_test rimud rimuctl)
  if(TARGET rimu-sim)
    add_dependencies(integration_test rimu-sim)
  endif()
endif()
add_subdirectory(golden)  # golden streams and their checked-in outputs (scripts/regress.sh)

# The Debian package of this build tree: scripts/package.sh (RIMU_BUILD_DIR=here), unpacked
# with dpkg-deb -x and checked (layout, packaged rimud, systemd-analyze verify). Exit 77 =
# skipped (no dpkg-deb).
add_test(NAME package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/package_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(package PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 COST 200)

# The packaged units under a real systemd: this build tree installed as the package lays it
# out, booted in systemd-nspawn (tests/integration/systemd/run.sh). Exit 77 = skipped (no
# systemd-nspawn: Debian package systemd-container; or not root). The container has its own
# network namespace: its fixed loopback ports meet no other test's.
# Not in the ThreadSanitizer tree, which builds only tsan_subset (not every program to install).
# RESOURCE_LOCK: both tests run the install rules, which write packaging/install-work/ of
# the build tree.
if(NOT RIMU_SANITIZE_THREAD)
  add_test(NAME systemd COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/systemd/run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(systemd PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK rimu_install_work COST 200)
  set_tests_properties(package PROPERTIES RESOURCE_LOCK rimu_install_work)
endif()

# publish.metrics scraped by the real Prometheus server (tests/integration/prometheus/run.py):
# rimu-sim → rimud → Prometheus, read back through its HTTP API, promtool check metrics.
# Exit 77 = skipped (no prometheus/promtool: Debian package prometheus).
add_test(NAME prometheus COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/integration/prometheus/run.py
         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(prometheus PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# scripts/experiments.sh --sweep (issue 19 item 5), a fixed small subset end to end: the real
# rimu-sim (--randomize), rimud --replay and rimuctl eval / eval --nav on 3 short draws (seed 123:
# drive lateral mean 100 Hz, drive longitudinal point 100 Hz, standing vertical increments 40 Hz;
# 50 s windows, 20 s standstill). It asserts that every draw ran and every figure is there and
# finite; with RIMU_SWEEP_ASSERT=1 in the environment also that every draw meets its targets.
if(NOT RIMU_SANITIZE_THREAD AND TARGET rimu-sim)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME experiments_sweep_subset
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/experiments.py --bin ${CMAKE_BINARY_DIR}/bin
                     --sweep 3 --seed 123 --sweep-t 50 --sweep-standstill 20
                     --sweep-out ${CMAKE_BINARY_DIR}/experiments/sweep-subset)
    set_tests_properties(experiments_sweep_subset PROPERTIES TIMEOUT 180 LABELS "sweep" COST 200)
  endif()
endif()

# AddressSanitizer intercepts mlockall() as a no-op that succeeds, so under RIMU_SANITIZE
# Realtime.MlockallWithoutPermissionSaysWhatToGrant skips in service_test. The realtime
# tests therefore also build without the sanitizer flags (realtime.cpp compiled in, the
# directory's -fsanitize options cleared) and run in ctest as nosan.Realtime.*.
if(RIMU_SANITIZE AND TARGET GTest::gtest_main)
  add_executable(realtime_nosan_test ${CMAKE_CURRENT_SOURCE_DIR}/daemon/service/realtime_test.cpp
    ${PROJECT_SOURCE_DIR}/daemon/service/realtime.cpp)
  set_property(TARGET realtime_nosan_test PROPERTY COMPILE_OPTIONS "")
  set_property(TARGET realtime_nosan_test PROPERTY LINK_OPTIONS "")
  target_include_directories(realtime_nosan_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(realtime_nosan_test PRIVATE RIMU_REALTIME_NOSAN=1)
  target_link_libraries(realtime_nosan_test PRIVATE GTest::gtest_main Threads::Threads rimu_warnings)
  gtest_discover_tests(realtime_nosan_test TEST_PREFIX "nosan." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
# rimuctl eval on a moving body alone (the file is part of integration_test as well; this
# target builds in seconds: `cmake --build B --target eval_motion_test && B/bin/... `).
add_executable(eval_motion_test EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/integration/eval_motion_test.cpp)
target_link_libraries(eval_motion_test PRIVATE rimu_test_support nlohmann_json::nlohmann_json GTest::gtest_main rimu_warnings)
target_include_directories(eval_motion_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(eval_motion_test PRIVATE RIMU_SHARED_DIR="${RIMU_SHARED_DIR}"
                           RIMU_BIN_DIR="${CMAKE_BINARY_DIR}/bin" RIMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(eval_motion_test rimud rimuctl)
if(TARGET rimu-sim)
  add_dependencies(eval_motion_test rimu-sim)
endif()

# rimuctl eval --plot alone (part of integration_test as well).
add_executable(eval_plot_test EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/integration/eval_plot_test.cpp)
target_link_libraries(eval_plot_test PRIVATE rimu_test_support GTest::gtest_main rimu_warnings)
target_include_directories(eval_plot_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(eval_plot_test PRIVATE RIMU_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(eval_plot_test rimuctl)

# ThreadSanitizer subset (the `tsan` presets, RIMU_SANITIZE_THREAD; scripts/test.sh runs it
# after the dev tests): `cmake --build --preset tsan` builds only the target tsan_subset,
# `ctest --preset tsan` runs the tests of what was built (the other executables' *_NOT_BUILT
# placeholders are filtered out in CMakePresets.json).
#   daemon_test      the pipeline stages, the publisher's request handling, the recorder thread
#   service_test     signal fd, sd_notify, the watchdog, scheduling
#   tsan_live_test   every live test (tests/integration/live_*.cpp; the same sources are in
#                    integration_test) with the real rimud, rimu-sim and rimuctl, all built
#                    with TSan: rimud fed by a TCP "device" and by rimu-sim (TCP, pty, baud
#                    changes), subscribers over UDP, reconnects, SIGHUP reloads, SIGTERM,
#                    rimuctl watch and status, examples/subscribe.py. The TSan reports of
#                    every process come back through the tests (TSAN_OPTIONS exitcode) and
#                    the log directory.
#                    RIMU_TSAN_BUILD=1: the streams played faster than real time play at a
#                    third of their rate (paced() in live_harness.hpp), where rimud, rimuctl
#                    and the tests' readers would fall behind.
if(RIMU_SANITIZE_THREAD AND TARGET GTest::gtest_main)
  file(GLOB _live_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/live_*.cpp)
  add_executable(tsan_live_test EXCLUDE_FROM_ALL ${_live_src})
  target_include_directories(tsan_live_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(tsan_live_test PRIVATE rimu_test_support nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads rimu_warnings)
  target_compile_definitions(tsan_live_test PRIVATE RIMU_SHARED_DIR="${RIMU_SHARED_DIR}"
                             RIMU_BIN_DIR="${CMAKE_BINARY_DIR}/bin" RIMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             RIMU_TSAN_BUILD=1)
  gtest_discover_tests(tsan_live_test TEST_PREFIX "tsan." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  add_custom_target(tsan_subset DEPENDS daemon_test service_test tsan_live_test rimud rimu-sim rimuctl)
endif()

# The fuzz targets' seeds, replayed by ctest under AddressSanitizer + UndefinedBehaviorSanitizer
# (the `dev` preset): NAME_fuzz_seeds is tests/fuzz/NAME_fuzz.cpp with seed_replay_main.cpp
# instead of libFuzzer, linked against the ordinary libraries; the test fuzz_seeds.NAME lays
# the seeds out as scripts/fuzz.sh does (`fuzz.sh --replay`) and runs each once. Every
# invariant a target checks is checked on every seed, every kept finding included
# (tests/fuzz/seeds/). Fuzzing itself is scripts/fuzz.sh (clang, libFuzzer), off CI.
if(RIMU_SANITIZE AND NOT RIMU_BUILD_FUZZ)
  set(_fuzz_libs_xbus rimu_xbus Eigen3::Eigen)
  set(_fuzz_libs_config rimu_config nlohmann_json::nlohmann_json)
  set(_fuzz_libs_request rimu_daemon rimu_publish rimu_rm PkgConfig::SODIUM Boost::boost fmt::fmt nlohmann_json::nlohmann_json)
  set(_fuzz_libs_rm rimu_rm rimu_core Eigen3::Eigen)
  foreach(_t xbus config request rm)
    add_executable(${_t}_fuzz_seeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${_t}_fuzz.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seed_replay_main.cpp)
    target_include_directories(${_t}_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${_t}_fuzz_seeds PRIVATE ${_fuzz_libs_${_t}} rimu_warnings)
    add_test(NAME fuzz_seeds.${_t} COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --replay $<TARGET_FILE:${_t}_fuzz_seeds> ${_t})
    set_tests_properties(fuzz_seeds.${_t} PROPERTIES TIMEOUT 300 ENVIRONMENT "RIMU_SHARED_DIR=${RIMU_SHARED_DIR}")
  endforeach()
endif()
