// One macro for host/device code, as pbrt-v4's PBRT_CPU_GPU and NanoVDB's
// __hostdev__: every algorithm in core/ and variants/ is written once and
// compiled by g++ for the CPU and by nvcc for the GPU.
#pragma once

#if defined(__CUDACC__)
#define OCT_HOSTDEV __host__ __device__
#define OCT_INLINE __forceinline__
// Unrolled per-axis loops index Vec3/Int3 with constants, which keeps them
// in registers instead of local memory.
#define OCT_UNROLL _Pragma("unroll")
#else
#define OCT_HOSTDEV
#define OCT_INLINE inline
#define OCT_UNROLL
#endif
