#include "basin/density/kde_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define BASIN_DENSITY_AVX2_BUILD 1
#else
#define BASIN_DENSITY_AVX2_BUILD 0
#endif

namespace basin::density::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Chunks whose largest term is below e^{−60} of the running maximum are skipped.
constexpr double kDropBelow = 60.0;
// The antipodal half e^{−2κ|d|} is summed only when some 2κ|d| in the chunk is below 40.
constexpr double kAntipodalBelow = 40.0;
constexpr int kChunk = 128;  // a multiple of the 4 lanes

// Four doubles / four 64-bit integers. Helpers take and return vectors by reference and are
// always inlined, so no vector crosses a call boundary (no ABI dependence on AVX).
typedef double v4d __attribute__((vector_size(32)));
typedef std::int64_t v4i __attribute__((vector_size(32)));

#define BASIN_ALWAYS_INLINE [[gnu::always_inline]] inline

BASIN_ALWAYS_INLINE void load(const double* p, v4d& v) { std::memcpy(&v, p, sizeof v); }
BASIN_ALWAYS_INLINE void store(double* p, const v4d& v) { std::memcpy(p, &v, sizeof v); }
BASIN_ALWAYS_INLINE void splat(double x, v4d& v) { v = v4d{x, x, x, x}; }

BASIN_ALWAYS_INLINE double horizontal_max(const v4d& v) {
  double m = v[0];
  for (int l = 1; l < 4; ++l) m = v[l] > m ? v[l] : m;
  return m;
}
BASIN_ALWAYS_INLINE double horizontal_min(const v4d& v) {
  double m = v[0];
  for (int l = 1; l < 4; ++l) m = v[l] < m ? v[l] : m;
  return m;
}

/// e^x per lane for x ≤ 0; lanes below −700 (and −∞) give 0. x = k ln2 + r, |r| ≤ ln2/2
/// (Cody–Waite, fdlibm's split of ln 2), e^r by its Taylor polynomial of degree 13 (error
/// r^14/14! < 5e-18) in Estrin's form (a tree of depth 4, not a Horner chain of 13 dependent
/// steps: inference ~13 % faster in one measurement, docs/history.md), 2^k put into the exponent bits (k ≥ −1010: always a normal number).
BASIN_ALWAYS_INLINE void exp_nonpositive(const v4d& x_in, v4d& out) {
  constexpr double kLog2e = 1.44269504088896338700, kShift = 0x1.8p52;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  const v4i keep = x_in >= -700.0;
  v4d floor_value;
  splat(-700.0, floor_value);
  const v4d x = keep ? x_in : floor_value;
  const v4d kd = x * kLog2e + kShift;  // k in the low mantissa bits
  const v4d kf = kd - kShift;
  const v4d r = (x - kf * kLn2Hi) - kf * kLn2Lo;
  const v4d r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const v4d a0 = r + 1.0, a1 = r * (1.0 / 6.0) + 0.5, a2 = r * (1.0 / 120.0) + 1.0 / 24.0,
            a3 = r * (1.0 / 5040.0) + 1.0 / 720.0, a4 = r * (1.0 / 362880.0) + 1.0 / 40320.0,
            a5 = r * (1.0 / 39916800.0) + 1.0 / 3628800.0, a6 = r * (1.0 / 6227020800.0) + 1.0 / 479001600.0;
  const v4d b0 = a1 * r2 + a0, b1 = a3 * r2 + a2, b2 = a5 * r2 + a4;
  const v4d c0 = b1 * r4 + b0, c1 = a6 * r4 + b2;
  const v4d p = c1 * r8 + c0;
  v4d shift;
  splat(kShift, shift);
  const v4i k = (v4i)kd - (v4i)shift;
  out = (v4d)(((v4i)p + (k << 52)) & keep);
}

/// The query's constants, one per lane.
struct Lanes {
  v4d px, py, pz, qx, qy, qz, qw, r0, r1, cutoff_sq, inv_s, inv_sr, kappa, minus_inf, plus_inf;
};

