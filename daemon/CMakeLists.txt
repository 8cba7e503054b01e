# daemon/: pipeline wiring, publisher, subscriptions, recorder, service plumbing, rimud.
#   daemon/service/   sd_notify, signals, scheduling (SCHED_FIFO, affinity, mlockall)
#   daemon/pipeline/  the Pipeline and its stages (input, core, output), one thread; built into rimu_daemon
#   daemon/publish/   the UDP control socket, subscriptions, fan-out to subscribers/destinations
#   daemon/record/    raw input bytes into rotating files (its own thread, fed through a lock-free queue)
#   daemon/metrics/   publish.metrics: the Prometheus page of `status` and its HTTP responder
rimu_add_library(rimu_service ${CMAKE_CURRENT_SOURCE_DIR}/service spdlog::spdlog Threads::Threads)
rimu_add_library(rimu_publish ${CMAKE_CURRENT_SOURCE_DIR}/publish rimu_config rimu_net PkgConfig::SODIUM Boost::boost spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
rimu_add_library(rimu_record ${CMAKE_CURRENT_SOURCE_DIR}/record rimu_core Boost::boost spdlog::spdlog fmt::fmt Threads::Threads)
rimu_add_library(rimu_metrics ${CMAKE_CURRENT_SOURCE_DIR}/metrics rimu_rm rimu_publish Boost::boost spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
rimu_add_library(rimu_daemon ${CMAKE_CURRENT_SOURCE_DIR} rimu_core rimu_rm rimu_clock rimu_eval rimu_xbus rimu_config rimu_service
  rimu_publish rimu_record rimu_metrics rimu_transport rimu_hotplug rimu_reed rimu_session
  spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
# The pipeline's stages call the output stage's formatting and MessageSink (daemon/), so they
# are one library with it.
file(GLOB _rimu_pipeline_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp)
target_sources(rimu_daemon PRIVATE ${_rimu_pipeline_src})
add_executable(rimud main/rimud.cpp)
target_link_libraries(rimud PRIVATE rimu_daemon CLI11::CLI11 rimu_warnings)
install(TARGETS rimud RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
