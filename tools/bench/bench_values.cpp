// Values pass between nodes by pointer: sharing an image costs the same at any size.
#include <benchmark/benchmark.h>

#include "visatec/engine/builtin_types.hpp"

static void BM_ValueShareImage(benchmark::State& state) {
  visatec::Value image = visatec::Value::make(cv::Mat(int(state.range(0)), int(state.range(0)), CV_8UC3));
  for (auto _ : state) {
    visatec::Value copy = image;
    benchmark::DoNotOptimize(copy.raw());
  }
}
BENCHMARK(BM_ValueShareImage)->Arg(64)->Arg(2048);