BASIN_ALWAYS_INLINE void broadcast(const EvalQuery& x, Lanes& l) {
  splat(x.px, l.px);
  splat(x.py, l.py);
  splat(x.pz, l.pz);
  splat(x.qx, l.qx);
  splat(x.qy, l.qy);
  splat(x.qz, l.qz);
  splat(x.qw, l.qw);
  splat(x.r0, l.r0);
  splat(x.r1, l.r1);
  splat(x.cutoff_sq, l.cutoff_sq);
  splat(x.inv_two_sigma_sq, l.inv_s);
  splat(x.inv_two_sigma_r_sq, l.inv_sr);
  splat(x.kappa, l.kappa);
  splat(-kInf, l.minus_inf);
  splat(kInf, l.plus_inf);
}

/// Kernels j .. j+3: a = log w − |p − p_j|²/2σ² [− |r − r_j|²/2σ_r²], the squared distance d2
/// and ad = |μ_jᵀq| (the term is a + κ·ad).
template <bool kDescriptor>
BASIN_ALWAYS_INLINE void four_kernels(const KernelArrays& k, std::int64_t j, const Lanes& l, v4d& a, v4d& d2, v4d& ad) {
  const v4i abs_mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  v4d px, py, pz, qx, qy, qz, qw, lw;
  load(&k.px[j], px);
  load(&k.py[j], py);
  load(&k.pz[j], pz);
  load(&k.qx[j], qx);
  load(&k.qy[j], qy);
  load(&k.qz[j], qz);
  load(&k.qw[j], qw);
  load(&k.log_w[j], lw);
  const v4d dx = l.px - px, dy = l.py - py, dz = l.pz - pz;
  d2 = dx * dx + dy * dy + dz * dz;
  const v4d dot = l.qx * qx + l.qy * qy + l.qz * qz + l.qw * qw;
  ad = (v4d)((v4i)dot & abs_mask);
  a = lw - d2 * l.inv_s;
  if constexpr (kDescriptor) {
    v4d r0, r1;
    load(&k.r0[j], r0);
    load(&k.r1[j], r1);
    const v4d e0 = l.r0 - r0, e1 = l.r1 - r1;
    a = a - (e0 * e0 + e1 * e1) * l.inv_sr;
  }
}

template <bool kDescriptor>
BASIN_ALWAYS_INLINE double reference_body(const KernelArrays& k, const CandidateRanges& ranges, const EvalQuery& x) {
  alignas(32) double t_buf[kChunk];
  alignas(32) double g_buf[kChunk];
  Lanes l;
  broadcast(x, l);
  const v4i lane = {0, 1, 2, 3};

  double m = -kInf;  // running log-sum-exp shift
  v4d sum = {0.0, 0.0, 0.0, 0.0};
  for (int range = 0; range < ranges.count; ++range) {
    const std::int64_t end = ranges.bounds[2 * range + 1];
    for (std::int64_t chunk = ranges.bounds[2 * range]; chunk < end; chunk += kChunk) {
      const std::int64_t n = std::min<std::int64_t>(kChunk, end - chunk);
      // Pass 1: exponents.
      v4d chunk_max = l.minus_inf, chunk_gmin = l.plus_inf;
      for (std::int64_t i = 0; i < n; i += 4) {
        v4d a, d2, ad;
        four_kernels<kDescriptor>(k, chunk + i, l, a, d2, ad);
        const v4i in = (d2 <= l.cutoff_sq) & ((lane + i) < n);
        const v4d t = in ? a + l.kappa * ad : l.minus_inf;
        const v4d g = in ? (l.kappa + l.kappa) * ad : l.plus_inf;
        store(&t_buf[i], t);
        store(&g_buf[i], g);
        chunk_max = t > chunk_max ? t : chunk_max;
        chunk_gmin = g < chunk_gmin ? g : chunk_gmin;
      }
      const double cm = horizontal_max(chunk_max);
      if (cm == -kInf) continue;
      if (cm > m) {
        if (m != -kInf) sum *= std::exp(m - cm);
        m = cm;
      }
      if (cm < m - kDropBelow) continue;
      // Pass 2: exponentials.
      v4d shift;
      splat(m, shift);
      for (std::int64_t i = 0; i < n; i += 4) {
        v4d t, e;
        load(&t_buf[i], t);
        exp_nonpositive(t - shift, e);
        sum += e;
      }
      if (horizontal_min(chunk_gmin) < kAntipodalBelow) {
        for (std::int64_t i = 0; i < n; i += 4) {
          v4d t, g, e;
          load(&t_buf[i], t);
          load(&g_buf[i], g);
          exp_nonpositive(t - g - shift, e);
          sum += e;
        }
      }
    }
  }
  if (m == -kInf) return -kInf;
  return m + std::log((sum[0] + sum[1]) + (sum[2] + sum[3]));
}

