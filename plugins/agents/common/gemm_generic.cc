// The generic variant of gemm.h's kernels (compile flags in CMakeLists.txt).
#include "gemm.h"

#define SPOTTER_GEMM_NS generic
#define SPOTTER_GEMM_W 4
#define SPOTTER_GEMM_MV 2
#define SPOTTER_GEMM_NR 6
#include "gemm_impl.inc"
