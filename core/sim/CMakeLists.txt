# core/sim/: the simulator's sensor, platform, reed-switch and vehicle models (pure, seeded).
rimu_add_library(rimu_sim ${CMAKE_CURRENT_SOURCE_DIR} rimu_core)