// The fast path. Pass 1 visits every candidate range without a per-range log-sum-exp step:
// 4 lanes of t_j, the lanes' running maxima M, and a branch-free compaction that keeps a
// kernel only if it is within the cut-off and t_j > M_lane − kDropBelow (M_lane ≤ the final
// maximum m, so each dropped term is below e^{−60} of the largest and at most K·e^{−60}
// relative is lost). Pass 2 exponentiates the kept terms only, in 4 lanes, shifted by m;
// the antipodal halves are added when a kept kernel has 2κ|d_j| < kAntipodalBelow. A buffer
// of kBuffer kept terms is flushed (pass 2, with a running rescale) when it fills, so exact
// evaluation over many kernels needs no allocation.
constexpr int kBuffer = 1024;

struct LaneSum {
  double m = -kInf;  // the shift of `sum`
  v4d sum = {0.0, 0.0, 0.0, 0.0};
};

BASIN_ALWAYS_INLINE void flush(double* t_buf, double* g_buf, int& n, double lane_max, double g_min, LaneSum& acc) {
  if (n == 0) return;
  if (lane_max > acc.m) {
    if (acc.m != -kInf) {
      v4d scale;
      splat(std::exp(acc.m - lane_max), scale);
      acc.sum *= scale;
    }
    acc.m = lane_max;
  }
  for (int l = 0; l < 4; ++l) {  // pad to whole lanes
    t_buf[n + l] = -kInf;
    g_buf[n + l] = kInf;
  }
  v4d shift;
  splat(acc.m, shift);
  for (int i = 0; i < n; i += 4) {
    v4d t, e;
    load(&t_buf[i], t);
    exp_nonpositive(t - shift, e);
    acc.sum += e;
  }
  if (g_min < kAntipodalBelow) {
    for (int i = 0; i < n; i += 4) {
      v4d t, g, e;
      load(&t_buf[i], t);
      load(&g_buf[i], g);
      exp_nonpositive(t - g - shift, e);
      acc.sum += e;
    }
  }
  n = 0;
}

/// Asks for every cache line of the candidate ranges before pass 1 reads them: the ranges are
/// short and scattered over the kernel arrays (a few hundred bytes per array each), too
/// short for the hardware's stream prefetcher, so their misses are overlapped instead of
/// met one range at a time.
template <bool kDescriptor>
BASIN_ALWAYS_INLINE void prefetch_ranges(const KernelArrays& k, const CandidateRanges& ranges) {
  constexpr std::int64_t kLine = 8;  // doubles per 64-byte line
  for (int range = 0; range < ranges.count; ++range) {
    const std::int64_t begin = ranges.bounds[2 * range] & ~(kLine - 1), end = ranges.bounds[2 * range + 1];
    for (std::int64_t j = begin; j < end; j += kLine) {
      __builtin_prefetch(&k.px[j]);
      __builtin_prefetch(&k.py[j]);
      __builtin_prefetch(&k.pz[j]);
      __builtin_prefetch(&k.qx[j]);
      __builtin_prefetch(&k.qy[j]);
      __builtin_prefetch(&k.qz[j]);
      __builtin_prefetch(&k.qw[j]);
      __builtin_prefetch(&k.log_w[j]);
      if constexpr (kDescriptor) {
        __builtin_prefetch(&k.r0[j]);
        __builtin_prefetch(&k.r1[j]);
      }
    }
  }
}

