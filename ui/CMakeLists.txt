# shearbox_scene: snapshot -> VTK scene (particles, force chains, displacement vectors, box, curves),
# shared by the desktop app and the headless figure export. VTK only, never Qt.
file(GLOB SHEARBOX_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
add_library(shearbox_scene STATIC ${SHEARBOX_SCENE_SOURCES})
target_include_directories(shearbox_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearbox_scene PUBLIC shearbox_core ${VTK_LIBRARIES})
target_compile_options(shearbox_scene PRIVATE ${SHEARBOX_WARNINGS})

# shearbox_figure: headless rendering through an OSMesa context, PNG figures, ParaView export.
file(GLOB SHEARBOX_FIGURE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/headless/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/figure/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/paraview/*.cpp)
add_library(shearbox_figure STATIC ${SHEARBOX_FIGURE_SOURCES})
# OSMesa comes first so that VTK's direct GL calls bind to it (see app/osmesa_gl_hooks.cpp).
target_link_libraries(shearbox_figure PUBLIC PkgConfig::OSMESA shearbox_scene ZLIB::ZLIB)
target_compile_options(shearbox_figure PRIVATE ${SHEARBOX_WARNINGS})

vtk_module_autoinit(TARGETS shearbox_scene shearbox_figure MODULES ${VTK_LIBRARIES})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
