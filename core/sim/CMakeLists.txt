# core/sim/: the simulator's sensor, platform, reed-switch and vehicle models (pure, seeded).
rimu_add_library(rimu_sim ${CMAKE_CURRENT_SOURCE_DIR} rimu_core)
# RIMU_SIM_FLAGS: extra compile options for the simulator alone, after RIMU_CORE_FLAGS. The
# dev preset sets "-O2 -fno-sanitize=address": the integration tests run rimu-sim on every
# drive, and under ASan its Eigen arithmetic (3 Gauss-Legendre vehicle states per internal
# sample) took a 300 s drive 26 s against 9 s without (4.3 s in Release); UBSan stays on,
# and the daemon's code and the tools that read the streams stay fully instrumented.
set(RIMU_SIM_FLAGS "" CACHE STRING "Extra compile options for core/sim (the dev preset: -O2 -fno-sanitize=address)")
if(RIMU_SIM_FLAGS)
  separate_arguments(_sim_flags UNIX_COMMAND "${RIMU_SIM_FLAGS}")
  target_compile_options(rimu_sim PRIVATE ${_sim_flags})
endif()