/// Pass 1 of the fast path over every candidate range (the caller has requested the ranges
/// from memory, prefetch_kernels): the kept terms t_j and 2κ|μ_jᵀq| (and,
/// with kIndices, each kept kernel's index) compacted into the buffers, branch-free; `flush`
/// (an always-inlined functor: (n, lanes' maximum, smallest kept 2κ|d|)) sums a full buffer
/// and empties it, and is called once more at the end.
template <bool kDescriptor, bool kIndices, typename Flush>
BASIN_ALWAYS_INLINE void collect_kept(const KernelArrays& k, const CandidateRanges& ranges, const Lanes& l,
                                      double* t_buf, double* g_buf, std::int32_t* j_buf, Flush& flush) {
  const v4i lane = {0, 1, 2, 3};
  v4d drop;
  splat(kDropBelow, drop);
  v4d lane_max = l.minus_inf, lane_gmin = l.plus_inf;
  int n = 0;  // kept terms in the buffer
  for (int range = 0; range < ranges.count; ++range) {
    const std::int64_t begin = ranges.bounds[2 * range], end = ranges.bounds[2 * range + 1];
    for (std::int64_t j = begin; j < end; j += 4) {
      v4d a, d2, ad;
      four_kernels<kDescriptor>(k, j, l, a, d2, ad);
      const v4d t = a + l.kappa * ad;
      const v4i in = (d2 <= l.cutoff_sq) & ((lane + (j - end)) < 0);
      const v4i keep = in & (t > lane_max - drop);
      const v4d g = (l.kappa + l.kappa) * ad;
      lane_max = (in & (t > lane_max)) ? t : lane_max;
      lane_gmin = (keep & (g < lane_gmin)) ? g : lane_gmin;
      for (int lane_index = 0; lane_index < 4; ++lane_index) {  // branch-free compaction
        t_buf[n] = t[lane_index];
        g_buf[n] = g[lane_index];
        if constexpr (kIndices) j_buf[n] = static_cast<std::int32_t>(j + lane_index);
        n += static_cast<int>(keep[lane_index] & 1);
      }
      if (n > kBuffer - 4) flush(n, horizontal_max(lane_max), horizontal_min(lane_gmin));
    }
  }
  flush(n, horizontal_max(lane_max), horizontal_min(lane_gmin));
}

struct SumFlush {
  double* t_buf;
  double* g_buf;
  LaneSum acc;
  BASIN_ALWAYS_INLINE void operator()(int& n, double lane_max, double g_min) { flush(t_buf, g_buf, n, lane_max, g_min, acc); }
};

template <bool kDescriptor>
BASIN_ALWAYS_INLINE double fast_body(const KernelArrays& k, const CandidateRanges& ranges, const EvalQuery& x) {
  alignas(32) double t_buf[kBuffer + 8];
  alignas(32) double g_buf[kBuffer + 8];
  Lanes l;
  broadcast(x, l);
  SumFlush f{t_buf, g_buf, {}};
  collect_kept<kDescriptor, false>(k, ranges, l, t_buf, g_buf, nullptr, f);
  if (f.acc.m == -kInf) return -kInf;
  return f.acc.m + std::log((f.acc.sum[0] + f.acc.sum[1]) + (f.acc.sum[2] + f.acc.sum[3]));
}

double log_sum_baseline(const KernelArrays& k, const CandidateRanges& r, const EvalQuery& x, bool descriptor) {
  return descriptor ? fast_body<true>(k, r, x) : fast_body<false>(k, r, x);
}

double reference_baseline(const KernelArrays& k, const CandidateRanges& r, const EvalQuery& x, bool descriptor) {
  return descriptor ? reference_body<true>(k, r, x) : reference_body<false>(k, r, x);
}

