# core/: pure computation (Eigen + std only). No I/O, no threads, no host clocks.
#   core/        value types shared by every layer (ImuSample, ReedEdge, Output)
#   core/rm/     the rotation-modulation algorithms (tracker, phase, bias, compensator)
#   core/eval/   the error yardstick of Eq. 3 for evaluating runs
#   core/clock/  device-clock <-> host-clock relation (host-timed reed edges)
#   core/sim/    the simulator's sensor, platform, reed-switch and vehicle models
rimu_add_library(rimu_core ${CMAKE_CURRENT_SOURCE_DIR} Eigen3::Eigen)
rimu_add_library(rimu_rm ${CMAKE_CURRENT_SOURCE_DIR}/rm rimu_core)
rimu_add_library(rimu_eval ${CMAKE_CURRENT_SOURCE_DIR}/eval rimu_core)
rimu_add_library(rimu_clock ${CMAKE_CURRENT_SOURCE_DIR}/clock rimu_core)
add_subdirectory(sim)
