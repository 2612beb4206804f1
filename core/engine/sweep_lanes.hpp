#pragma once
// The pair kernel of sweep_avx2.hpp written once for any number of lanes: four doubles in AVX2,
// eight in AVX-512. Included only by the files built for one instruction set (sweep_avx2.cpp,
// sweep_avx512.cpp), each with -ffp-contract=off. Everything here has internal linkage (the
// unnamed namespace), so each of those files compiles its own copy for its own instructions and
// the linker can never hand one CPU's code to a caller on another (tests/sweep_avx2_object_test.sh).
//
// Each expression mirrors one of the scalar code (simulation.cpp sum_own_pairs, contact/*.hpp)
// with its operands in the same order: IEEE arithmetic in a lane is the scalar arithmetic, so the
// same order gives the same bits, whatever the width. Where the scalar code branches, the lanes
// compute what the branch would and keep it where the branch is taken (select).
#include "engine/sweep_avx2.hpp"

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
// --- Four lanes of memory (AVX2), the building block of every width ---

/// Rows r0..r3 of a 4 x 4 block as its columns c0..c3 (and back: the transpose is its own inverse).
void transpose4(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d* c)
{
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1); // r0[0] r1[0] r0[2] r1[2]
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1); // r0[1] r1[1] r0[3] r1[3]
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);
  c[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  c[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  c[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  c[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/// base[stride * index[l] + offset] in lane l of four.
__m256d gather4(const double* base, const std::uint32_t* index, unsigned stride, unsigned offset)
{
  auto at = [&](unsigned l) { return base[std::size_t(stride) * index[l] + offset]; };
  return _mm256_set_pd(at(3), at(2), at(1), at(0));
}

/// The Vec3 base[index[l]] (3 doubles each) in lane l of four, as x, y, z: each read whole (a
/// masked load, which cannot read past the array's end), then transposed.
void gather3_4(const double* base, const std::uint32_t* index, __m256d* xyz)
{
  const __m256i first_three = _mm256_set_epi64x(0, -1, -1, -1);
  auto row = [&](unsigned l) { return _mm256_maskload_pd(base + 3 * std::size_t(index[l]), first_three); };
  __m256d c[4];
  transpose4(row(0), row(1), row(2), row(3), c);
  xyz[0] = c[0];
  xyz[1] = c[1];
  xyz[2] = c[2];
}

/// Four consecutive records of 7 doubles (a ContactHistory, a pair result) as 7 lanes each:
/// field k of record l in lane l of c[k]. Loads doubles 0-3 and 3-6 of each record.
void load_records4(const double* base, __m256d* c)
{
  __m256d high[4];
  transpose4(_mm256_loadu_pd(base), _mm256_loadu_pd(base + 7), _mm256_loadu_pd(base + 14),
             _mm256_loadu_pd(base + 21), c);
  transpose4(_mm256_loadu_pd(base + 3), _mm256_loadu_pd(base + 10), _mm256_loadu_pd(base + 17),
             _mm256_loadu_pd(base + 24), high);
  c[4] = high[1];
  c[5] = high[2];
  c[6] = high[3];
}

/// The inverse of load_records4 (double 3 of each record is written twice, with the same value).
void store_records4(double* base, const __m256d* c)
{
  __m256d rows[4], high_rows[4];
  transpose4(c[0], c[1], c[2], c[3], rows);
  transpose4(c[3], c[4], c[5], c[6], high_rows);
  for (unsigned l = 0; l < 4; ++l)
  {
    _mm256_storeu_pd(base + 7 * l, rows[l]);
    _mm256_storeu_pd(base + 7 * l + 3, high_rows[l]);
  }
}

// --- Memory at each width: the lanes as fours ---

template <class Arch>
struct LaneMemory;

template <>
struct LaneMemory<xsimd::avx2>
{
  using Lanes = xsimd::batch<double, xsimd::avx2>;
  static Lanes gather(const double* base, const std::uint32_t* index, unsigned stride, unsigned offset)
  {
    return Lanes(gather4(base, index, stride, offset));
  }
  static void gather3(const double* base, const std::uint32_t* index, Lanes* xyz)
  {
    __m256d c[3];
    gather3_4(base, index, c);
    for (unsigned k = 0; k < 3; ++k)
      xyz[k] = Lanes(c[k]);
  }
  static void load_records(const double* base, Lanes* c)
  {
    __m256d r[7];
    load_records4(base, r);
    for (unsigned k = 0; k < 7; ++k)
      c[k] = Lanes(r[k]);
  }
  static void store_records(double* base, const Lanes* c)
  {
    __m256d r[7];
    for (unsigned k = 0; k < 7; ++k)
      r[k] = c[k];
    store_records4(base, r);
  }
};

#if defined(__AVX512F__)
/// Eight lanes: two fours, joined (lanes 0-3 the first, 4-7 the second).
template <>
struct LaneMemory<xsimd::avx512f>
{
  using Lanes = xsimd::batch<double, xsimd::avx512f>;
  static Lanes join(__m256d low, __m256d high)
  {
    return Lanes(_mm512_insertf64x4(_mm512_castpd256_pd512(low), high, 1));
  }
  static Lanes gather(const double* base, const std::uint32_t* index, unsigned stride, unsigned offset)
  {
    return join(gather4(base, index, stride, offset), gather4(base, index + 4, stride, offset));
  }
  static void gather3(const double* base, const std::uint32_t* index, Lanes* xyz)
  {
    __m256d low[3], high[3];
    gather3_4(base, index, low);
    gather3_4(base, index + 4, high);
    for (unsigned k = 0; k < 3; ++k)
      xyz[k] = join(low[k], high[k]);
  }
  static void load_records(const double* base, Lanes* c)
  {
    __m256d low[7], high[7];
    load_records4(base, low);
    load_records4(base + 28, high);
    for (unsigned k = 0; k < 7; ++k)
      c[k] = join(low[k], high[k]);
  }
  static void store_records(double* base, const Lanes* c)
  {
    __m256d low[7], high[7];
    for (unsigned k = 0; k < 7; ++k)
    {
      const __m512d v = c[k];
      low[k] = _mm512_castpd512_pd256(v);
      high[k] = _mm512_extractf64x4_pd(v, 1);
    }
    store_records4(base, low);
    store_records4(base + 28, high);
  }
};
#endif

// --- Arithmetic on three-vectors of lanes, as Eigen does it on a Vector3d ---

template <class Arch>
struct V
{
  using Lanes = xsimd::batch<double, Arch>;
  Lanes x, y, z;
};

template <class A>
V<A> operator+(const V<A>& a, const V<A>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class A>
V<A> operator-(const V<A>& a, const V<A>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class A>
V<A> operator-(const V<A>& a) { return {-a.x, -a.y, -a.z}; }
template <class A>
V<A> operator*(const xsimd::batch<double, A>& s, const V<A>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class A>
V<A> operator/(const V<A>& a, const xsimd::batch<double, A>& s) { return {a.x / s, a.y / s, a.z / s}; }
/// Eigen's dot and squaredNorm of a Vector3d sum left to right.
template <class A>
xsimd::batch<double, A> dot(const V<A>& a, const V<A>& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
/// Eigen's cross product, term for term.
template <class A>
V<A> cross(const V<A>& l, const V<A>& r)
{
  return {l.y * r.z - l.z * r.y, l.z * r.x - l.x * r.z, l.x * r.y - l.y * r.x};
}
template <class A>
V<A> select(const xsimd::batch_bool<double, A>& m, const V<A>& a, const V<A>& b)
{
  return {xsimd::select(m, a.x, b.x), xsimd::select(m, a.y, b.y), xsimd::select(m, a.z, b.z)};
}
template <class A>
V<A> gather3(const double* base, const std::uint32_t* index)
{
  xsimd::batch<double, A> c[3];
  LaneMemory<A>::gather3(base, index, c);
  return {c[0], c[1], c[2]};
}
template <class A>
void store(const V<A>& v, double* x, double* y, double* z)
{
  v.x.store_aligned(x);
  v.y.store_aligned(y);
  v.z.store_aligned(z);
}

// --- The law's pieces (contact/tangential_coulomb.hpp, contact/rolling_linear.hpp) ---

/// TangentialCoulomb::rotate_into_plane.
template <class A>
void rotate_into_plane(const V<A>& n, V<A>& v)
{
  using Lanes = xsimd::batch<double, A>;
  const Lanes before2 = dot(v, v);
  const Lanes off_plane = dot(v, n);
  v = v - off_plane * n;
  const Lanes removed2 = off_plane * off_plane;
  auto restore = removed2 > Lanes(1e-10) * before2;
  if (!xsimd::any(restore))
    return;
  const Lanes after2 = before2 - removed2;
  restore = restore & (after2 > Lanes(0.0));
  v = select(restore, xsimd::sqrt(before2 / after2) * v, v);
}

/// cos and sin of TangentialCoulomb::turn_about_normal's angle (the series below a milliradian);
/// lanes outside `live` may hold anything. The shear spring and the rolling moment turn by the
/// same angle: computed once, the same bits serve both.
template <class A>
struct Turn
{
  xsimd::batch<double, A> angle, c, s;
};

template <class A>
Turn<A> turn_of(const xsimd::batch<double, A>& angle, const xsimd::batch_bool<double, A>& live)
{
  using Lanes = xsimd::batch<double, A>;
  constexpr std::size_t width = Lanes::size;
  const Lanes a2 = angle * angle;
  const Lanes one(1.0);
  Turn<A> t{angle, one - Lanes(0.5) * a2 * (one - a2 / Lanes(12.0)),
            angle * (one - a2 / Lanes(6.0) * (one - a2 / Lanes(20.0)))};
  const auto large = live & !(a2 < Lanes(1e-6));
  if (xsimd::any(large)) // a turn of more than a milliradian in one step: the library's cos, sin
  {
    alignas(64) double angles[width], cs[width], ss[width];
    alignas(64) bool is_large[width];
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
template <class A>
void turn_about_normal(const V<A>& n, const Turn<A>& t, V<A>& v)
{
  v = select(t.angle == xsimd::batch<double, A>(0.0), v, t.c * v + t.s * cross(n, v));
}

/// The Coulomb-type limit of TangentialCoulomb::update and RollingLinear::update.
template <class A>
void limit_magnitude(const xsimd::batch<double, A>& limit, V<A>& v)
{
  const auto magnitude2 = dot(v, v);
  const auto over = magnitude2 > limit * limit;
  if (xsimd::any(over))
    v = select(over, (limit / xsimd::sqrt(magnitude2)) * v, v);
}

// --- The kernel ---

/// sweep_avx2::sum_own_pairs at the lanes of Arch. Flattened: the helpers above pass their
/// lanes in registers only when inlined.
template <class Arch>
[[gnu::flatten]] void sum_own_pairs_in_lanes(const Arrays& a, const RollingLinearLaw& law,
                                             std::size_t first, std::size_t last)
{
  using Lanes = xsimd::batch<double, Arch>;
  using Mask = xsimd::batch_bool<double, Arch>;
  using Vec = V<Arch>;
  using Memory = LaneMemory<Arch>;
  constexpr unsigned width = Lanes::size;
  const std::uint32_t p0 = a.begin[first];
  const std::uint32_t p1 = a.begin[last];
  if (p1 - p0 > max_block_pairs) // the caller's error; a throw here would hang the other threads
  {
    std::fputs("sweep_avx2::sum_own_pairs: a block of more than max_block_pairs pairs\n", stderr);
    std::abort();
  }
  // Each pair's side of its owner, by pair, summed per owner at the end in list order.
  alignas(64) double own[6][max_block_pairs + width];
  alignas(64) double lane_number[width];
  for (unsigned l = 0; l < width; ++l)
    lane_number[l] = double(l);
  const Lanes lane = Lanes::load_aligned(lane_number);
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
    const Mask active = lane < Lanes(double(p1 - g));

    // Geometry (sum_own_pairs).
    const Vec d = gather3<Arch>(a.position, i_of) - gather3<Arch>(a.position, j_of);
    const Lanes ri = Memory::gather(a.radius, i_of, 1, 0);
    const Lanes rj = Memory::gather(a.radius, j_of, 1, 0);
    const Lanes rsum = ri + rj;
    const Lanes dist2 = dot(d, d);
    const Mask live = active & !(dist2 >= rsum * rsum);
    alignas(64) bool is_live[width];
    live.store_aligned(is_live);
    if (xsimd::any(live))
    {
      const Lanes dist = xsimd::sqrt(dist2);
      const Vec n = d / dist;
      const Lanes overlap = rsum - dist;
      const Vec arm_i = (-(ri - half * overlap)) * n;
      const Vec arm_j = (rj - half * overlap) * n;
      const Vec wi = gather3<Arch>(a.spin, i_of);
      const Vec wj = gather3<Arch>(a.spin, j_of);
      const Vec relative_velocity = ((gather3<Arch>(a.velocity, i_of) + cross(wi, arm_i)) -
                                     gather3<Arch>(a.velocity, j_of)) - cross(wj, arm_j);
      const Vec relative_spin = wi - wj;
      const Lanes twist_spin = half * dot(wi + wj, n);
      const Lanes inv_rsum = Lanes(1.0) / rsum;
      const Lanes effective_radius = ri * rj * inv_rsum;
      const Lanes r = xsimd::min(ri, rj);
      const Lanes kn = Lanes(std::numbers::pi) * r * r * Lanes(law.emod) * inv_rsum;
      const Lanes ks = kn / Lanes(law.stiffness_ratio);

      // The law (evaluate_contact with NormalLinear, NoDamping, TangentialCoulomb, RollingLinear).
      const Lanes normal_force = xsimd::select(overlap > zero, kn * overlap, zero);
      const Lanes normal_speed = dot(relative_velocity, n);
      const Vec tangential_velocity = relative_velocity - normal_speed * n;
      const Turn<Arch> turn = turn_of<Arch>(twist_spin * dt, live);
      // A full group's pairs are consecutive: their records are read and written whole.
      const bool full = p1 - g >= width;
      Lanes history[7];
      if (full)
        Memory::load_records(a.history + 7 * std::size_t(g), history);
      else
        for (unsigned k = 0; k < 6; ++k)
          history[k] = Memory::gather(a.history, pair, 7, k);
      Vec shear{history[0], history[1], history[2]};
      rotate_into_plane(n, shear);
      turn_about_normal(n, turn, shear);
      shear = shear - (ks * dt) * tangential_velocity;
      limit_magnitude(Lanes(law.friction) * normal_force, shear);
      if (law.friction == 0.0) // as TangentialCoulomb::update: no shear, not a limited one's signed zeros
        shear = Vec{zero, zero, zero};
      Vec moment{history[3], history[4], history[5]};
      rotate_into_plane(n, moment);
      turn_about_normal(n, turn, moment);
      const Vec bend_rate = relative_spin - dot(relative_spin, n) * n;
      moment = moment - (ks * effective_radius * effective_radius * dt) * bend_rate;
      limit_magnitude(Lanes(law.rolling_friction) * effective_radius * normal_force, moment);
      if (law.rolling_friction == 0.0)
        moment = Vec{zero, zero, zero};
      const Vec no_dashpot{zero, zero, zero}; // the law adds its zero dashpots: +0 turns -0 to +0
      const Vec force = normal_force * n + no_dashpot + shear + no_dashpot;

      const Vec torque_i = cross(arm_i, force) + moment;
      const Vec torque_j = cross(arm_j, -force) - moment;
      store(select(live, force, Vec{zero, zero, zero}), &own[0][g - p0], &own[1][g - p0], &own[2][g - p0]);
      store(select(live, torque_i, Vec{zero, zero, zero}), &own[3][g - p0], &own[4][g - p0], &own[5][g - p0]);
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
        Memory::store_records(a.history + 7 * std::size_t(g), history_out);
        Memory::store_records(a.results + 7 * std::size_t(g), result_out);
        for (unsigned l = 0; l < width; ++l)
          a.touching[g + l] = is_live[l];
        continue;
      }
      alignas(64) double out[13][width];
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
} // namespace
} // namespace shearbox::sweep_avx2