/// The terms of Eq. 8/10 over the ranges [begin, end) (multiples of 4) of the cell-ordered
/// arrays: pass 1 a = log w − |r − r_k|²/2σ_r² and its maximum m; pass 2 e = e^{a − m}, 0
/// where a ≤ m − drop, into `terms` (contiguous, the ranges one after the other), and after
/// each block of four the running sums of its four lanes into `lanes` (4 per block; a block
/// whose every a is at most m − drop is not exponentiated: its terms are 0). The running
/// sum through block j is (L0 + L1) + (L2 + L3) of its lanes: never smaller than the
/// previous block's. Returns that of the last block (0 when every a is −∞); *max_out = m.
BASIN_ALWAYS_INLINE double descriptor_terms_body(const double* log_w, const double* r0, const double* r1, const std::uint32_t* ranges,
                                  std::size_t range_count, double x, double y, double inv, double drop, double* terms,
                                  double* blocks, double* max_out) {
  const v4d qx = {x, x, x, x}, qy = {y, y, y, y}, vinv = {inv, inv, inv, inv};
  v4d lane_max = {-kInf, -kInf, -kInf, -kInf};
  std::size_t o = 0;
  for (std::size_t c = 0; c < range_count; ++c)
    for (std::uint32_t k = ranges[2 * c]; k < ranges[2 * c + 1]; k += 4, o += 4) {
      v4d lw, c0, c1;
      load(&log_w[k], lw);
      load(&r0[k], c0);
      load(&r1[k], c1);
      const v4d d0 = qx - c0, d1 = qy - c1;
      const v4d t = lw - (d0 * d0 + d1 * d1) * vinv;
      store(&terms[o], t);
      lane_max = t > lane_max ? t : lane_max;
    }
  double m = lane_max[0];
  for (int l = 1; l < 4; ++l) m = lane_max[l] > m ? lane_max[l] : m;
  *max_out = m;
  if (m == -kInf) return 0.0;
  const v4d shift = {m, m, m, m}, floor_value = shift - drop, zero = {0.0, 0.0, 0.0, 0.0};
  v4d running = zero;
  for (std::size_t i = 0; i < o; i += 4) {
    v4d t, e;
    load(&terms[i], t);
    const v4i keep = t > floor_value;
    if ((keep[0] | keep[1] | keep[2] | keep[3]) == 0) {
      store(&terms[i], zero);
    } else {
      exp_nonpositive(t - shift, e);
      e = (v4d)((v4i)e & keep);
      store(&terms[i], e);
      running += e;
    }
    store(&blocks[i], running);
  }
  return (running[0] + running[1]) + (running[2] + running[3]);
}


double descriptor_terms_baseline(const double* log_w, const double* r0, const double* r1, const std::uint32_t* ranges,
                                 std::size_t range_count, double x, double y, double inv, double drop, double* terms,
                                 double* blocks, double* max_out) {
  return descriptor_terms_body(log_w, r0, r1, ranges, range_count, x, y, inv, drop, terms, blocks, max_out);
}

// Value and gradient (kde_eval.hpp, log_sum_kernels_gradient): pass 1 as fast_body (no
// descriptor), keeping also each kept kernel's index; at each flush the kept terms'
// exponentials (main and antipodal halves) in the vector code, then a scalar pass that adds
// them and their position and orientation moments.
struct GradientSums {
  double m = -kInf;
  double sum = 0.0;            // Σ (E_j + A_j)
  double sp[3] = {0, 0, 0};    // Σ (E_j + A_j)(p − p_j)
  double sq[4] = {0, 0, 0, 0}; // Σ (E_j − A_j) sign(d_j) q_j
};

