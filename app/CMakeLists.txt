# app/: the `waterbed` executable (the CLI and the design window of ui/) and its Qt-side I/O.
#
# waterbed_appcore holds everything the tests link against. The cmd_*.cpp files register their
# commands through static CommandRegistrar objects; nothing references those objects, so they
# must be compiled into the executable itself: from a static library the linker would drop them.
add_library(waterbed_appcore STATIC
  command.cpp
  cli_common.cpp
  project_io.cpp
  export.cpp
)
target_include_directories(waterbed_appcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(waterbed_appcore PUBLIC waterbed_core waterbed_sim Qt6::Core)
target_compile_definitions(waterbed_appcore PUBLIC WATERBED_VERSION="${PROJECT_VERSION}")

file(GLOB WATERBED_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# The icon is compiled into the executable itself: from a static library the resource would be
# dropped (nothing references its initializer).
add_executable(waterbed main.cpp ${WATERBED_COMMAND_SOURCES}
               ${CMAKE_SOURCE_DIR}/resources/resources.qrc)
set_target_properties(waterbed PROPERTIES AUTORCC ON)
target_link_libraries(waterbed PRIVATE waterbed_appcore waterbed_ui)
install(TARGETS waterbed RUNTIME DESTINATION bin)
target_link_libraries(waterbed PRIVATE waterbed_sim)
