#pragma once
// The single-precision peak this CPU reaches in practice: every thread runs
// independent chains of 8-wide fused multiply-adds (AVX2 + FMA) from
// registers, with no memory traffic. The ceiling any GEMM on the same
// threads can approach, so GEMM speeds can be read as fractions of it.

#include <immintrin.h>

#include <chrono>
#include <optional>
#include <thread>
#include <vector>

namespace patchseg::bench {

namespace detail {

// Multiply-adds of `rounds` x 12 chains x 8 lanes; returns a value that
// depends on every chain so that the compiler keeps them all.
__attribute__((target("avx2,fma"))) inline float fma_chains(long rounds) {
  // 12 chains hide the FMA latency (4-5 cycles) on two pipes.
  __m256 acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = _mm256_set1_ps(static_cast<float>(i));
  const __m256 scale = _mm256_set1_ps(0.999999f), shift = _mm256_set1_ps(1e-6f);
  for (long r = 0; r < rounds; ++r) {
    for (int i = 0; i < 12; ++i) acc[i] = _mm256_fmadd_ps(acc[i], scale, shift);
  }
  __m256 sum = acc[0];
  for (int i = 1; i < 12; ++i) sum = _mm256_add_ps(sum, acc[i]);
  float lanes[8];
  _mm256_storeu_ps(lanes, sum);
  return lanes[0] + lanes[7];
}

}  // namespace detail

// GFLOP/s of `threads` threads running the chains for about `seconds`
// (the best of three tries); nullopt where the CPU lacks AVX2 or FMA.
inline std::optional<double> cpu_fma_peak_gflops(int threads, double seconds = 0.5) {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return std::nullopt;
  constexpr double kFlopsPerRound = 12 * 8 * 2;
  long rounds = 1 << 20;
  // Calibrate one thread's rounds to the requested time.
  for (;;) {
    const auto start = std::chrono::steady_clock::now();
    volatile float sink = detail::fma_chains(rounds);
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
    for (int t = 0; t < threads; ++t) workers.emplace_back([&, t] { sinks[t] = detail::fma_chains(rounds); });
    for (auto& w : workers) w.join();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::max(best, threads * rounds * kFlopsPerRound / elapsed * 1e-9);
  }
  return best;
}

}  // namespace patchseg::bench
