# shearbox_core: the DEM engine and the direct shear protocol. Eigen + HDF5 + toml++, never Qt/VTK.
file(GLOB_RECURSE SHEARBOX_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(shearbox_core STATIC ${SHEARBOX_CORE_SOURCES})
target_include_directories(shearbox_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(shearbox_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(shearbox_core
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
  PRIVATE PkgConfig::TOMLPLUSPLUS ${HDF5_CXX_LIBRARIES} ${HDF5_C_LIBRARIES})
target_compile_options(shearbox_core PRIVATE ${SHEARBOX_WARNINGS})
target_compile_definitions(shearbox_core PUBLIC SHEARBOX_VERSION="${PROJECT_VERSION}"
  SHEARBOX_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
