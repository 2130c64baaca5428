// LD_PRELOAD prototype: ODE 0.16's dxSolveLCP replaced, for problems with both unbounded and
// bounded rows, by the Schur complement on the unbounded block: x_u = A_uu^-1 (b_u - A_ub x_b),
// and ODE's own Dantzig solver on the bounded rows' LCP with S = A_bb - A_bu A_uu^-1 A_ub,
// c = b_b - A_bu A_uu^-1 b_u. The same LCP (w_u = 0 for the unbounded rows), solved exactly,
// with other rounding. MINN: smallest problem to treat (default 40). Prints the LCP time.
#include <dlfcn.h>
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>
struct dxWorldProcessMemArena;
typedef void (*fn_t)(dxWorldProcessMemArena*, unsigned, double*, double*, double*, unsigned, double*, int*);
static double now() { timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }
static unsigned pad(unsigned a) { return a > 1 ? (((a - 1) | 3) + 1) : a; }
static unsigned MINN = getenv("MINN") ? atoi(getenv("MINN")) : 40;
static long calls = 0, schur_calls = 0; static double t_all = 0, t_schur = 0;
extern "C" void _Z10dxSolveLCPP22dxWorldProcessMemArenajPdS1_S1_jS1_Pi(dxWorldProcessMemArena* a, unsigned n, double* A, double* bx,
                                                                       double* w, unsigned nub, double* lh, int* findex) {
  static fn_t real = (fn_t)dlsym(RTLD_NEXT, "_Z10dxSolveLCPP22dxWorldProcessMemArenajPdS1_S1_jS1_Pi");
  const double t0 = now();
  ++calls;
  std::vector<int> U, B;
  if (n >= MINN) {
    for (unsigned k = 0; k < n; ++k) {
      const bool unb = k < nub || (!(findex && findex[k] >= 0) && lh[2 * k] == -INFINITY && lh[2 * k + 1] == INFINITY);
      (unb ? U : B).push_back((int)k);
    }
  }
  if (n < MINN || U.empty() || B.empty()) {
    real(a, n, A, bx, w, nub, lh, findex);
    t_all += now() - t0;
    return;
  }
  ++schur_calls;
  const unsigned ns = pad(n), nu = U.size(), nb = B.size();
  auto Aat = [&](int i, int j) { return i >= j ? A[(size_t)i * ns + j] : A[(size_t)j * ns + i]; };
  Eigen::MatrixXd Auu(nu, nu), Aub(nu, nb);
  Eigen::VectorXd bu(nu);
  for (unsigned i = 0; i < nu; ++i) {
    for (unsigned j = 0; j <= i; ++j) Auu(i, j) = Auu(j, i) = Aat(U[i], U[j]);
    for (unsigned j = 0; j < nb; ++j) Aub(i, j) = Aat(U[i], B[j]);
    bu[i] = bx[2 * U[i]];
  }
  Eigen::LLT<Eigen::MatrixXd> llt(Auu);
  const Eigen::MatrixXd Y = llt.solve(Aub);
  const Eigen::VectorXd y = llt.solve(bu);
  const Eigen::MatrixXd S = -Aub.transpose() * Y;
  std::vector<int> map(n, -1);
  for (unsigned j = 0; j < nb; ++j) map[B[j]] = j;
  const unsigned ms = pad(nb);
  std::vector<double> A2((size_t)nb * ms, 0.0), bx2(2 * nb, 0.0), lh2(2 * nb), w2(nb, 0.0);
  std::vector<int> f2(nb, -1);
  Eigen::VectorXd c(nb);
  const Eigen::VectorXd Abu_y = Aub.transpose() * y;
  for (unsigned i = 0; i < nb; ++i) {
    for (unsigned j = 0; j <= i; ++j) A2[(size_t)i * ms + j] = Aat(B[i], B[j]) + S(i, j);
    bx2[2 * i] = bx[2 * B[i]] - Abu_y[i];
    lh2[2 * i] = lh[2 * B[i]];
    lh2[2 * i + 1] = lh[2 * B[i] + 1];
    if (findex) f2[i] = findex[B[i]] >= 0 ? map[findex[B[i]]] : -1;
  }
  real(a, nb, A2.data(), bx2.data(), w ? w2.data() : nullptr, 0, lh2.data(), findex ? f2.data() : nullptr);
  Eigen::VectorXd xb(nb);
  for (unsigned j = 0; j < nb; ++j) xb[j] = bx2[2 * j + 1];
  const Eigen::VectorXd xu = y - Y * xb;
  for (unsigned i = 0; i < nu; ++i) bx[2 * U[i] + 1] = xu[i];
  for (unsigned j = 0; j < nb; ++j) bx[2 * B[j] + 1] = xb[j];
  if (w) {
    for (unsigned i = 0; i < nu; ++i) w[U[i]] = 0.0;
    for (unsigned j = 0; j < nb; ++j) w[B[j]] = w2[j];
  }
  const double dt = now() - t0;
  t_all += dt; t_schur += dt;
}
__attribute__((destructor)) static void report() {
  if (getenv("LCPSCHUR_QUIET")) return;
  fprintf(stderr, "LCPSCHUR minn %u: %ld calls, %ld by Schur complement; LCP time %.3f s (Schur calls %.3f s, %.1f us each)\n", MINN, calls,
          schur_calls, t_all, t_schur, schur_calls ? 1e6 * t_schur / schur_calls : 0.0);
}
