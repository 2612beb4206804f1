// Built with -mavx2 -ffp-contract=off (core/CMakeLists.txt); see sweep_avx2.hpp. The pair kernel
// is sweep_lanes.hpp's at four lanes; the motion kernel below mirrors Simulation::move_sphere
// with its operands in the same order, so that it gives the scalar loop's bits.
#include "engine/sweep_avx2.hpp"

#include <stdexcept>

#if defined(SHEARBOX_SWEEP_AVX2) && defined(__AVX2__)
#include "engine/sweep_lanes.hpp"

namespace shearbox::sweep_avx2
{
namespace
{
using Lanes = xsimd::batch<double, xsimd::avx2>;
constexpr unsigned width = 4;
static_assert(Lanes::size == width);

/// PFC local damping (simulation.cpp damped): f - alpha |f| where v > 0, f + alpha |f| where
/// v < 0, f where v = 0.
Lanes damped(const Lanes& f, const Lanes& v, const Lanes& alpha)
{
  const Lanes a = alpha * xsimd::abs(f);
  return xsimd::select(v > Lanes(0.0), f - a, xsimd::select(v < Lanes(0.0), f + a, f));
}
} // namespace

bool available()
{
  return __builtin_cpu_supports("avx2");
}

void sum_own_pairs(const Arrays& a, const RollingLinearLaw& law, std::size_t first, std::size_t last)
{
  sum_own_pairs_in_lanes<xsimd::avx2>(a, law, first, last);
}

std::size_t move_spheres(const MotionArrays& m, double dt, double alpha, std::size_t first,
                         std::size_t last)
{
  // Four spheres are twelve consecutive doubles of each Vec3 array, three lanes' worth: the
  // per-sphere factors are spread over them as (a a a b) (b b c c) (c d d d).
  const Lanes step(dt);
  const Lanes damping(alpha);
  std::size_t i = first;
  for (; i + width <= last; i += width)
  {
    const __m256d step_v = Lanes::load_unaligned(m.inv_mass + i) * step;
    const __m256d step_w =
      Lanes(_mm256_set_pd(m.inv_moment[3 * (i + 3)], m.inv_moment[3 * (i + 2)],
                          m.inv_moment[3 * (i + 1)], m.inv_moment[3 * i])) * step;
    const Lanes spread_v[3] = {Lanes(_mm256_permute4x64_pd(step_v, 0x40)),
                               Lanes(_mm256_permute4x64_pd(step_v, 0xA5)),
                               Lanes(_mm256_permute4x64_pd(step_v, 0xFE))};
    const Lanes spread_w[3] = {Lanes(_mm256_permute4x64_pd(step_w, 0x40)),
                               Lanes(_mm256_permute4x64_pd(step_w, 0xA5)),
                               Lanes(_mm256_permute4x64_pd(step_w, 0xFE))};
    for (unsigned q = 0; q < 3; ++q)
    {
      const std::size_t at = 3 * i + width * q;
      const Lanes v_old = Lanes::load_unaligned(m.velocity + at);
      const Lanes v = v_old + damped(Lanes::load_unaligned(m.force + at), v_old, damping) * spread_v[q];
      v.store_unaligned(m.velocity + at);
      const Lanes w_old = Lanes::load_unaligned(m.spin + at);
      const Lanes w = w_old + damped(Lanes::load_unaligned(m.torque + at), w_old, damping) * spread_w[q];
      w.store_unaligned(m.spin + at);
      (Lanes::load_unaligned(m.position + at) + v * step).store_unaligned(m.position + at);
    }
  }
  return i;
}
} // namespace shearbox::sweep_avx2

#else // no AVX2 kernel in this build: the engine keeps its scalar loop

namespace shearbox::sweep_avx2
{
bool available()
{
  return false;
}

void sum_own_pairs(const Arrays&, const RollingLinearLaw&, std::size_t, std::size_t)
{
  throw std::logic_error("sweep_avx2::sum_own_pairs: this build has no AVX2 kernel");
}

std::size_t move_spheres(const MotionArrays&, double, double, std::size_t, std::size_t)
{
  throw std::logic_error("sweep_avx2::move_spheres: this build has no AVX2 kernel");
}
} // namespace shearbox::sweep_avx2
#endif
