# app/: the `waterbed` executable and nothing else: main.cpp, the CLI subcommands (cmd_*.cpp),
# their shared option handling (cli_common) and the command registry (command). Everything it
# uses lives below it (io/, ui/, core/); nothing links app/.
#
# The cmd_*.cpp files register their commands through static CommandRegistrar objects; nothing
# references those objects, so they are compiled into the executable itself (from a static
# library the linker would drop them). The icon is compiled in for the same reason.
file(GLOB WATERBED_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(waterbed main.cpp command.cpp cli_common.cpp loop_options.cpp requirements_json.cpp ${WATERBED_COMMAND_SOURCES}
               ${CMAKE_SOURCE_DIR}/resources/resources.qrc)
set_target_properties(waterbed PROPERTIES AUTORCC ON)
target_include_directories(waterbed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(waterbed PRIVATE waterbed_io waterbed_ui waterbed_sim waterbed_core)
install(TARGETS waterbed RUNTIME DESTINATION bin)
