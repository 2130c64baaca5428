// LD_PRELOAD experiment around ODE 0.16's dxSolveLCP: for every island LCP with at least
// MINN rows, also solve (and time) the same problem with DROP of its unbounded rows removed
// (the last DROP rows with lo=-inf, hi=+inf, findex<0 beyond the nub passed in), before the
// real call, on copies, with the arena's allocation pointer restored afterwards. The real
// solution is untouched. Reports the summed times and the ratio.
#include <dlfcn.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>
struct dxWorldProcessMemArena;
typedef void (*fn_t)(dxWorldProcessMemArena*, unsigned, double*, double*, double*, unsigned, double*, int*);
static double now() { timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }
static unsigned pad(unsigned a) { return a > 1 ? (((a - 1) | 3) + 1) : a; }
static long calls = 0, skipped = 0; static double t_full = 0, t_red = 0, rows_full = 0, rows_red = 0;
static unsigned DROP = getenv("DROP") ? atoi(getenv("DROP")) : 19, MINN = getenv("MINN") ? atoi(getenv("MINN")) : 150;
extern "C" void _Z10dxSolveLCPP22dxWorldProcessMemArenajPdS1_S1_jS1_Pi(dxWorldProcessMemArena* a, unsigned n, double* A, double* bx,
                                                                       double* w, unsigned nub, double* lh, int* findex) {
  static fn_t real = (fn_t)dlsym(RTLD_NEXT, "_Z10dxSolveLCPP22dxWorldProcessMemArenajPdS1_S1_jS1_Pi");
  if (n >= MINN) {
    std::vector<char> drop(n, 0);
    unsigned nd = 0;
    for (unsigned k = n; k-- > nub && nd < DROP;)
      if (!(findex && findex[k] >= 0) && lh[2 * k] == -INFINITY && lh[2 * k + 1] == INFINITY) { drop[k] = 1; ++nd; }
    void** arena = reinterpret_cast<void**>(a);
    const bool arena_ok = arena[1] <= arena[0] && arena[0] <= arena[2];
    if (nd == DROP && arena_ok) {
      const unsigned m = n - nd, ns = pad(n), ms = pad(m);
      std::vector<int> map(n, -1);
      for (unsigned k = 0, j = 0; k < n; ++k) if (!drop[k]) map[k] = j++;
      std::vector<double> A2((size_t)m * ms, 0.0), bx2(2 * m), lh2(2 * m), w2(m, 0.0);
      std::vector<int> f2(m, -1);
      unsigned nub2 = 0;
      for (unsigned k = 0; k < nub; ++k) if (!drop[k]) ++nub2;
      for (unsigned i = 0; i < n; ++i) {
        if (drop[i]) continue;
        const int r = map[i];
        for (unsigned j = 0; j <= i; ++j) if (!drop[j]) A2[(size_t)r * ms + map[j]] = A[(size_t)i * ns + j];
        bx2[2 * r] = bx[2 * i]; bx2[2 * r + 1] = bx[2 * i + 1];
        lh2[2 * r] = lh[2 * i]; lh2[2 * r + 1] = lh[2 * i + 1];
        if (findex) f2[r] = findex[i] >= 0 ? map[findex[i]] : -1;
        if (w) w2[r] = w[i];
      }
      // copies of the full problem too, so both solves start from the same kind of data
      std::vector<double> A1(A, A + (size_t)n * ns), bx1(bx, bx + 2 * n), lh1(lh, lh + 2 * n), w1(n, 0.0);
      std::vector<int> f1(findex ? findex : f2.data(), findex ? findex + n : f2.data());
      void* saved = arena[0];
      double t0 = now();
      real(a, m, A2.data(), bx2.data(), w ? w2.data() : nullptr, nub2, lh2.data(), findex ? f2.data() : nullptr);
      double t1 = now();
      arena[0] = saved;
      real(a, n, A1.data(), bx1.data(), w ? w1.data() : nullptr, nub, lh1.data(), findex ? f1.data() : nullptr);
      double t2 = now();
      arena[0] = saved;
      t_red += t1 - t0; t_full += t2 - t1; rows_full += n; rows_red += m; ++calls;
    } else {
      ++skipped;
    }
  }
  real(a, n, A, bx, w, nub, lh, findex);
}
__attribute__((destructor)) static void report() {
  fprintf(stderr, "LCPDROP drop %u minn %u: %ld calls (%ld skipped), mean rows %.1f -> %.1f, full %.1f us/call, reduced %.1f us/call, ratio %.3f\n",
          DROP, MINN, calls, skipped, rows_full / calls, rows_red / calls, 1e6 * t_full / calls, 1e6 * t_red / calls, t_red / t_full);
}
