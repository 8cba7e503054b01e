# drivers/: Xbus codec, device session, transports, reed-edge sources, USB hotplug.
rimu_add_library(rimu_xbus ${CMAKE_CURRENT_SOURCE_DIR}/xbus rimu_core)
