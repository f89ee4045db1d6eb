// Flush-to-zero for the calling thread while an object of this class lives.
//
// Subnormal doubles (below 2.2e-308) cost tens to hundreds of cycles per
// operation on x86 instead of one. Kernel matrices at small lengthscales are
// full of them (exp(-r²/2) underflows gradually), and the products of the
// likelihood's gradient make more: on the UR10 data one likelihood
// evaluation (N = 1000) took up to 2.1× as long at lengthscales where 1-4 %
// of the kernel values are subnormal, and flat with the flush
// (benchmarks/gp_fit_bench.py).
// Their values are 300 orders of magnitude below the kernel's scale, so
// reading them as 0 changes no result a double can show.
//
// The floating-point control register is per thread: the flag affects the
// thread that made the object (and, on Linux, threads it starts meanwhile,
// which copy the register), never a thread already running; the destructor
// puts back exactly what was there (nesting is fine). x86-64 (SSE: FTZ and DAZ) and AArch64 (FPCR.FZ)
// flush; on other targets the object does nothing and active() is false.
// Cost: two register writes per object; use it around O(N²) or larger work,
// not per kernel value.
#pragma once

#include <cstdint>

#if defined(__x86_64__) || defined(_M_X64) || defined(__SSE2__)
#include <xmmintrin.h>
#define MYOCTL_FLUSH_SUBNORMALS_X86 1
#endif

namespace myoctl {

class FlushSubnormals {
 public:
  FlushSubnormals() : saved_(read()) { write(saved_ | kFlushBits); }
  ~FlushSubnormals() { write(saved_); }
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

  // Whether this target flushes (else the object is a no-op).
  static constexpr bool active() { return kFlushBits != 0; }

 private:
#if defined(MYOCTL_FLUSH_SUBNORMALS_X86)
  // MXCSR bit 15 flush-to-zero (results), bit 6 denormals-are-zero (inputs).
  static constexpr std::uint64_t kFlushBits = (1u << 15) | (1u << 6);
  static std::uint64_t read() { return _mm_getcsr(); }
  static void write(std::uint64_t v) { _mm_setcsr(static_cast<unsigned int>(v)); }
#elif defined(__aarch64__)
  // FPCR bit 24: flush-to-zero for inputs and results.
  static constexpr std::uint64_t kFlushBits = std::uint64_t{1} << 24;
  static std::uint64_t read() {
    std::uint64_t v;
    __asm__ __volatile__("mrs %0, fpcr" : "=r"(v));
    return v;
  }
  static void write(std::uint64_t v) { __asm__ __volatile__("msr fpcr, %0" : : "r"(v)); }
#else
  static constexpr std::uint64_t kFlushBits = 0;
  static std::uint64_t read() { return 0; }
  static void write(std::uint64_t) {}
#endif

  std::uint64_t saved_;
};

}  // namespace myoctl
