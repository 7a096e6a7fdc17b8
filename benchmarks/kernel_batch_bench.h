#pragma once
// The Batch/<pair>/<count>/<engine> rows of kernel_bench
// (kernel_batch_bench.cpp).

namespace clearance::bench {

/// Registers the batched-kernel rows with Google Benchmark; call before
/// benchmark::Initialize.
void register_batch_benchmarks();

}  // namespace clearance::bench
