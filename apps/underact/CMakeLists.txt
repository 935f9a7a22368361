find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(underact_cli main.cpp cli_support.cpp model_cmd.cpp closed_form_cmd.cpp control_cmd.cpp stability_cmd.cpp
  design_cmd.cpp sweep_cmd.cpp feasibility_cmd.cpp replay_page.cpp view_cmd.cpp)
set_target_properties(underact_cli PROPERTIES OUTPUT_NAME underact RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(underact_cli PRIVATE underact::underact CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(underact_cli PRIVATE ${UNDERACT_WARNINGS})
install(TARGETS underact_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(underact_cli PRIVATE UNDERACT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts" UNDERACT_INSTALLED_SCRIPTS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/underact/scripts"
  UNDERACT_VIEW_BUNDLE="${UNDERACT_VIEW_BUNDLE}" UNDERACT_INSTALLED_VIEW_BUNDLE="${CMAKE_INSTALL_FULL_DATADIR}/underact/view.js")
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_timeseries.py ${PROJECT_SOURCE_DIR}/scripts/plot_closed_form.py ${PROJECT_SOURCE_DIR}/scripts/plot_fig5.py DESTINATION ${CMAKE_INSTALL_DATADIR}/underact/scripts)
