// basin/density/kde_eval.hpp — internal: the vectorised log-sum over kernels behind
// PoseDensity::log_pdf and FeatureDensity::log_pdf (double path). Not part of the API;
// installed because kde.hpp's testing seam below is declared here.
//
// Evaluation (4 lanes at a time, GCC/Clang vector extensions; compiled twice, for the x86-64
// baseline and for AVX2, chosen at run time):
//   pass 1, over every candidate range: t_j = log w_j − |p − p_j|²/2σ² [− |r − r_j|²/2σ_r²]
//           + κ|μ_jᵀq| and the lanes' running maxima; a kernel is kept (compacted into a
//           buffer, branch-free) when it is within the cut-off and t_j exceeds its lane's
//           running maximum minus 60, so every term dropped is below e^{−60} of the largest;
//   pass 2, over the kept terms only: Σ_j e^{t_j − m} (+ e^{t_j − 2κ|d_j| − m}, the
//           antipodal half, when some kept 2κ|d_j| < 40), with m the maximum (the
//           log-sum-exp shift). A full buffer (1 024 terms) is summed and rescaled as it
//           goes, so nothing is allocated.
// The exponential is a branch-free polynomial (Cody–Waite reduction, degree-13 Taylor in
// Estrin form, relative error ≤ 2e-16) that returns 0 below e^{−700}. Both builds perform the
// same IEEE operations in the same order, so they return bitwise identical results.
//
// log_sum_kernels_reference is the previous evaluation (chunks of 128 kernels, each with its
// own log-sum-exp step; chunks below e^{−60} of the running maximum skipped), kept as the
// oracle of tests and benchmarks: the two agree to rounding (relative ≤ K·e^{−60}).
#pragma once

#include <cstdint>

#include "basin/density/kde.hpp"

namespace basin::density::detail {

/// The query and bandwidth constants of one evaluation.
struct EvalQuery {
  double px, py, pz;      ///< position
  double qx, qy, qz, qw;  ///< orientation
  double r0, r1;          ///< descriptor (FeatureDensity)
  double cutoff_sq;       ///< (n σ_p)², +∞ when exact
  double inv_two_sigma_sq;
  double kappa;
  double inv_two_sigma_r_sq;  ///< 1/(2σ_r²) (FeatureDensity)
};

/// log Σ_j exp(t_j) (e^{κ|d_j|}… as above) over the candidate ranges; −∞ when none is in range.
/// `kernels` must be padded with at least 3 readable entries after its last kernel.
double log_sum_kernels(const KernelArrays& kernels, const CandidateRanges& ranges, const EvalQuery& query,
                       bool with_descriptor);

/// Asks the memory system for the candidate ranges' kernels before a sum reads them (the
/// ranges are too short for the hardware's stream prefetcher); a caller about to evaluate
/// several densities requests them all first, so that their cache misses overlap.
void prefetch_kernels(const KernelArrays& kernels, const CandidateRanges& ranges, bool with_descriptor);

/// The same sum over pose kernels (no descriptor) and its gradient with respect to the query
/// (p_x, p_y, p_z, q_x, q_y, q_z, q_w) (q in R^4, as given) into gradient[0..7): the kept
/// terms' weighted moments, Σ_j e^{t_j}·(−(p − p_j)/σ², ±κ μ_j) / Σ_j e^{t_j} over both
/// antipodal halves. Zero gradient where the sum is −∞. Bitwise identical in both builds.
double log_sum_kernels_gradient(const KernelArrays& kernels, const CandidateRanges& ranges, const EvalQuery& query,
                                double* gradient);

/// The descriptor conditional's terms over cell ranges (infer/query_density.cpp's
/// DescriptorConditional): over the ranges [ranges[2c], ranges[2c+1]) (multiples of 4,
/// c < range_count) of the arrays, a = log w − |(x, y) − (r0, r1)|²·inv_two_sigma_sq and
/// their maximum m (*max_out), then e^{a − m} (0 where a ≤ m − drop) into `terms`, the ranges
/// one after the other, and after each block of four the running sums of its four lanes into
/// `blocks`. Returns the last block's (L0 + L1) + (L2 + L3) (0 when every a is −∞). Vector
/// code as above, bitwise identical in both builds.
double descriptor_terms(const double* log_w, const double* r0, const double* r1, const std::uint32_t* ranges,
                        std::size_t range_count, double x, double y, double inv_two_sigma_sq, double drop, double* terms,
                        double* blocks, double* max_out);

/// The previous evaluation (see the header comment), for tests and benchmarks.
double log_sum_kernels_reference(const KernelArrays& kernels, const CandidateRanges& ranges, const EvalQuery& query,
                                 bool with_descriptor);

/// Testing seam: while an instance lives, evaluations on this thread use the baseline
/// build of the vector code even where AVX2 is available.
class ScopedBaselineVectorCode {
 public:
  ScopedBaselineVectorCode();
  ~ScopedBaselineVectorCode();
  ScopedBaselineVectorCode(const ScopedBaselineVectorCode&) = delete;
  ScopedBaselineVectorCode& operator=(const ScopedBaselineVectorCode&) = delete;

 private:
  bool previous_;
};

/// Testing and benchmarking seam: while an instance lives, evaluations on this thread use
/// log_sum_kernels_reference (the previous evaluation), so that one run can time and compare
/// both paths.
class ScopedReferenceKernelSum {
 public:
  ScopedReferenceKernelSum();
  ~ScopedReferenceKernelSum();
  ScopedReferenceKernelSum(const ScopedReferenceKernelSum&) = delete;
  ScopedReferenceKernelSum& operator=(const ScopedReferenceKernelSum&) = delete;

 private:
  bool previous_;
};

/// "avx2" or "baseline": the build of the vector code this thread's evaluations use now.
const char* vector_code_in_use();

/// The vector code's e^x (x ≤ 0; 0 below −700) on one value, for tests.
double vector_exp(double x);

}  // namespace basin::density::detail
