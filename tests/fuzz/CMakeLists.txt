# tests/fuzz/: libFuzzer targets (clang; the `fuzz` preset, run by scripts/fuzz.sh).
# The codec sources are compiled into the target itself so that they get the fuzzer's
# coverage instrumentation without changing how rimu_xbus is built elsewhere.
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

file(GLOB _xbus_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/drivers/xbus/*.cpp)
add_executable(xbus_fuzz xbus_fuzz.cpp ${_xbus_src})
target_include_directories(xbus_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xbus_fuzz PRIVATE Eigen3::Eigen rimu_warnings)
target_compile_options(xbus_fuzz PRIVATE ${_fuzz_flags})
target_link_options(xbus_fuzz PRIVATE ${_fuzz_flags})
