cmake_minimum_required(VERSION 3.25)
project(shearbox VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHEARBOX_BUILD_TESTS "Build the test suite" ON)
option(SHEARBOX_NATIVE "Tune for the build machine (-march=native)" OFF)
option(SHEARBOX_TSAN "Build with ThreadSanitizer" OFF)
option(SHEARBOX_ASAN "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHEARBOX_BUILD_UI "Build the figure export (VTK, OSMesa) and the desktop app (Qt)" ON)

# Our own code compiles without warnings; third-party headers are included as system headers.
set(SHEARBOX_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(SHEARBOX_NATIVE)
  add_compile_options(-march=native)
endif()
if(SHEARBOX_TSAN)
  add_compile_options(-fsanitize=thread -g -O1)
  add_link_options(-fsanitize=thread)
endif()
if(SHEARBOX_ASAN)
  # Any undefined behaviour stops the run, so a test cannot pass over it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(MPI COMPONENTS CXX) # optional: `shearbox study` over MPI ranks

if(SHEARBOX_BUILD_UI)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonColor FiltersSources FiltersCore FiltersGeneral
    RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingContext2D
    RenderingContextOpenGL2 ChartsCore ViewsContext2D InteractionStyle GUISupportQt IOImage IOXML IOExportGL2PS RenderingGL2PSOpenGL2)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  find_package(ZLIB REQUIRED)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL Test)
endif()

add_subdirectory(core)
if(SHEARBOX_BUILD_UI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
add_subdirectory(bench)

if(SHEARBOX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
