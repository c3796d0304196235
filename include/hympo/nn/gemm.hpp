/// @file gemm.hpp
/// `gemm()`: C += alpha * op(A) * op(B) on column-major data through Eigen's own blocked GEMM
/// kernel, with the packing buffers held in a caller-owned `GemmWorkspace`. Eigen's operator*
/// allocates (and frees) its packing buffers on the heap on every large product; with a
/// workspace, a product of a size seen before allocates nothing.
///
/// Header-only by default. With `HYMPO_COMPILED_KERNELS` defined (CMake: link
/// `hympo::kernels`), `gemm<float>` and with it all of Eigen's blocked GEMM and GEMV kernels
/// are compiled once in `src/hympo_kernels.cpp` instead of in every translation unit that
/// trains a network (docs/benchmarks.md, "Build times"). Everything here lives in an inline
/// namespace named after the SIMD instruction set Eigen compiles for, so a program whose files
/// were compiled for another `-march` than the kernels library fails to link, naming the
/// instruction set, instead of mixing two blockings of one buffer.
///
/// With `HYMPO_BLAS_OPENBLAS` defined (CMake: `-DHYMPO_BLAS=openblas`, which links hympo::blas
/// into every hympo target; cmake/hympo_blas.cmake) the products go to OpenBLAS's sgemm/sgemv
/// (dgemm/dgemv for double) instead, single-threaded per call: the first call sets OpenBLAS to
/// one thread for the process (openblas_set_num_threads(1)), and the learner's thread pool
/// gives each of its tasks its own call, so results do not depend on the learner's thread
/// count. The workspace is then unused (OpenBLAS packs into its own buffers). The inline
/// namespace's name carries the backend too (`isa_avx512_fma_openblas`).
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "hympo/core/linkage.hpp"
#include "hympo/core/types.hpp"

#if HYMPO_BLAS_OPENBLAS
#include <cblas.h>

#include <type_traits>
#define HYMPO_KERNELS_NAME(isa) isa##_openblas
#else
#define HYMPO_KERNELS_NAME(isa) isa
#endif

// The instruction set of Eigen's packets in this translation unit (Eigen/Core defines the
// EIGEN_VECTORIZE_* macros from the compiler's -m flags).
#if defined(EIGEN_DONT_VECTORIZE) || !defined(EIGEN_VECTORIZE)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_scalar)
#elif defined(EIGEN_VECTORIZE_AVX512) && defined(EIGEN_VECTORIZE_FMA)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_avx512_fma)
#elif defined(EIGEN_VECTORIZE_AVX512)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_avx512)
#elif defined(EIGEN_VECTORIZE_AVX2) && defined(EIGEN_VECTORIZE_FMA)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_avx2_fma)
#elif defined(EIGEN_VECTORIZE_AVX2)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_avx2)
#elif defined(EIGEN_VECTORIZE_AVX)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_avx)
#elif defined(EIGEN_VECTORIZE_SSE4_2)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_sse4_2)
#elif defined(EIGEN_VECTORIZE_SSE)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_sse2)
#elif defined(EIGEN_VECTORIZE_NEON)
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_neon)
#else
#define HYMPO_KERNELS_ISA HYMPO_KERNELS_NAME(isa_other)
#endif

