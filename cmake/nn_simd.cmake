# AVX2 + FMA for the neural-network library (uavsim_nn) when both the compiler and the CPU that builds
# have them: float GEMMs run about twice as fast. Checked by compiling and running a program (a build for
# another machine turns it off with -DUAVSIM_NN_SIMD=OFF). EIGEN_MAX_ALIGN_BYTES=16 keeps Eigen's ABI that
# of the SSE2 code that includes the same headers (Eigen's documented way to mix SIMD levels): objects
# allocated on one side are freed on the other, and no side assumes 32-byte-aligned data.

option(UAVSIM_NN_SIMD "Compile uavsim_nn with -mavx2 -mfma where the compiler and this CPU support them" ON)
set(UAVSIM_NN_SIMD_FLAGS "")
if(UAVSIM_NN_SIMD AND NOT CMAKE_CROSSCOMPILING)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma")
  check_cxx_source_runs([=[
    #include <immintrin.h>
    int main() {
      if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return 1;
      float out[8];
      const __m256 one = _mm256_set1_ps(1.0f);
      _mm256_storeu_ps(out, _mm256_fmadd_ps(one, one, one));
      return out[7] == 2.0f ? 0 : 1;
    }]=] UAVSIM_NN_HAVE_AVX2_FMA)
  unset(CMAKE_REQUIRED_FLAGS)
  if(UAVSIM_NN_HAVE_AVX2_FMA)
    set(UAVSIM_NN_SIMD_FLAGS -mavx2 -mfma)
  endif()
endif()
