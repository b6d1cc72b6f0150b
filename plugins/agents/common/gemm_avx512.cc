// The avx512 variant of gemm.h's kernels (compile flags in CMakeLists.txt).
#include "gemm.h"

#define SPOTTER_GEMM_NS avx512
#define SPOTTER_GEMM_W 16
#define SPOTTER_GEMM_MV 4
#define SPOTTER_GEMM_NR 6
#include "gemm_impl.inc"
