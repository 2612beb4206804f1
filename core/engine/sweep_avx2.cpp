// Built with -mavx2 -ffp-contract=off (core/CMakeLists.txt); see sweep_avx2.hpp. Each
// expression below mirrors one of the scalar code (simulation.cpp sum_own_pairs and
// move_sphere, contact/*.hpp) with its operands in the same order: IEEE arithmetic in a lane is
// the scalar arithmetic, so the same order gives the same bits. Where the scalar code branches,
// the lanes compute what the branch would and keep it where the branch is taken (select).
#include "engine/sweep_avx2.hpp"

#include <stdexcept>

#if defined(SHEARBOX_SWEEP_AVX2) && defined(__AVX2__)
#include <immintrin.h>
#include <xsimd/xsimd.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

namespace shearbox::sweep_avx2
{
namespace
{
using Lanes = xsimd::batch<double, xsimd::avx2>;
using Mask = xsimd::batch_bool<double, xsimd::avx2>;
constexpr unsigned width = 4;
static_assert(Lanes::size == width);

/// Four three-vectors, one per lane.
struct V
{
  Lanes x, y, z;
};

V operator+(const V& a, const V& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V operator-(const V& a, const V& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V operator-(const V& a) { return {-a.x, -a.y, -a.z}; }
V operator*(const Lanes& s, const V& a) { return {s * a.x, s * a.y, s * a.z}; }
V operator/(const V& a, const Lanes& s) { return {a.x / s, a.y / s, a.z / s}; }
/// Eigen's dot and squaredNorm of a Vector3d sum left to right.
Lanes dot(const V& a, const V& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
/// Eigen's cross product, term for term.
V cross(const V& l, const V& r)
{
  return {l.y * r.z - l.z * r.y, l.z * r.x - l.x * r.z, l.x * r.y - l.y * r.x};
}
V select(const Mask& m, const V& a, const V& b)
{
  return {xsimd::select(m, a.x, b.x), xsimd::select(m, a.y, b.y), xsimd::select(m, a.z, b.z)};
}

/// base[stride * index[l] + offset] in lane l.
Lanes gather(const double* base, const std::uint32_t* index, unsigned stride, unsigned offset)
{
  auto at = [&](unsigned l) { return base[std::size_t(stride) * index[l] + offset]; };
  return Lanes(_mm256_set_pd(at(3), at(2), at(1), at(0)));
}

/// Rows r0..r3 of a 4 x 4 block as its columns c0..c3 (and back: the transpose is its own inverse).
void transpose(__m256d r0, __m256d r1, __m256d r2, __m256d r3, Lanes* c)
{
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1); // r0[0] r1[0] r0[2] r1[2]
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1); // r0[1] r1[1] r0[3] r1[3]
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);
  c[0] = Lanes(_mm256_permute2f128_pd(t0, t2, 0x20));
  c[1] = Lanes(_mm256_permute2f128_pd(t1, t3, 0x20));
  c[2] = Lanes(_mm256_permute2f128_pd(t0, t2, 0x31));
  c[3] = Lanes(_mm256_permute2f128_pd(t1, t3, 0x31));
}

/// The Vec3 base[index[l]] (3 doubles each) in lane l: each read whole (a masked load, which
/// cannot read past the array's end), then transposed.
V gather3(const double* base, const std::uint32_t* index)
{
  const __m256i first_three = _mm256_set_epi64x(0, -1, -1, -1);
  auto row = [&](unsigned l)
  { return _mm256_maskload_pd(base + 3 * std::size_t(index[l]), first_three); };
  Lanes c[4];
  transpose(row(0), row(1), row(2), row(3), c);
  return {c[0], c[1], c[2]};
}

/// Four consecutive records of 7 doubles (a ContactHistory, a pair result) as 7 lanes each:
/// field k of record l in lane l of c[k]. Loads doubles 0-3 and 3-6 of each record.
void load_records(const double* base, Lanes* c)
{
  Lanes high[4];
  transpose(_mm256_loadu_pd(base), _mm256_loadu_pd(base + 7), _mm256_loadu_pd(base + 14),
            _mm256_loadu_pd(base + 21), c);
  transpose(_mm256_loadu_pd(base + 3), _mm256_loadu_pd(base + 10), _mm256_loadu_pd(base + 17),
            _mm256_loadu_pd(base + 24), high);
  c[4] = high[1];
  c[5] = high[2];
  c[6] = high[3];
}

/// The inverse of load_records (double 3 of each record is written twice, with the same value).
void store_records(double* base, const Lanes* c)
{
  Lanes rows[4];
  transpose(c[0], c[1], c[2], c[3], rows);
  Lanes high_rows[4];
  transpose(c[3], c[4], c[5], c[6], high_rows);
  for (unsigned l = 0; l < width; ++l)
  {
    rows[l].store_unaligned(base + 7 * l);
    high_rows[l].store_unaligned(base + 7 * l + 3);
  }
}

/// TangentialCoulomb::rotate_into_plane.
void rotate_into_plane(const V& n, V& v)
{
  const Lanes before2 = dot(v, v);
  const Lanes off_plane = dot(v, n);
  v = v - off_plane * n;
  const Lanes removed2 = off_plane * off_plane;
  Mask restore = removed2 > Lanes(1e-10) * before2;
  if (!xsimd::any(restore))
    return;
  const Lanes after2 = before2 - removed2;
  restore = restore & (after2 > Lanes(0.0));
  v = select(restore, xsimd::sqrt(before2 / after2) * v, v);
}

/// cos and sin of TangentialCoulomb::turn_about_normal's angle (the series below a milliradian);
/// lanes outside `live` may hold anything. The shear spring and the rolling moment turn by the
/// same angle: computed once, the same bits serve both.
struct Turn
{
  Lanes angle, c, s;
};

Turn turn_of(const Lanes& angle, const Mask& live)
{
  const Lanes a2 = angle * angle;
  const Lanes one(1.0);
  Turn t{angle, one - Lanes(0.5) * a2 * (one - a2 / Lanes(12.0)),
         angle * (one - a2 / Lanes(6.0) * (one - a2 / Lanes(20.0)))};
  const Mask large = live & !(a2 < Lanes(1e-6));
  if (xsimd::any(large)) // a turn of more than a milliradian in one step: the library's cos, sin
  {
    alignas(32) double angles[width], cs[width], ss[width];
    alignas(32) bool is_large[width];
    angle.store_aligned(angles);
    t.c.store_aligned(cs);
    t.s.store_aligned(ss);
    large.store_aligned(is_large);
    for (unsigned l = 0; l < width; ++l)
      if (is_large[l])
      {
        cs[l] = std::cos(angles[l]);
        ss[l] = std::sin(angles[l]);
      }
    t.c = Lanes::load_aligned(cs);
    t.s = Lanes::load_aligned(ss);
  }
  return t;
}

/// TangentialCoulomb::turn_about_normal: v cos a + n x v sin a, v itself where a = 0.
void turn_about_normal(const V& n, const Turn& t, V& v)
{
  v = select(t.angle == Lanes(0.0), v, t.c * v + t.s * cross(n, v));
}

/// The Coulomb-type limit of TangentialCoulomb::update and RollingLinear::update.
void limit_magnitude(const Lanes& limit, V& v)
{
  const Lanes magnitude2 = dot(v, v);
  const Mask over = magnitude2 > limit * limit;
  if (xsimd::any(over))
    v = select(over, (limit / xsimd::sqrt(magnitude2)) * v, v);
}

void store(const V& v, double* x, double* y, double* z)
{
  v.x.store_aligned(x);
  v.y.store_aligned(y);
  v.z.store_aligned(z);
}
} // namespace

bool available()
{
  return __builtin_cpu_supports("avx2");
}

// Flattened: the helpers above pass their lanes in registers only when inlined.
[[gnu::flatten]] void sum_own_pairs(const Arrays& a, const RollingLinearLaw& law,
                                    std::size_t first, std::size_t last)
{
  const std::uint32_t p0 = a.begin[first];
  const std::uint32_t p1 = a.begin[last];
  if (p1 - p0 > max_block_pairs) // the caller's error; a throw here would hang the other threads
  {
    std::fputs("sweep_avx2::sum_own_pairs: a block of more than max_block_pairs pairs\n", stderr);
    std::abort();
  }
  // Each pair's side of its owner, by pair, summed per owner at the end in list order.
  alignas(32) double own[6][max_block_pairs + width];
  const Lanes zero(0.0);
  const Lanes half(0.5);
  const Lanes dt(law.dt);
  std::size_t owner = first;
  for (std::uint32_t g = p0; g < p1; g += width)
  {
    std::uint32_t pair[width], i_of[width], j_of[width];
    for (unsigned l = 0; l < width; ++l)
    {
      pair[l] = g + l < p1 ? g + l : p1 - 1; // the last group's spare lanes repeat its last pair
      while (a.begin[owner + 1] <= pair[l])
        ++owner;
      i_of[l] = std::uint32_t(owner);
      j_of[l] = a.other[pair[l]];
    }
    const Mask active = Lanes(_mm256_set_pd(3.0, 2.0, 1.0, 0.0)) < Lanes(double(p1 - g));

    // Geometry (sum_own_pairs).
    const V d = gather3(a.position, i_of) - gather3(a.position, j_of);
    const Lanes ri = gather(a.radius, i_of, 1, 0);
    const Lanes rj = gather(a.radius, j_of, 1, 0);
    const Lanes rsum = ri + rj;
    const Lanes dist2 = dot(d, d);
    const Mask live = active & !(dist2 >= rsum * rsum);
    alignas(32) bool is_live[width];
    live.store_aligned(is_live);
    if (xsimd::any(live))
    {
      const Lanes dist = xsimd::sqrt(dist2);
      const V n = d / dist;
      const Lanes overlap = rsum - dist;
      const V arm_i = (-(ri - half * overlap)) * n;
      const V arm_j = (rj - half * overlap) * n;
      const V wi = gather3(a.spin, i_of);
      const V wj = gather3(a.spin, j_of);
      const V relative_velocity = ((gather3(a.velocity, i_of) + cross(wi, arm_i)) -
                                   gather3(a.velocity, j_of)) - cross(wj, arm_j);
      const V relative_spin = wi - wj;
      const Lanes twist_spin = half * dot(wi + wj, n);
      const Lanes inv_rsum = Lanes(1.0) / rsum;
      const Lanes effective_radius = ri * rj * inv_rsum;
      const Lanes r = xsimd::min(ri, rj);
      const Lanes kn = Lanes(std::numbers::pi) * r * r * Lanes(law.emod) * inv_rsum;
      const Lanes ks = kn / Lanes(law.stiffness_ratio);

      // The law (evaluate_contact with NormalLinear, NoDamping, TangentialCoulomb, RollingLinear).
      const Lanes normal_force = xsimd::select(overlap > zero, kn * overlap, zero);
      const Lanes normal_speed = dot(relative_velocity, n);
      const V tangential_velocity = relative_velocity - normal_speed * n;
      const Turn turn = turn_of(twist_spin * dt, live);
      // A full group's four pairs are consecutive: their records are read and written whole.
      const bool full = p1 - g >= width;
      Lanes history[7];
      if (full)
        load_records(a.history + 7 * std::size_t(g), history);
      else
        for (unsigned k = 0; k < 6; ++k)
          history[k] = gather(a.history, pair, 7, k);
      V shear{history[0], history[1], history[2]};
      rotate_into_plane(n, shear);
      turn_about_normal(n, turn, shear);
      shear = shear - (ks * dt) * tangential_velocity;
      limit_magnitude(Lanes(law.friction) * normal_force, shear);
      V moment{history[3], history[4], history[5]};
      rotate_into_plane(n, moment);
      turn_about_normal(n, turn, moment);
      const V bend_rate = relative_spin - dot(relative_spin, n) * n;
      moment = moment - (ks * effective_radius * effective_radius * dt) * bend_rate;
      limit_magnitude(Lanes(law.rolling_friction) * effective_radius * normal_force, moment);
      const V no_dashpot{zero, zero, zero}; // the law adds its zero dashpots: +0 turns -0 to +0
      const V force = normal_force * n + no_dashpot + shear + no_dashpot;

      const V torque_i = cross(arm_i, force) + moment;
      const V torque_j = cross(arm_j, -force) - moment;
      store(select(live, force, V{zero, zero, zero}), &own[0][g - p0], &own[1][g - p0],
            &own[2][g - p0]);
      store(select(live, torque_i, V{zero, zero, zero}), &own[3][g - p0], &own[4][g - p0],
            &own[5][g - p0]);
      if (full)
      {
        // A pair apart gets zeros, which it holds already unless it has just come apart: a
        // pair apart has zero history and result (contact_store.hpp, PairResult), and the
        // capillary slot is zero without cohesion.
        const Lanes history_out[7] = {
          xsimd::select(live, shear.x, zero),  xsimd::select(live, shear.y, zero),
          xsimd::select(live, shear.z, zero),  xsimd::select(live, moment.x, zero),
          xsimd::select(live, moment.y, zero), xsimd::select(live, moment.z, zero),
          xsimd::select(live, history[6], zero)};
        const Lanes result_out[7] = {
          xsimd::select(live, force.x, zero),    xsimd::select(live, force.y, zero),
          xsimd::select(live, force.z, zero),    xsimd::select(live, torque_j.x, zero),
          xsimd::select(live, torque_j.y, zero), xsimd::select(live, torque_j.z, zero),
          xsimd::select(live, normal_force, zero)};
        store_records(a.history + 7 * std::size_t(g), history_out);
        store_records(a.results + 7 * std::size_t(g), result_out);
        for (unsigned l = 0; l < width; ++l)
          a.touching[g + l] = is_live[l];
        continue;
      }
      alignas(32) double out[13][width];
      store(shear, out[0], out[1], out[2]);
      store(moment, out[3], out[4], out[5]);
      store(force, out[6], out[7], out[8]);
      store(torque_j, out[9], out[10], out[11]);
      normal_force.store_aligned(out[12]);
      for (unsigned l = 0; l < width; ++l)
        if (is_live[l])
        {
          const std::uint32_t p = pair[l];
          a.touching[p] = 1;
          double* h = a.history + 7 * std::size_t(p);
          double* res = a.results + 7 * std::size_t(p);
          for (unsigned k = 0; k < 6; ++k)
            h[k] = out[k][l];
          for (unsigned k = 0; k < 7; ++k)
            res[k] = out[6 + k][l];
        }
    }
    else
      for (unsigned k = 0; k < 6; ++k)
        zero.store_aligned(&own[k][g - p0]);
    // A pair that has just come apart forgets its history and hands nothing on.
    for (unsigned l = 0; l < width; ++l)
      if (g + l < p1 && !is_live[l] && a.touching[pair[l]])
      {
        const std::uint32_t p = pair[l];
        a.touching[p] = 0;
        for (unsigned k = 0; k < 7; ++k)
        {
          a.history[7 * std::size_t(p) + k] = 0.0;
          a.results[7 * std::size_t(p) + k] = 0.0;
        }
      }
  }
  for (std::size_t k = first; k < last; ++k)
  {
    double sum[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (std::uint32_t q = a.begin[k] - p0; q < a.begin[k + 1] - p0; ++q)
      for (unsigned c = 0; c < 6; ++c)
        sum[c] += own[c][q];
    for (unsigned c = 0; c < 3; ++c)
    {
      a.force[3 * k + c] = sum[c];
      a.torque[3 * k + c] = sum[3 + c];
    }
  }
}

namespace
{
/// PFC local damping (simulation.cpp damped): f - alpha |f| where v > 0, f + alpha |f| where
/// v < 0, f where v = 0.
Lanes damped(const Lanes& f, const Lanes& v, const Lanes& alpha)
{
  const Lanes a = alpha * xsimd::abs(f);
  return xsimd::select(v > Lanes(0.0), f - a, xsimd::select(v < Lanes(0.0), f + a, f));
}

} // namespace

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