namespace hympo::nn {
inline namespace HYMPO_KERNELS_ISA {

/// Packing buffers for gemm(); grows to the largest product it has served, then never allocates.
template <class S>
class GemmWorkspace : public Eigen::internal::level3_blocking<S, S> {
 public:
  /// Sets the blocking for an m x k times k x n product and makes the buffers big enough.
  void prepare(Index m, Index n, Index k) {
    this->m_kc = k;
    this->m_mc = m;
    this->m_nc = n;
    Eigen::internal::computeProductBlockingSizes<S, S, 1>(this->m_kc, this->m_mc, this->m_nc, Index(1));
    const Index size_a = this->m_kc * this->m_mc;
    const Index size_b = this->m_kc * this->m_nc;
    if (a_.size() < size_a) a_.resize(size_a);
    if (b_.size() < size_b) b_.resize(size_b);
    this->m_blockA = a_.data();
    this->m_blockB = b_.data();
  }
  Index bytes() const { return (a_.size() + b_.size()) * static_cast<Index>(sizeof(S)); }
  /// Grows the buffers to at least `other`'s: workspaces of a thread pool's workers share their
  /// sizes after each parallel region, so whichever worker runs a task later finds its buffers
  /// big enough (no allocation after warm-up, however the tasks were handed out).
  void grow_to(const GemmWorkspace& other) {
    if (a_.size() < other.a_.size()) a_.resize(other.a_.size());
    if (b_.size() < other.b_.size()) b_.resize(other.b_.size());
  }

 private:
  VectorXT<S> a_, b_;
};

namespace detail {
template <class S, int LhsOrder, int RhsOrder>
void gemm_run(Index m, Index n, Index k, const S* a, Index lda, const S* b, Index ldb, S* c, Index ldc, S alpha,
              GemmWorkspace<S>& ws) {
  Eigen::internal::general_matrix_matrix_product<Index, S, LhsOrder, false, S, RhsOrder, false, Eigen::ColMajor,
                                                 1>::run(m, n, k, a, lda, b, ldb, c, 1, ldc, alpha, ws, nullptr);
}

// m == 1 or n == 1. Vectors are read through strided maps (a row of a column-major matrix has
// stride ld); the matrix operand is mapped with its leading dimension.
template <class S>
void gemv(bool trans_a, bool trans_b, Index m, Index n, Index k, S alpha, const S* a, Index lda, const S* b, Index ldb,
          S* c, Index ldc) {
  using Mat = Eigen::Map<const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>, 0, Eigen::OuterStride<>>;
  using Vec = Eigen::Map<const Eigen::Matrix<S, Eigen::Dynamic, 1>, 0, Eigen::InnerStride<>>;
  using OutVec = Eigen::Map<Eigen::Matrix<S, Eigen::Dynamic, 1>, 0, Eigen::InnerStride<>>;
  if (m == 1) {
    // c^T (n) += alpha op(B)^T (n x k) op(A)^T (k): op(A) is a 1 x k row.
    const Vec av(a, k, Eigen::InnerStride<>(trans_a ? 1 : lda));
    OutVec cv(c, n, Eigen::InnerStride<>(ldc));
    if (!trans_b)
      cv.noalias() += alpha * (Mat(b, k, n, Eigen::OuterStride<>(ldb)).transpose() * av);
    else
      cv.noalias() += alpha * (Mat(b, n, k, Eigen::OuterStride<>(ldb)) * av);
  } else {
    // c (m) += alpha op(A) (m x k) op(B) (k): op(B) is a k x 1 column.
    const Vec bv(b, k, Eigen::InnerStride<>(trans_b ? ldb : 1));
    OutVec cv(c, m, Eigen::InnerStride<>(1));
    if (!trans_a)
      cv.noalias() += alpha * (Mat(a, m, k, Eigen::OuterStride<>(lda)) * bv);
    else
      cv.noalias() += alpha * (Mat(a, k, m, Eigen::OuterStride<>(lda)).transpose() * bv);
  }
}
}  // namespace detail

#if HYMPO_BLAS_OPENBLAS
namespace detail {
// OpenBLAS at one thread per call, set once for the process before the first product.
inline void blas_single_thread() {
  static const bool once = (openblas_set_num_threads(1), true);
  (void)once;
}

template <class S>
void blas_gemm(bool trans_a, bool trans_b, Index m, Index n, Index k, S alpha, const S* a, Index lda, const S* b,
               Index ldb, S* c, Index ldc) {
  static_assert(std::is_same_v<S, float> || std::is_same_v<S, double>,
                "hympo::nn::gemm: OpenBLAS takes float or double");
  blas_single_thread();
  using I = blasint;
  const auto op = [](bool t) { return t ? CblasTrans : CblasNoTrans; };
  auto gemv = [](CBLAS_TRANSPOSE t, Index rows, Index cols, S al, const S* A, Index ld, const S* x, Index incx, S* y,
                 Index incy) {
    if constexpr (std::is_same_v<S, float>)
      cblas_sgemv(CblasColMajor, t, I(rows), I(cols), al, A, I(ld), x, I(incx), 1.0f, y, I(incy));
    else
      cblas_dgemv(CblasColMajor, t, I(rows), I(cols), al, A, I(ld), x, I(incx), 1.0, y, I(incy));
  };
  if (m == 1) {
    // c^T (n, stride ldc) += alpha op(B)^T op(A)^T: op(A) is a 1 x k row (stride lda, or 1 when
    // A is stored k x 1); op(B)^T is B^T (B stored k x n) or B (stored n x k).
    gemv(trans_b ? CblasNoTrans : CblasTrans, trans_b ? n : k, trans_b ? k : n, alpha, b, ldb, a, trans_a ? 1 : lda, c,
         ldc);
  } else if (n == 1) {
    // c (m) += alpha op(A) op(B): op(B) is a k x 1 column (stride 1, or ldb when B is 1 x k).
    gemv(op(trans_a), trans_a ? k : m, trans_a ? m : k, alpha, a, lda, b, trans_b ? ldb : 1, c, 1);
  } else if constexpr (std::is_same_v<S, float>) {
    cblas_sgemm(CblasColMajor, op(trans_a), op(trans_b), I(m), I(n), I(k), alpha, a, I(lda), b, I(ldb), 1.0f, c,
                I(ldc));
  } else {
    cblas_dgemm(CblasColMajor, op(trans_a), op(trans_b), I(m), I(n), I(k), alpha, a, I(lda), b, I(ldb), 1.0, c, I(ldc));
  }
}
}  // namespace detail
#endif

/// C (m x n) += alpha * op(A) * op(B), where op(X) is X or X^T. A, B and C are column-major
/// with leading dimensions lda, ldb, ldc; op(A) is m x k and op(B) is k x n.
template <class S>
void gemm(bool trans_a, bool trans_b, Index m, Index n, Index k, S alpha, const S* a, Index lda, const S* b, Index ldb,
          S* c, Index ldc, GemmWorkspace<S>& ws) {
  if (m == 0 || n == 0 || k == 0) return;
#if HYMPO_BLAS_OPENBLAS
  if constexpr (std::is_same_v<S, float> || std::is_same_v<S, double>) {
    (void)ws;
    detail::blas_gemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, c, ldc);
    return;
  }
#endif
  if (m == 1 || n == 1) {  // a matrix-vector product: Eigen's GEMV reads the matrix once, no packing
    detail::gemv(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, c, ldc);
    return;
  }
  ws.prepare(m, n, k);
  constexpr int C = Eigen::ColMajor, R = Eigen::RowMajor;
  if (!trans_a && !trans_b)
    detail::gemm_run<S, C, C>(m, n, k, a, lda, b, ldb, c, ldc, alpha, ws);
  else if (trans_a && !trans_b)
    detail::gemm_run<S, R, C>(m, n, k, a, lda, b, ldb, c, ldc, alpha, ws);
  else if (!trans_a && trans_b)
    detail::gemm_run<S, C, R>(m, n, k, a, lda, b, ldb, c, ldc, alpha, ws);
  else
    detail::gemm_run<S, R, R>(m, n, k, a, lda, b, ldb, c, ldc, alpha, ws);
}

/// Eigen-object form: c += alpha * op(a) * op(b). Operands are plain matrices, Maps or blocks
/// (anything with data() and strides, unit inner stride). A row-major operand (e.g. Eigen's
/// 1 x N `Matrix<S, 1, Dynamic>`, which is always row-major) is read as the transpose of a
/// column-major one; c must be column-major.
template <class S, class MA, class MB, class MC>
void gemm(MC& c, const MA& a, bool trans_a, const MB& b, bool trans_b, S alpha, GemmWorkspace<S>& ws) {
  static_assert((int(Eigen::internal::traits<MA>::Flags) & int(Eigen::DirectAccessBit)) &&
                    (int(Eigen::internal::traits<MB>::Flags) & int(Eigen::DirectAccessBit)),
                "hympo::nn::gemm / network inputs: pass a matrix, Map or block (memory), not an expression; "
                "evaluate it into a MatrixX first");
  static_assert(!MC::IsRowMajor || MC::RowsAtCompileTime == 1 || MC::ColsAtCompileTime == 1,
                "hympo::nn::gemm: the output must be column-major");
  const Index m = trans_a ? a.cols() : a.rows();
  const Index k = trans_a ? a.rows() : a.cols();
  const Index n = trans_b ? b.rows() : b.cols();
  eigen_assert((trans_b ? b.cols() : b.rows()) == k && c.rows() == m && c.cols() == n);
  eigen_assert(a.innerStride() == 1 && b.innerStride() == 1);
  // Column stride of the output: for a row-major vector shape, consecutive columns are 1 apart.
  const Index ldc = MC::IsRowMajor ? (c.rows() == 1 ? 1 : c.outerStride()) : c.outerStride();
  eigen_assert(!MC::IsRowMajor || c.rows() == 1);
  gemm(trans_a != bool(MA::IsRowMajor), trans_b != bool(MB::IsRowMajor), m, n, k, alpha, a.data(), a.outerStride(),
       b.data(), b.outerStride(), c.data(), ldc, ws);
}

#if HYMPO_INSTANTIATIONS
// Compiled once, in the kernels library (core/linkage.hpp, src/hympo_kernels.cpp).
HYMPO_INSTANTIATION template void gemm<float>(bool, bool, Index, Index, Index, float, const float*, Index, const float*,
                                              Index, float*, Index, GemmWorkspace<float>&);
#endif

}  // namespace HYMPO_KERNELS_ISA
}  // namespace hympo::nn
