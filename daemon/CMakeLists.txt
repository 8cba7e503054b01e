# daemon/: pipeline wiring, publisher, subscriptions, recorder, service plumbing, rimud.
#   daemon/service/  sd_notify, signals, scheduling (SCHED_FIFO, affinity, mlockall)
rimu_add_library(rimu_service ${CMAKE_CURRENT_SOURCE_DIR}/service spdlog::spdlog Threads::Threads)
rimu_add_library(rimu_daemon ${CMAKE_CURRENT_SOURCE_DIR} rimu_core rimu_rm rimu_eval rimu_xbus rimu_config rimu_service spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
add_executable(rimud main/rimud.cpp)
target_link_libraries(rimud PRIVATE rimu_daemon rimu_warnings)
install(TARGETS rimud RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
