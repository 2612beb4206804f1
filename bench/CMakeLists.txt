# Micro-benchmarks behind layout decisions (bench/README.md says how to run and read them).
foreach(variant IN ITEMS generic native)
  set(target shearbox_layout_bench)
  if(variant STREQUAL "native")
    set(target shearbox_layout_bench_native)
  endif()
  add_executable(${target} layout/layout_bench.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/core)
  target_link_libraries(${target} PRIVATE Eigen3::Eigen CLI11::CLI11 fmt::fmt)
  target_compile_options(${target} PRIVATE ${SHEARBOX_WARNINGS})
  if(variant STREQUAL "native")
    # What the kernels gain from the host's vector units (AVX2 gathers); no fused multiply-adds,
    # so both layouts still do the same arithmetic and --check can compare them bit for bit.
    target_compile_options(${target} PRIVATE -march=native -ffp-contract=off)
  endif()
endforeach()
