# tests/ui/: QtTest programs driving the real DesignDocument and widgets on the offscreen platform.
# Every tests/ui/tst_*.cpp is one test program (ui.tst_name under CTest).
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)

function(waterbed_ui_test name)
  add_executable(${name} ${name}.cpp)
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE waterbed_ui Qt6::Test)
  # tests/full_disk.h and tests/test_util.h
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  add_test(NAME ui.${name} COMMAND ${name})
  set_tests_properties(ui.${name} PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen TIMEOUT 300)
  # Tests that run the real executable use WATERBED_EXE.
  add_dependencies(${name} waterbed)
  target_compile_definitions(${name} PRIVATE WATERBED_EXE="$<TARGET_FILE:waterbed>"
                                             WATERBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

file(GLOB WATERBED_UI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tst_*.cpp)
if(WATERBED_UI_EXCLUDE)
  list(FILTER WATERBED_UI_TESTS EXCLUDE REGEX "${WATERBED_UI_EXCLUDE}")
endif()
foreach(src ${WATERBED_UI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  waterbed_ui_test(${name})
endforeach()

# The layout test (issue 12 item 5) runs on a 1600x1000 offscreen screen (Qt's offscreen
# platform reads its screens from a JSON file), once at scale 1 and once at QT_SCALE_FACTOR=2.
if(TARGET tst_window_layout)
  set(WATERBED_OFFSCREEN_SCREEN ${CMAKE_CURRENT_BINARY_DIR}/offscreen-1600x1000.json)
  file(WRITE ${WATERBED_OFFSCREEN_SCREEN}
       "{ \"windowFrameMargins\": true, \"screens\": [ { \"name\": \"screen\", \"x\": 0, \"y\": 0, "
       "\"width\": 1600, \"height\": 1000, \"logicalDpi\": 96, \"logicalBaseDpi\": 96, "
       "\"dpr\": 1 } ] }\n")
  set_tests_properties(ui.tst_window_layout PROPERTIES ENVIRONMENT
                       "QT_QPA_PLATFORM=offscreen:configfile=${WATERBED_OFFSCREEN_SCREEN}")
  add_test(NAME ui.tst_window_layout.scale2 COMMAND tst_window_layout)
  set_tests_properties(ui.tst_window_layout.scale2 PROPERTIES TIMEOUT 300 ENVIRONMENT
                       "QT_QPA_PLATFORM=offscreen:configfile=${WATERBED_OFFSCREEN_SCREEN};QT_SCALE_FACTOR=2")
endif()
