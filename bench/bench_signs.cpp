// Placeholder: benchmarks are being written (issue 4).
#include <benchmark/benchmark.h>
