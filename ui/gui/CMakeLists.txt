# shearbox_gui: the Qt 5 desktop app (main window, live 3D view and curves, parameter form,
# replay) over shearbox_scene; the simulation runs on a worker thread (SimulationController).
file(GLOB SHEARBOX_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(shearbox_gui STATIC ${SHEARBOX_GUI_SOURCES})
set_target_properties(shearbox_gui PROPERTIES AUTOMOC ON)
target_include_directories(shearbox_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shearbox_gui PUBLIC shearbox_scene Qt5::Widgets Qt5::OpenGL ${VTK_LIBRARIES})
target_compile_options(shearbox_gui PRIVATE ${SHEARBOX_WARNINGS})
vtk_module_autoinit(TARGETS shearbox_gui MODULES ${VTK_LIBRARIES})
