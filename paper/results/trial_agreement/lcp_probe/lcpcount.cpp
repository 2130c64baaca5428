// LD_PRELOAD counter around ODE 0.16's dxSolveLCP: per call n, nub passed in, rows ODE's dLCP
// moves into the unbounded block (lo=-inf, hi=+inf, findex<0), friction rows (findex>=0), other
// bounded rows; time inside. Printed at exit, per island size class.
#include <dlfcn.h>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
struct dxWorldProcessMemArena;
typedef void (*fn_t)(dxWorldProcessMemArena*, unsigned, double*, double*, double*, unsigned, double*, int*);
struct Acc { long calls = 0; double n = 0, nub_in = 0, unb = 0, fric = 0, bnd = 0, t = 0; };
static std::map<unsigned, Acc> by_n;
static long total_calls = 0; static double total_t = 0;
static double now() { timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }
extern "C" void _Z10dxSolveLCPP22dxWorldProcessMemArenajPdS1_S1_jS1_Pi(dxWorldProcessMemArena* a, unsigned n, double* A, double* pairsbx,
                                                            double* w, unsigned nub, double* pairslh, int* findex) {
  static fn_t real = (fn_t)dlsym(RTLD_NEXT, "_Z10dxSolveLCPP22dxWorldProcessMemArenajPdS1_S1_jS1_Pi");
  unsigned unb = nub, fric = 0, bnd = 0;
  for (unsigned k = nub; k < n; ++k) {
    if (findex && findex[k] >= 0) { ++fric; continue; }
    if (pairslh[2 * k] == -INFINITY && pairslh[2 * k + 1] == INFINITY) ++unb; else ++bnd;
  }
  const double t0 = now();
  real(a, n, A, pairsbx, w, nub, pairslh, findex);
  const double dt = now() - t0;
  Acc& c = by_n[n];
  ++c.calls; c.n += n; c.nub_in += nub; c.unb += unb; c.fric += fric; c.bnd += bnd; c.t += dt;
  ++total_calls; total_t += dt;
}
__attribute__((destructor)) static void report() {
  FILE* f = stderr;
  fprintf(f, "LCP calls %ld, time in dxSolveLCP %.3f s\n", total_calls, total_t);
  fprintf(f, "%6s %8s %8s %8s %8s %8s %10s\n", "n", "calls", "nub_in", "unbnd", "fricidx", "bounded", "us/call");
  for (auto& [n, c] : by_n)
    fprintf(f, "%6u %8ld %8.1f %8.1f %8.1f %8.1f %10.1f\n", n, c.calls, c.nub_in / c.calls, c.unb / c.calls, c.fric / c.calls, c.bnd / c.calls, 1e6 * c.t / c.calls);
}