BASIN_ALWAYS_INLINE void flush_gradient(const KernelArrays& k, const EvalQuery& x, double* t_buf, double* g_buf,
                                        std::int32_t* j_buf, int& n, double lane_max, double g_min,
                                        GradientSums& acc) {
  if (n == 0) return;
  if (lane_max > acc.m) {
    if (acc.m != -kInf) {
      const double scale = std::exp(acc.m - lane_max);
      acc.sum *= scale;
      for (double& v : acc.sp) v *= scale;
      for (double& v : acc.sq) v *= scale;
    }
    acc.m = lane_max;
  }
  for (int l = 0; l < 4; ++l) {
    t_buf[n + l] = -kInf;
    g_buf[n + l] = kInf;
  }
  alignas(32) double e_buf[kBuffer + 8];
  alignas(32) double a_buf[kBuffer + 8];
  v4d shift;
  splat(acc.m, shift);
  const bool antipodal = g_min < kAntipodalBelow;
  for (int i = 0; i < n; i += 4) {
    v4d t, g, e, a;
    load(&t_buf[i], t);
    load(&g_buf[i], g);
    exp_nonpositive(t - shift, e);
    store(&e_buf[i], e);
    if (antipodal) {
      exp_nonpositive(t - g - shift, a);
    } else {
      a = v4d{0.0, 0.0, 0.0, 0.0};
    }
    store(&a_buf[i], a);
  }
  for (int i = 0; i < n; ++i) {
    const std::int32_t j = j_buf[i];
    const double e = e_buf[i], a = a_buf[i], both = e + a;
    acc.sum += both;
    acc.sp[0] += both * (x.px - k.px[j]);
    acc.sp[1] += both * (x.py - k.py[j]);
    acc.sp[2] += both * (x.pz - k.pz[j]);
    const double dot = x.qx * k.qx[j] + x.qy * k.qy[j] + x.qz * k.qz[j] + x.qw * k.qw[j];
    const double signed_diff = dot < 0 ? a - e : e - a;
    acc.sq[0] += signed_diff * k.qx[j];
    acc.sq[1] += signed_diff * k.qy[j];
    acc.sq[2] += signed_diff * k.qz[j];
    acc.sq[3] += signed_diff * k.qw[j];
  }
  n = 0;
}

struct GradientFlush {
  const KernelArrays& k;
  const EvalQuery& x;
  double* t_buf;
  double* g_buf;
  std::int32_t* j_buf;
  GradientSums acc;
  BASIN_ALWAYS_INLINE void operator()(int& n, double lane_max, double g_min) {
    flush_gradient(k, x, t_buf, g_buf, j_buf, n, lane_max, g_min, acc);
  }
};

BASIN_ALWAYS_INLINE double gradient_body(const KernelArrays& k, const CandidateRanges& ranges, const EvalQuery& x,
                                         double* gradient) {
  alignas(32) double t_buf[kBuffer + 8];
  alignas(32) double g_buf[kBuffer + 8];
  alignas(32) std::int32_t j_buf[kBuffer + 8];
  Lanes l;
  broadcast(x, l);
  GradientFlush f{k, x, t_buf, g_buf, j_buf, {}};
  collect_kept<false, true>(k, ranges, l, t_buf, g_buf, j_buf, f);
  const GradientSums& acc = f.acc;
  if (acc.m == -kInf) {
    for (int i = 0; i < 7; ++i) gradient[i] = 0.0;
    return -kInf;
  }
  const double inv_sum = 1.0 / acc.sum;
  // ∂/∂p (log w_j − |p − p_j|²/2σ²) = −(p − p_j)/σ² = −2·inv_two_sigma_sq·(p − p_j);
  // ∂/∂q (±κ μ_jᵀq) = ±κ μ_j (Eq. 5), the sign that of the half.
  for (int i = 0; i < 3; ++i) gradient[i] = -2.0 * x.inv_two_sigma_sq * acc.sp[i] * inv_sum;
  for (int i = 0; i < 4; ++i) gradient[3 + i] = x.kappa * acc.sq[i] * inv_sum;
  return acc.m + std::log(acc.sum);
}

double gradient_baseline(const KernelArrays& k, const CandidateRanges& r, const EvalQuery& x, double* gradient) {
  return gradient_body(k, r, x, gradient);
}

#if BASIN_DENSITY_AVX2_BUILD
__attribute__((target("avx2"))) double log_sum_avx2(const KernelArrays& k, const CandidateRanges& r,
                                                    const EvalQuery& x, bool descriptor) {
  return descriptor ? fast_body<true>(k, r, x) : fast_body<false>(k, r, x);
}

__attribute__((target("avx2"))) double reference_avx2(const KernelArrays& k, const CandidateRanges& r,
                                                      const EvalQuery& x, bool descriptor) {
  return descriptor ? reference_body<true>(k, r, x) : reference_body<false>(k, r, x);
}

