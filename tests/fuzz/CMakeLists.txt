# tests/fuzz/: libFuzzer targets (clang; the `fuzz` preset, run by scripts/fuzz.sh).
# The sources under test are compiled into each target itself so that they get the
# fuzzer's coverage instrumentation (and ASan/UBSan) without changing how the libraries
# are built elsewhere; what they call beyond that comes from the ordinary libraries.
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# rimu_add_fuzzer(NAME SOURCES src... [LIBS lib...]): NAME_fuzz from NAME_fuzz.cpp + SOURCES.
function(rimu_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp ${F_SOURCES})
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS} rimu_warnings)
  target_compile_options(${name}_fuzz PRIVATE ${_fuzz_flags})
  target_link_options(${name}_fuzz PRIVATE ${_fuzz_flags})
endfunction()

# xbus: the codec (framing, MTData2, stream decoder, decode JSON).
file(GLOB _xbus_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/drivers/xbus/*.cpp)
rimu_add_fuzzer(xbus SOURCES ${_xbus_src} LIBS Eigen3::Eigen)

# config: JSON text into the rimud and rimu-sim config loaders (config/*.cpp instrumented).
file(GLOB _config_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*.cpp)
list(FILTER _config_src EXCLUDE REGEX "/cli_app\\.cpp$")  # the programs' command lines, not the loaders
rimu_add_fuzzer(config SOURCES ${_config_src}
  LIBS rimu_core rimu_rm rimu_sim rimu_xbus rimu_transport rimu_session rimu_reed rimu_net nlohmann_json::nlohmann_json)

# request: datagrams into the control socket's request handler, with the daemon's replies.
set(_pub ${PROJECT_SOURCE_DIR}/daemon/publish)
rimu_add_fuzzer(request SOURCES
  ${_pub}/request.cpp ${_pub}/request_handler.cpp ${_pub}/error_limiter.cpp ${_pub}/token_bucket.cpp
  ${_pub}/cookie.cpp ${_pub}/host_key.cpp ${_pub}/host_budget.cpp
  ${_pub}/allow_list.cpp ${PROJECT_SOURCE_DIR}/drivers/net/cidr.cpp ${_pub}/subscription_table.cpp ${_pub}/stream_set.cpp ${_pub}/reply_budget.cpp
  ${PROJECT_SOURCE_DIR}/config/stream_names.cpp
  ${PROJECT_SOURCE_DIR}/daemon/reply_format_json.cpp ${PROJECT_SOURCE_DIR}/daemon/message_format.cpp
  ${PROJECT_SOURCE_DIR}/daemon/event_text.cpp
  LIBS rimu_core rimu_rm PkgConfig::SODIUM Boost::boost fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)

# rm: a byte-driven sequence of samples, reed edges, gaps and time jumps into RmEngine
# (core/rm/*.cpp instrumented). No comparison tracing: the engine's integer compares are
# ring indices and counters that no input byte is compared with, and tracing them cost a
# sixth of the target's time.
file(GLOB _rm_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/rm/*.cpp)
rimu_add_fuzzer(rm SOURCES ${_rm_src} LIBS rimu_core Eigen3::Eigen)
target_compile_options(rm_fuzz PRIVATE -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignore.txt
  -fno-sanitize-coverage=trace-cmp)
