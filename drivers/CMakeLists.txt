# drivers/: Xbus codec, device session, transports, reed-edge sources, USB hotplug, address texts.
rimu_add_library(rimu_net ${CMAKE_CURRENT_SOURCE_DIR}/net Boost::boost)
rimu_add_library(rimu_xbus ${CMAKE_CURRENT_SOURCE_DIR}/xbus rimu_core)
rimu_add_library(rimu_transport ${CMAKE_CURRENT_SOURCE_DIR}/transport rimu_core rimu_xbus Boost::boost spdlog::spdlog Threads::Threads)
rimu_add_library(rimu_reed ${CMAKE_CURRENT_SOURCE_DIR}/reed rimu_core rimu_clock spdlog::spdlog Threads::Threads)
rimu_add_library(rimu_hotplug ${CMAKE_CURRENT_SOURCE_DIR}/hotplug PkgConfig::LIBUSB spdlog::spdlog Threads::Threads)
rimu_add_library(rimu_session ${CMAKE_CURRENT_SOURCE_DIR}/session rimu_xbus rimu_transport spdlog::spdlog)
