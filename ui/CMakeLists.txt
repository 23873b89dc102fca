# ui/: Qt models (DesignDocument, undo commands) and widgets (MainWindow, design panel, plots)
# over core/. Linked by the `waterbed` executable; nothing below depends on it.
add_library(waterbed_ui STATIC
  design_document.cpp
  edit_command.cpp
  plot_helper.cpp
  design_panel.cpp
  plots_widget.cpp
  main_window.cpp
  render.cpp
)
set_target_properties(waterbed_ui PROPERTIES AUTOMOC ON)
target_include_directories(waterbed_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# waterbed_appcore (app/) is the Qt Core I/O layer: project files and coefficient export.
target_link_libraries(waterbed_ui PUBLIC waterbed_core waterbed_sim waterbed_appcore Qt6::Widgets
                      Qt6::Charts Qt6::Svg)
