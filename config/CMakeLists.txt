# config/: schema, defaults and validation (JSON-pointer errors) for every options struct.
rimu_add_library(rimu_config ${CMAKE_CURRENT_SOURCE_DIR} rimu_core rimu_rm rimu_sim rimu_xbus rimu_transport rimu_session rimu_reed rimu_net rimu_hotplug nlohmann_json::nlohmann_json
  CLI11::CLI11)  # cli_app: the programs' shared command-line setup