__attribute__((target("avx2"))) double gradient_avx2(const KernelArrays& k, const CandidateRanges& r,
                                                     const EvalQuery& x, double* gradient) {
  return gradient_body(k, r, x, gradient);
}

__attribute__((target("avx2"))) double descriptor_terms_avx2(const double* log_w, const double* r0, const double* r1,
                                                             const std::uint32_t* ranges, std::size_t range_count,
                                                             double x, double y, double inv, double drop, double* terms,
                                                             double* blocks, double* max_out) {
  return descriptor_terms_body(log_w, r0, r1, ranges, range_count, x, y, inv, drop, terms, blocks, max_out);
}

bool cpu_has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif

thread_local bool force_baseline = false;
thread_local bool force_reference = false;

}  // namespace

double log_sum_kernels(const KernelArrays& kernels, const CandidateRanges& ranges, const EvalQuery& query,
                       bool with_descriptor) {
#if BASIN_DENSITY_AVX2_BUILD
  if (force_reference && !force_baseline && cpu_has_avx2()) return reference_avx2(kernels, ranges, query, with_descriptor);
#endif
  if (force_reference) return reference_baseline(kernels, ranges, query, with_descriptor);
#if BASIN_DENSITY_AVX2_BUILD
  if (!force_baseline && cpu_has_avx2()) return log_sum_avx2(kernels, ranges, query, with_descriptor);
#endif
  return log_sum_baseline(kernels, ranges, query, with_descriptor);
}

double log_sum_kernels_reference(const KernelArrays& kernels, const CandidateRanges& ranges, const EvalQuery& query,
                                 bool with_descriptor) {
  const ScopedReferenceKernelSum reference;
  return log_sum_kernels(kernels, ranges, query, with_descriptor);
}

void prefetch_kernels(const KernelArrays& kernels, const CandidateRanges& ranges, bool with_descriptor) {
  if (with_descriptor) {
    prefetch_ranges<true>(kernels, ranges);
  } else {
    prefetch_ranges<false>(kernels, ranges);
  }
}

double log_sum_kernels_gradient(const KernelArrays& kernels, const CandidateRanges& ranges, const EvalQuery& query,
                                double* gradient) {
#if BASIN_DENSITY_AVX2_BUILD
  if (!force_baseline && cpu_has_avx2()) return gradient_avx2(kernels, ranges, query, gradient);
#endif
  return gradient_baseline(kernels, ranges, query, gradient);
}

double descriptor_terms(const double* log_w, const double* r0, const double* r1, const std::uint32_t* ranges,
                        std::size_t range_count, double x, double y, double inv_two_sigma_sq, double drop, double* terms,
                        double* blocks, double* max_out) {
#if BASIN_DENSITY_AVX2_BUILD
  if (!force_baseline && cpu_has_avx2())
    return descriptor_terms_avx2(log_w, r0, r1, ranges, range_count, x, y, inv_two_sigma_sq, drop, terms, blocks, max_out);
#endif
  return descriptor_terms_baseline(log_w, r0, r1, ranges, range_count, x, y, inv_two_sigma_sq, drop, terms, blocks,
                                   max_out);
}

ScopedBaselineVectorCode::ScopedBaselineVectorCode() : previous_(force_baseline) { force_baseline = true; }
ScopedBaselineVectorCode::~ScopedBaselineVectorCode() { force_baseline = previous_; }

ScopedReferenceKernelSum::ScopedReferenceKernelSum() : previous_(force_reference) { force_reference = true; }
ScopedReferenceKernelSum::~ScopedReferenceKernelSum() { force_reference = previous_; }

double vector_exp(double x) {
  v4d v, e;
  splat(x, v);
  exp_nonpositive(v, e);
  return e[0];
}

const char* vector_code_in_use() {
#if BASIN_DENSITY_AVX2_BUILD
  if (!force_baseline && cpu_has_avx2()) return "avx2";
#endif
  return "baseline";
}

}  // namespace basin::density::detail
