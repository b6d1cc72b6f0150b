// The avx2 variant of gemm.h's kernels (compile flags in CMakeLists.txt).
#include "gemm.h"

#define SPOTTER_GEMM_NS avx2
#define SPOTTER_GEMM_W 8
#define SPOTTER_GEMM_MV 2
#define SPOTTER_GEMM_NR 6
#include "gemm_impl.inc"
