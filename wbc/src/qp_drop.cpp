// Drops from the working set of the Goldfarb-Idnani solver (see qp_gi_solver.hpp): R's columns
// shifted and its upper triangle restored by Givens rotations of its rows, applied to J's
// columns as well.
#include <cstring>

#include "qp_gi_solver.hpp"

namespace wbc::qp_detail {

// Removes working-set entry k: shifts the columns of R, then restores the upper triangle
// with rotations of rows (j, j+1), j = k.., applied to the columns (j, j+1) of J as well.
// The rotations are found and applied to R first, then to J by runs of consecutive rotations
// on the same rows, as in rotate_trailing(): each row takes the whole run at once, its entry of
// column j + 1 carried in a register, with exactly the operations of the rotations one after
// the other.
void GiSolver::drop(int k) {
  set_state(w_.active[k], kFree);
  for (int j = k; j + 1 < q_; ++j) {
    const double* src = rcol(j + 1);
    double* dst = rcol(j);
    std::memcpy(dst, src, sizeof(double) * static_cast<std::size_t>(j + 2));
    w_.active[j] = w_.active[j + 1];
    w_.u_mult[j] = w_.u_mult[j + 1];
  }
  --q_;
  double* cs = w_.rot_cs;
  double* sn = w_.rot_sn;
  int* rlo = w_.rot_lo;
  int* rhi = w_.rot_hi;
  std::uint8_t* applied = w_.rot_applied;
  for (int j = k; j < q_; ++j) {
    applied[j] = 0;
    double* rj = rcol(j);
    const double b = rj[j + 1];
    if (b == 0.0) continue;
    const Rotation rot = rotation_by_division(rj[j], b);
    const double c = rot.cs, s = rot.sn;
    rj[j] = rot.h;
    rj[j + 1] = 0.0;
    for (int col = j + 1; col < q_; ++col) {
      double* rc = rcol(col);
      const double va = rc[j], vb = rc[j + 1];
      rc[j] = c * va + s * vb;
      rc[j + 1] = c * vb - s * va;
    }
    cs[2 * j] = cs[2 * j + 1] = c;
    sn[2 * j] = sn[2 * j + 1] = s;
    merge_rows(j, j + 1);
    rlo[j] = jfirst(j + 1);
    rhi[j] = jend(j + 1);
    applied[j] = 1;
  }
  const std::ptrdiff_t stride = n_;
  int bottom = k;
  while (bottom < q_) {
    if (!applied[bottom]) {
      ++bottom;
      continue;
    }
    // The run bottom, bottom + 1, ..., top: applied, on rows [lo, hi).
    const int lo = rlo[bottom], hi = rhi[bottom];
    int top = bottom;
    while (top + 1 < q_ && applied[top + 1] && rlo[top + 1] == lo && rhi[top + 1] == hi) ++top;
    double* first_col = jcol(bottom);
    double* end_col = jcol(top + 1);
    int i = lo;
#ifdef __SSE2__
    for (; i + 8 <= hi; i += 8) {
      __m128d c0 = _mm_loadu_pd(first_col + i), c1 = _mm_loadu_pd(first_col + i + 2);
      __m128d c2 = _mm_loadu_pd(first_col + i + 4), c3 = _mm_loadu_pd(first_col + i + 6);
      double* col = first_col + i;  // column j, row i
      for (int j = bottom; j <= top; ++j, col += stride) {
        const double* next = col + stride;  // column j + 1
        const __m128d c = _mm_load_pd(cs + 2 * j), s = _mm_load_pd(sn + 2 * j);
        const __m128d b0 = _mm_loadu_pd(next), b1 = _mm_loadu_pd(next + 2);
        const __m128d b2 = _mm_loadu_pd(next + 4), b3 = _mm_loadu_pd(next + 6);
        _mm_storeu_pd(col, _mm_add_pd(_mm_mul_pd(c, c0), _mm_mul_pd(s, b0)));
        _mm_storeu_pd(col + 2, _mm_add_pd(_mm_mul_pd(c, c1), _mm_mul_pd(s, b1)));
        _mm_storeu_pd(col + 4, _mm_add_pd(_mm_mul_pd(c, c2), _mm_mul_pd(s, b2)));
        _mm_storeu_pd(col + 6, _mm_add_pd(_mm_mul_pd(c, c3), _mm_mul_pd(s, b3)));
        c0 = _mm_sub_pd(_mm_mul_pd(c, b0), _mm_mul_pd(s, c0));
        c1 = _mm_sub_pd(_mm_mul_pd(c, b1), _mm_mul_pd(s, c1));
        c2 = _mm_sub_pd(_mm_mul_pd(c, b2), _mm_mul_pd(s, c2));
        c3 = _mm_sub_pd(_mm_mul_pd(c, b3), _mm_mul_pd(s, c3));
      }
      _mm_storeu_pd(end_col + i, c0);
      _mm_storeu_pd(end_col + i + 2, c1);
      _mm_storeu_pd(end_col + i + 4, c2);
      _mm_storeu_pd(end_col + i + 6, c3);
    }
    for (; i + 2 <= hi; i += 2) {
      __m128d c0 = _mm_loadu_pd(first_col + i);
      double* col = first_col + i;
      for (int j = bottom; j <= top; ++j, col += stride) {
        const __m128d c = _mm_load_pd(cs + 2 * j), s = _mm_load_pd(sn + 2 * j);
        const __m128d b0 = _mm_loadu_pd(col + stride);
        _mm_storeu_pd(col, _mm_add_pd(_mm_mul_pd(c, c0), _mm_mul_pd(s, b0)));
        c0 = _mm_sub_pd(_mm_mul_pd(c, b0), _mm_mul_pd(s, c0));
      }
      _mm_storeu_pd(end_col + i, c0);
    }
#endif
    for (; i < hi; ++i) {
      double carry = first_col[i];
      double* col = first_col;
      for (int j = bottom; j <= top; ++j, col += stride) {
        const double b = col[i + stride];
        col[i] = cs[2 * j] * carry + sn[2 * j] * b;
        carry = cs[2 * j] * b - sn[2 * j] * carry;
      }
      end_col[i] = carry;
    }
    bottom = top + 1;
  }
}

}  // namespace wbc::qp_detail
