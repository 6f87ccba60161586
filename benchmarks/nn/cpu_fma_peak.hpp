#pragma once
// The single-precision peak this CPU reaches in practice: every thread runs
// independent chains of fused multiply-adds from registers, with no memory
// traffic, 16 wide (AVX-512) where the CPU has it, else 8 wide (AVX2 + FMA).
// The ceiling any kernel on the same threads can approach, so GEMM and
// convolution speeds can be read as fractions of it.

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace patchseg::bench {

namespace detail {

// Multiply-adds of `rounds` x 12 chains (enough to hide the FMA latency on
// two pipes) x the lanes of V; returns a value that depends on every chain so
// that the compiler keeps them all. acc * scale + shift is one expression,
// which GCC and Clang contract into one FMA instruction.
template <typename V>
inline __attribute__((always_inline)) float fma_chains(long rounds) {
  constexpr int kChains = 12;
  V acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = V{} + static_cast<float>(i);
  const V scale = V{} + 0.999999f, shift = V{} + 1e-6f;
  for (long r = 0; r < rounds; ++r) {
    for (int i = 0; i < kChains; ++i) acc[i] = acc[i] * scale + shift;
  }
  V sum = acc[0];
  for (int i = 1; i < kChains; ++i) sum += acc[i];
  return sum[0] + sum[sizeof(V) / sizeof(float) - 1];
}

typedef float Float8 __attribute__((vector_size(32)));
typedef float Float16 __attribute__((vector_size(64)));
constexpr double kFlopsPerRound8 = 12 * 8 * 2;
constexpr double kFlopsPerRound16 = 12 * 16 * 2;

__attribute__((target("avx2,fma"))) inline float fma_chains_avx2(long rounds) { return fma_chains<Float8>(rounds); }
__attribute__((target("avx512f"))) inline float fma_chains_avx512(long rounds) { return fma_chains<Float16>(rounds); }

}  // namespace detail

struct FmaPeak {
  std::string isa;  // "avx512f" or "avx2"
  double gflops;
};

// GFLOP/s of `threads` threads running the chains for about `seconds`
// (the best of three tries) with the widest FMAs the CPU has; nullopt where
// it has neither AVX-512 nor AVX2 and FMA.
inline std::optional<FmaPeak> cpu_fma_peak(int threads, double seconds = 0.5) {
  const bool avx512 = __builtin_cpu_supports("avx512f");
  if (!avx512 && (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma"))) return std::nullopt;
  const auto chains = avx512 ? detail::fma_chains_avx512 : detail::fma_chains_avx2;
  const double flops_per_round = avx512 ? detail::kFlopsPerRound16 : detail::kFlopsPerRound8;
  long rounds = 1 << 20;
  // Calibrate one thread's rounds to the requested time.
  for (;;) {
    const auto start = std::chrono::steady_clock::now();
    volatile float sink = chains(rounds);
    (void)sink;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > 0.05) {
      rounds = static_cast<long>(rounds * seconds / elapsed);
      break;
    }
    rounds *= 4;
  }
  double best = 0.0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::vector<std::thread> workers;
    std::vector<float> sinks(threads);
    const auto start = std::chrono::steady_clock::now();
    for (int t = 0; t < threads; ++t) workers.emplace_back([&, t] { sinks[t] = chains(rounds); });
    for (auto& w : workers) w.join();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::max(best, threads * rounds * flops_per_round / elapsed * 1e-9);
  }
  return FmaPeak{avx512 ? "avx512f" : "avx2", best};
}

}  // namespace patchseg::bench
