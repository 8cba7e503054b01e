# tools/: rimu-sim (simulated rotating MTi-1) and rimuctl (client, decode, eval, plot).
# rimu_cli: what only their command lines use (strict number options); the CLI11 setup they
# share with rimud is config/cli_app.
rimu_add_library(rimu_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli CLI11::CLI11)

file(GLOB _sim_src CONFIGURE_DEPENDS rimu-sim/*.cpp)
if(_sim_src)
  add_executable(rimu-sim ${_sim_src})
  target_link_libraries(rimu-sim PRIVATE rimu_cli rimu_sim rimu_xbus rimu_transport rimu_config rimu_warnings)
  install(TARGETS rimu-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

file(GLOB _ctl_src CONFIGURE_DEPENDS rimuctl/*.cpp)
add_executable(rimuctl ${_ctl_src})
target_link_libraries(rimuctl PRIVATE rimu_cli rimu_daemon rimu_eval rimu_xbus rimu_config nlohmann_json::nlohmann_json rimu_warnings)
install(TARGETS rimuctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The dev preset's -O1 (RIMU_CORE_FLAGS) for the tools too: the tests run rimu-sim and
# rimuctl eval on every drive, and at -O0 their JSON (a 15 MB truth file per drive) costs
# most of the suite's time under the sanitizers.
if(RIMU_CORE_FLAGS)
  separate_arguments(_tool_flags UNIX_COMMAND "${RIMU_CORE_FLAGS}")
  foreach(_tool rimu_cli rimuctl rimu-sim)
    if(TARGET ${_tool})
      target_compile_options(${_tool} PRIVATE ${_tool_flags})
    endif()
  endforeach()
endif()
# The plot script of `rimuctl eval --plot`: installed to share/rimu, and copied to the same
# place relative to the build tree's bin/, so rimuctl finds it beside itself in both
# (RIMU_PLOT_SCRIPT overrides; tools/rimuctl/eval_plot.hpp).
file(RELATIVE_PATH _data_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/rimu)
target_compile_definitions(rimuctl PRIVATE RIMU_DATA_FROM_BIN="${_data_from_bin}")
configure_file(rimuctl/plot_eval.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${_data_from_bin}/plot_eval.py COPYONLY)
install(PROGRAMS rimuctl/plot_eval.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rimu)
