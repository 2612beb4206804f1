# shearbox_core: the DEM engine and the direct shear protocol. Eigen + HDF5 + toml++, never Qt/VTK.
file(GLOB_RECURSE SHEARBOX_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB_RECURSE SHEARBOX_CORE_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)

# The engine's digest (sources and the settings that decide its arithmetic), kept in checkpoints.
set(SHEARBOX_DIGEST_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/engine_digest.hpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" SHEARBOX_BUILD_TYPE_UPPER)
get_directory_property(SHEARBOX_COMPILE_OPTIONS COMPILE_OPTIONS)
set(SHEARBOX_HOST_CPU "")
if(SHEARBOX_NATIVE) # -march=native: the code depends on the machine it was built on
  file(STRINGS /proc/cpuinfo SHEARBOX_HOST_CPU REGEX "^model name" LIMIT_COUNT 1)
endif()
set(SHEARBOX_DIGEST_SETTINGS
  "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${SHEARBOX_BUILD_TYPE_UPPER}} ${SHEARBOX_COMPILE_OPTIONS} eigen=${Eigen3_VERSION} native=${SHEARBOX_NATIVE} ${SHEARBOX_HOST_CPU} tsan=${SHEARBOX_TSAN} asan=${SHEARBOX_ASAN}")
# One argument on the command line: no list separators, no quotes.
string(REPLACE ";" " " SHEARBOX_DIGEST_SETTINGS "${SHEARBOX_DIGEST_SETTINGS}")
string(REPLACE "\"" "" SHEARBOX_DIGEST_SETTINGS "${SHEARBOX_DIGEST_SETTINGS}")
add_custom_command(
  OUTPUT ${SHEARBOX_DIGEST_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SHEARBOX_DIGEST_HEADER}
          "-DSETTINGS=${SHEARBOX_DIGEST_SETTINGS}" -P ${PROJECT_SOURCE_DIR}/cmake/engine_digest.cmake
  DEPENDS ${SHEARBOX_CORE_SOURCES} ${SHEARBOX_CORE_HEADERS} ${PROJECT_SOURCE_DIR}/cmake/engine_digest.cmake
  COMMENT "Engine digest for checkpoints")
# The same without the gap diagnosis' own sources (core/gap), which run no simulation: it keys the
# diagnosis' cached signature runs, so a signature is reused only by the engine that made it, and
# a change to the diagnosis alone keeps it.
set(SHEARBOX_SIMULATION_DIGEST_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/simulation_digest.hpp)
add_custom_command(
  OUTPUT ${SHEARBOX_SIMULATION_DIGEST_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SHEARBOX_SIMULATION_DIGEST_HEADER}
          "-DSETTINGS=${SHEARBOX_DIGEST_SETTINGS}" -DMACRO=SHEARBOX_SIMULATION_DIGEST
          "-DEXCLUDE=^core/gap/" -P ${PROJECT_SOURCE_DIR}/cmake/engine_digest.cmake
  DEPENDS ${SHEARBOX_CORE_SOURCES} ${SHEARBOX_CORE_HEADERS} ${PROJECT_SOURCE_DIR}/cmake/engine_digest.cmake
  COMMENT "Simulation digest for the gap diagnosis' signature cache")

add_library(shearbox_core STATIC ${SHEARBOX_CORE_SOURCES} ${SHEARBOX_DIGEST_HEADER}
  ${SHEARBOX_SIMULATION_DIGEST_HEADER})
target_include_directories(shearbox_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(shearbox_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(shearbox_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(shearbox_core
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
  PRIVATE PkgConfig::TOMLPLUSPLUS ${HDF5_CXX_LIBRARIES} ${HDF5_C_LIBRARIES})
target_compile_options(shearbox_core PRIVATE ${SHEARBOX_WARNINGS})

# The vector kernels (engine/sweep_avx2.hpp, engine/sweep_avx512.hpp): each in one file built
# for its instructions, without fused multiply-add so that it computes what the scalar loops do
# bit for bit; the engine calls each only on a CPU that has its instructions. Without xsimd or
# off x86-64 the engine keeps the scalar loops.
find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
if(XSIMD_INCLUDE_DIR AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/engine/sweep_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-ffp-contract=off"
    COMPILE_DEFINITIONS SHEARBOX_SWEEP_AVX2)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/engine/sweep_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-ffp-contract=off;-Wno-maybe-uninitialized"
    COMPILE_DEFINITIONS SHEARBOX_SWEEP_AVX512) # GCC 12 mistakes its own _mm512_undefined_pd for a bug
  if(NOT XSIMD_INCLUDE_DIR STREQUAL "/usr/include") # a -I /usr/include breaks the C++ headers
    set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/engine/sweep_avx2.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/engine/sweep_avx512.cpp APPEND PROPERTY
      INCLUDE_DIRECTORIES ${XSIMD_INCLUDE_DIR})
  endif()
  message(STATUS "Vector kernels: AVX2 and AVX-512 (xsimd in ${XSIMD_INCLUDE_DIR})")
else()
  message(STATUS "Vector kernels: off (needs x86-64 and xsimd, Debian libxsimd-dev)")
endif()
target_compile_definitions(shearbox_core PUBLIC SHEARBOX_VERSION="${PROJECT_VERSION}"
  SHEARBOX_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
