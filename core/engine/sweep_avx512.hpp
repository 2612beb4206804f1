#pragma once
// The pair kernel of sweep_avx2.hpp at eight lanes, for CPUs with AVX-512 (F and DQ): the same
// arithmetic lane by lane (sweep_lanes.hpp), so the same bits as the scalar loop and the AVX2
// kernel. Its file is built with -mavx512f -mavx512dq -ffp-contract=off; the engine calls it only
// where available() says the CPU runs it. The motion kernel stays AVX2's: it is a small part of a
// step (bench/README.md).
#include "engine/sweep_avx2.hpp"

namespace shearbox::sweep_avx512
{
/// Whether this CPU runs AVX-512 F and DQ and the kernel was built.
[[nodiscard]] bool available();

/// sweep_avx2::sum_own_pairs, eight pairs at a time. Call only where available().
void sum_own_pairs(const sweep_avx2::Arrays& arrays, const sweep_avx2::RollingLinearLaw& law,
                   std::size_t first, std::size_t last);
} // namespace shearbox::sweep_avx512
