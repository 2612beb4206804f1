// Built with -mavx512f -mavx512dq -ffp-contract=off (core/CMakeLists.txt); see sweep_avx512.hpp.
#include "engine/sweep_avx512.hpp"

#include <stdexcept>

#if defined(SHEARBOX_SWEEP_AVX512) && defined(__AVX512F__) && defined(__AVX512DQ__)
#include "engine/sweep_lanes.hpp"

namespace shearbox::sweep_avx512
{
static_assert(xsimd::batch<double, xsimd::avx512f>::size == 8);

bool available()
{
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
}

void sum_own_pairs(const sweep_avx2::Arrays& a, const sweep_avx2::RollingLinearLaw& law, std::size_t first,
                   std::size_t last)
{
  sweep_avx2::sum_own_pairs_in_lanes<xsimd::avx512f>(a, law, first, last);
}
} // namespace shearbox::sweep_avx512

#else // no AVX-512 kernel in this build: the engine keeps the AVX2 one

namespace shearbox::sweep_avx512
{
bool available()
{
  return false;
}

void sum_own_pairs(const sweep_avx2::Arrays&, const sweep_avx2::RollingLinearLaw&, std::size_t, std::size_t)
{
  throw std::logic_error("sweep_avx512::sum_own_pairs: this build has no AVX-512 kernel");
}
} // namespace shearbox::sweep_avx512
#endif
