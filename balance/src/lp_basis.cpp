// The simplex's basis and its dense inverse: the logical starting basis, Gauss-Jordan
// refactorisation, the product-form update after a pivot, and the products with B^-1 (ftran,
// duals, basic values, row products). The pricing and the ratio test are in lp_solver.cpp.
#include <cmath>
#include <cstddef>
#include <cstring>

#include "lp_internal.hpp"

namespace balance::lp_detail {
namespace {

// Two doubles, GCC's vector extension (SSE2 on x86-64, NEON on aarch64), and a lane mask.
using Double2 = double __attribute__((vector_size(16)));
using Mask2 = long long __attribute__((vector_size(16)));

double* binv_col(LpWorkspace& ws, int k) {
  return ws.binv + static_cast<std::size_t>(k) * static_cast<std::size_t>(ws.rows);
}

// The number of entries of v[0..n) that are not 0.0 (a NaN counts), two per compare: a lane's
// mask is -1 where true.
int count_nonzeros(const double* v, int n) {
  const Double2 zero = {0.0, 0.0};
  Mask2 count = {0, 0};
  int j = 0;
  for (; j + 1 < n; j += 2) {
    Double2 pair;
    std::memcpy(&pair, v + j, sizeof pair);
    count -= pair != zero;
  }
  int total = static_cast<int>(count[0] + count[1]);
  if (j < n) total += v[j] != 0.0 ? 1 : 0;
  return total;
}

}  // namespace

namespace {

// out_i (= 0.0 if Init) += a_k B^-1[i][r_k] for K entries (r_k, a_k) of a column, in order:
// one load and store of out per K products.
template <bool Init, int K>
void ftran_pass(const LpWorkspace& ws, const int* row, const double* a, double* out) {
  const int m = ws.rows;
  const double* col[K];
  for (int k = 0; k < K; ++k)
    col[k] = ws.binv + static_cast<std::size_t>(row[k]) * static_cast<std::size_t>(m);
  for (int i = 0; i < m; ++i) {
    double o = Init ? 0.0 : out[i];
    for (int k = 0; k < K; ++k) o = o + a[k] * col[k][i];
    out[i] = o;
  }
}

// out = sum_k a_k B^-1[.][r_k] over count entries, added in order from 0.0 (0 entries: zeros).
void binv_combination(const LpWorkspace& ws, const int* row, const double* a, int count,
                      double* out) {
  if (count == 0) {
    for (int i = 0; i < ws.rows; ++i) out[i] = 0.0;
    return;
  }
  int k = 0;
  bool first = true;
  for (; k + 3 < count; k += 4, first = false) {
    if (first)
      ftran_pass<true, 4>(ws, row + k, a + k, out);
    else
      ftran_pass<false, 4>(ws, row + k, a + k, out);
  }
  for (; k + 1 < count; k += 2, first = false) {
    if (first)
      ftran_pass<true, 2>(ws, row + k, a + k, out);
    else
      ftran_pass<false, 2>(ws, row + k, a + k, out);
  }
  for (; k < count; ++k, first = false) {
    if (first)
      ftran_pass<true, 1>(ws, row + k, a + k, out);
    else
      ftran_pass<false, 1>(ws, row + k, a + k, out);
  }
}

}  // namespace

// alpha = B^-1 a_j, summed over the column's entries in order (as entry by entry from 0.0).
void ftran(LpWorkspace& ws, int j, double* out) {
  if (j >= ws.cols) {
    const int r = j - ws.cols;
    const double a = -1.0;
    binv_combination(ws, &r, &a, 1, out);
    return;
  }
  const int begin = ws.col_start[j];
  binv_combination(ws, ws.row_index + begin, ws.value + begin, ws.col_start[j + 1] - begin, out);
}

// y = B^-T c_B.
void compute_duals(LpWorkspace& ws) {
  // y_k = sum_i c_B[i] B^-1[i][k]: only the rows with a non-zero basic cost contribute, and in
  // the balance LPs only a handful of basic variables have a cost.
  const int m = ws.rows;
  const std::size_t ms = static_cast<std::size_t>(m);
  for (int k = 0; k < m; ++k) ws.dual[k] = 0.0;
  for (int i = 0; i < m; ++i) {
    const double ci = ws.basic_cost[i];
    if (ci == 0.0) continue;
    const double* row = ws.binv + i;
    for (int k = 0; k < m; ++k) ws.dual[k] += ci * row[static_cast<std::size_t>(k) * ms];
  }
}

namespace {

// out[r] (and abs_out[r], if not null) += sum_j a_rj w_j (|a_rj w_j|) for the 2 P dense rows
// d, d + 1, ...: rows d + 2p and d + 2p + 1 in the two lanes of sum p, in column order.
template <int P>
void dense_row_sums(const LpWorkspace& ws, int d, const double* w, double* out, double* abs_out) {
  const int n = ws.cols;
  const std::size_t ns = static_cast<std::size_t>(n);
  const double* a[2 * P];
  int r[2 * P];
  Double2 sum[P], abs_sum[P];
  for (int k = 0; k < 2 * P; ++k) {
    a[k] = ws.dense_value + static_cast<std::size_t>(d + k) * ns;
    r[k] = ws.dense_row[d + k];
  }
  for (int p = 0; p < P; ++p) {
    sum[p] = Double2{out[r[2 * p]], out[r[2 * p + 1]]};
    abs_sum[p] =
        abs_out != nullptr ? Double2{abs_out[r[2 * p]], abs_out[r[2 * p + 1]]} : Double2{0.0, 0.0};
  }
  if (abs_out == nullptr) {
    for (int j = 0; j < n; ++j) {
      const Double2 wj = {w[j], w[j]};
      for (int p = 0; p < P; ++p) sum[p] += Double2{a[2 * p][j], a[2 * p + 1][j]} * wj;
    }
  } else {
    const Mask2 magnitude = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
    for (int j = 0; j < n; ++j) {
      const Double2 wj = {w[j], w[j]};
      for (int p = 0; p < P; ++p) {
        const Double2 t = Double2{a[2 * p][j], a[2 * p + 1][j]} * wj;
        sum[p] += t;
        abs_sum[p] += reinterpret_cast<Double2>(reinterpret_cast<Mask2>(t) & magnitude);  // |t|
      }
    }
    for (int p = 0; p < P; ++p) {
      abs_out[r[2 * p]] = abs_sum[p][0];
      abs_out[r[2 * p + 1]] = abs_sum[p][1];
    }
  }
  for (int p = 0; p < P; ++p) {
    out[r[2 * p]] = sum[p][0];
    out[r[2 * p + 1]] = sum[p][1];
  }
}

}  // namespace

void accumulate_row_products(const LpWorkspace& ws, const double* w, double* out, double* abs_out) {
  const int n = ws.cols;
  // Column-wise over the non-zeros of w when they are few (most nonbasics at a zero bound),
  // else row-wise: vectorised loads of the dense rows and no scattered stores.
  int nonzeros = n;
  if (ws.dense_rows > 0) {
    nonzeros = count_nonzeros(w, n);
  }
  if (ws.dense_rows == 0 || 4 * nonzeros < n) {
    for (int j = 0; j < n; ++j) {
      const double wj = w[j];
      if (wj == 0.0) continue;
      for (int k = ws.col_start[j]; k < ws.col_start[j + 1]; ++k) {
        const double t = ws.value[k] * wj;
        out[ws.row_index[k]] += t;
        if (abs_out != nullptr) abs_out[ws.row_index[k]] += std::fabs(t);
      }
    }
    return;
  }
  // A dense row holds every entry of its row (zeros where a column has none: adding a zero
  // product changes no sum), the row-wise copy every entry of the others, both in column order.
  const std::size_t ns = static_cast<std::size_t>(n);
  int d = 0;
  // Two rows at a time, one in each lane, and up to three such pairs per pass over the columns
  // (independent sums): each lane's sums run in column order, as below.
  for (; d + 5 < ws.dense_rows; d += 6) dense_row_sums<3>(ws, d, w, out, abs_out);
  for (; d + 1 < ws.dense_rows; d += 2) dense_row_sums<1>(ws, d, w, out, abs_out);
  for (; d < ws.dense_rows; ++d) {
    const double* a = ws.dense_value + static_cast<std::size_t>(d) * ns;
    const int r = ws.dense_row[d];
    double sum = out[r];
    if (abs_out == nullptr) {
      for (int j = 0; j < n; ++j) sum += a[j] * w[j];
    } else {
      double abs_sum = abs_out[r];
      for (int j = 0; j < n; ++j) {
        const double t = a[j] * w[j];
        sum += t;
        abs_sum += std::fabs(t);
      }
      abs_out[r] = abs_sum;
    }
    out[r] = sum;
  }
  for (int i = 0; i < ws.rows; ++i) {
    double sum = out[i];
    double abs_sum = abs_out != nullptr ? abs_out[i] : 0.0;
    for (int k = ws.sparse_row_start[i]; k < ws.sparse_row_start[i + 1]; ++k) {
      const double t = ws.sparse_val[k] * w[ws.sparse_col[k]];
      sum += t;
      abs_sum += std::fabs(t);
    }
    out[i] = sum;
    if (abs_out != nullptr) abs_out[i] = abs_sum;
  }
}

namespace {

// x_B = -B^-1 (N x_N): every row satisfies A x - s = 0. Leaves N x_N in ws.scratch and, if
// abs_nx is not null, adds sum_j |a_ij x_j| over the nonbasic structurals to abs_nx[i].
void basic_values(LpWorkspace& ws, double* abs_nx) {
  const int m = ws.rows;
  const int cols = ws.cols;
  for (int i = 0; i < m; ++i) ws.scratch[i] = 0.0;
  if (ws.dense_rows == 0) {
    const int n = total_vars(ws);
    for (int j = 0; j < n; ++j) {
      if (ws.state[j] == VarState::kBasic) continue;
      const double xj = ws.x[j];
      if (xj == 0.0) continue;
      if (j >= cols) {
        ws.scratch[j - cols] += -1.0 * xj;
        continue;
      }
      for (int k = ws.col_start[j]; k < ws.col_start[j + 1]; ++k) {
        const double t = ws.value[k] * xj;
        ws.scratch[ws.row_index[k]] += t;
        if (abs_nx != nullptr) abs_nx[ws.row_index[k]] += std::fabs(t);
      }
    }
  } else {
    double* x_n = ws.col_scratch;  // x of the nonbasic structurals, 0 for the basic ones
    for (int j = 0; j < cols; ++j) x_n[j] = ws.x[j];
    for (int i = 0; i < m; ++i)
      if (ws.basis[i] < cols) x_n[ws.basis[i]] = 0.0;
    accumulate_row_products(ws, x_n, ws.scratch, abs_nx);
    // The logicals last (after every structural, as in column order): column -e_i.
    for (int i = 0; i < m; ++i) {
      const int j = cols + i;
      if (ws.state[j] == VarState::kBasic) continue;
      const double xj = ws.x[j];
      if (xj != 0.0) ws.scratch[i] += -1.0 * xj;
    }
  }
  // alpha = -B^-1 scratch over the non-zeros of scratch (0.0 - t is 0.0 + -t, bit for bit).
  int* rows = ws.nonzero;
  double* negated = ws.work_lu;  // refactorisation scratch, free here
  int count = 0;
  for (int k = 0; k < m; ++k) {
    if (ws.scratch[k] == 0.0) continue;
    rows[count] = k;
    negated[count++] = -ws.scratch[k];
  }
  binv_combination(ws, rows, negated, count, ws.alpha);
  for (int i = 0; i < m; ++i) ws.x[ws.basis[i]] = ws.alpha[i];
  ws.values_fresh = true;
}

}  // namespace

void compute_basic_values(LpWorkspace& ws) { basic_values(ws, nullptr); }

namespace {
// r += B x_B (r holds N x_N already) and, when kWithScale, abs_ax += |a_ij x_j| over the
// basic structurals: the residual of A x - s = 0 and its scale.
template <bool kWithScale>
void add_basic_products(const LpWorkspace& ws, double* r, double* abs_ax) {
  const int cols = ws.cols;
  for (int k = 0; k < ws.rows; ++k) {
    const int j = ws.basis[k];
    const double xj = ws.x[j];
    if (j >= cols) {
      r[j - cols] += -1.0 * xj;
      continue;
    }
    for (int e = ws.col_start[j]; e < ws.col_start[j + 1]; ++e) {
      const double t = ws.value[e] * xj;
      r[ws.row_index[e]] += t;
      if constexpr (kWithScale) abs_ax[ws.row_index[e]] += std::fabs(t);
    }
  }
}
}  // namespace

double compute_basic_values_checked(LpWorkspace& ws) {
  const int m = ws.rows;
  const int cols = ws.cols;
  double* abs_ax = ws.rho;
  for (int i = 0; i < m; ++i) abs_ax[i] = 0.0;
  basic_values(ws, abs_ax);
  // A x - s = N x_N (kept in scratch) + B x_B, and its scale sum_j |a_ij x_j| + |s_i|.
  double* r = ws.scratch;
  add_basic_products<true>(ws, r, abs_ax);
  double worst = 0.0;
  for (int i = 0; i < m; ++i) {
    const double e = std::fabs(r[i]) / (1.0 + std::fabs(ws.x[cols + i]) + abs_ax[i]);
    worst = e > worst ? e : worst;  // as fmax: a NaN is passed over
  }
  return worst;
}

bool compute_basic_values_accurate(LpWorkspace& ws, double tolerance) {
  const int m = ws.rows;
  const int cols = ws.cols;
  basic_values(ws, nullptr);
  // The residual as in compute_basic_values_checked, relative to 1 + |s_i| only: a smaller
  // denominator, so a quotient at least as large (the same rounded division): within the
  // tolerance here means within it there too (a NaN passes both).
  double* r = ws.scratch;
  add_basic_products<false>(ws, r, nullptr);
  bool within = true;
  for (int i = 0; i < m; ++i)
    within &= !(std::fabs(r[i]) / (1.0 + std::fabs(ws.x[cols + i])) > tolerance);
  if (within) return true;
  // Else the full scale decides; the basic values it recomputes are the same bits.
  return !(compute_basic_values_checked(ws) > tolerance);
}

void place_nonbasic(LpWorkspace& ws, int j) {
  ws.values_fresh = false;
  const double lo = ws.lower[j], hi = ws.upper[j];
  if (lo == hi) {
    ws.state[j] = VarState::kFixed;
    ws.x[j] = lo;
  } else if (std::isfinite(lo)) {
    if (ws.state[j] == VarState::kAtUpper && std::isfinite(hi)) {
      ws.x[j] = hi;
    } else {
      ws.state[j] = VarState::kAtLower;
      ws.x[j] = lo;
    }
  } else if (std::isfinite(hi)) {
    ws.state[j] = VarState::kAtUpper;
    ws.x[j] = hi;
  } else {
    ws.state[j] = VarState::kFree;
    ws.x[j] = 0.0;
  }
  set_move_weights(ws, j);
}

void set_logical_basis(LpWorkspace& ws) {
  const int m = ws.rows;
  const int n = total_vars(ws);
  for (int j = 0; j < n; ++j) {
    ws.basis_position[j] = -1;
    if (j < ws.cols) {
      ws.state[j] = VarState::kAtLower;
      place_nonbasic(ws, j);
    }
  }
  for (int i = 0; i < m; ++i) {
    const int j = ws.cols + i;
    ws.basis[i] = j;
    ws.basis_position[j] = i;
    ws.state[j] = VarState::kBasic;
    set_move_weights(ws, j);
  }
  // B = -I, so B^-1 = -I.
  const std::size_t mm = static_cast<std::size_t>(m) * static_cast<std::size_t>(m);
  for (std::size_t k = 0; k < mm; ++k) ws.binv[k] = 0.0;
  for (int i = 0; i < m; ++i) binv_col(ws, i)[i] = -1.0;
  ws.pivots_since_refactor = 0;
  ws.has_basis = true;
  ws.needs_refactor = false;
}

// Gauss-Jordan inversion of the basis matrix with partial pivoting. Returns false if singular.
bool refactor(LpWorkspace& ws) {
  const int m = ws.rows;
  const std::size_t ms = static_cast<std::size_t>(m);
  double* lu = ws.work_lu;  // column-major B
  for (std::size_t k = 0; k < ms * ms; ++k) lu[k] = 0.0;
  for (int i = 0; i < m; ++i) {
    for_column(ws, ws.basis[i], [&](int r, double a) {
      lu[static_cast<std::size_t>(r) + ms * static_cast<std::size_t>(i)] += a;
    });
  }
  double* inv = ws.binv;
  for (std::size_t k = 0; k < ms * ms; ++k) inv[k] = 0.0;
  for (int i = 0; i < m; ++i) inv[static_cast<std::size_t>(i) * (ms + 1)] = 1.0;
  // Row operations on [lu | inv] (both column-major), column by column. Bases are sparse
  // (many logical columns), so each elimination touches only the rows with a non-zero in the
  // pivot column and the columns with a non-zero in the pivot row.
  double scale = 0.0;
  for (std::size_t k = 0; k < ms * ms; ++k) {
    const double v = std::fabs(lu[k]);
    scale = v > scale ? v : scale;  // as fmax: a NaN is passed over
  }
  if (scale == 0.0) return m == 0;
  int* rows_nz = ws.nonzero;
  int* cols_nz = ws.work_perm_cols;
  for (int c = 0; c < m; ++c) {
    const std::size_t cs = static_cast<std::size_t>(c);
    const double* lcol = lu + ms * cs;
    int piv = -1;
    double best = 0.0;
    for (int r = c; r < m; ++r) {
      const double v = std::fabs(lcol[r]);
      if (v > best) {
        best = v;
        piv = r;
      }
    }
    if (piv < 0 || best <= 1e-13 * scale) return false;
    int ncols = 0;
    for (int k = 0; k < m; ++k) {
      const std::size_t ks = ms * static_cast<std::size_t>(k);
      if (piv != c) {
        double t = lu[cs + ks];
        lu[cs + ks] = lu[static_cast<std::size_t>(piv) + ks];
        lu[static_cast<std::size_t>(piv) + ks] = t;
        t = inv[cs + ks];
        inv[cs + ks] = inv[static_cast<std::size_t>(piv) + ks];
        inv[static_cast<std::size_t>(piv) + ks] = t;
      }
      if (lu[cs + ks] != 0.0 || inv[cs + ks] != 0.0) cols_nz[ncols++] = k;
    }
    const double p = lcol[c];
    for (int t = 0; t < ncols; ++t) {
      const std::size_t ks = ms * static_cast<std::size_t>(cols_nz[t]);
      lu[cs + ks] /= p;
      inv[cs + ks] /= p;
    }
    int nrows = 0;
    for (int r = 0; r < m; ++r) {
      if (r == c || lcol[r] == 0.0) continue;
      ws.scratch[nrows] = lcol[r];
      rows_nz[nrows++] = r;
    }
    for (int t = 0; t < ncols; ++t) {
      const std::size_t ks = ms * static_cast<std::size_t>(cols_nz[t]);
      const double lck = lu[cs + ks];
      const double ick = inv[cs + ks];
      for (int u = 0; u < nrows; ++u) {
        const std::size_t ri = static_cast<std::size_t>(rows_nz[u]) + ks;
        lu[ri] -= ws.scratch[u] * lck;
        inv[ri] -= ws.scratch[u] * ick;
      }
    }
  }
  ws.pivots_since_refactor = 0;
  ws.needs_refactor = false;
  ws.values_fresh = false;  // x_B is no longer what this inverse gives
  return true;
}

// Replaces basic variable at row r by entering variable q, alpha = B^-1 a_q: B^-1 <- E B^-1
// with the eta matrix E (identity but column r, -alpha_i / alpha_r and 1 / alpha_r there).
void update_inverse(LpWorkspace& ws, int r, const double* alpha) {
  const int m = ws.rows;
  const double ar = alpha[r];
  // Only the non-zeros of alpha change a column, and only columns with B^-1[r][k] != 0. With
  // a dense alpha (the usual case in the balance LPs) the columns are updated by a plain
  // contiguous loop, which the compiler vectorises; a sparse one by its index list.
  // The count first (two entries per compare), the index list only for a sparse alpha.
  int nnz = count_nonzeros(alpha, m) - (alpha[r] != 0.0 ? 1 : 0);
  const bool dense = 2 * nnz >= m;
  if (!dense) {
    nnz = 0;
    for (int i = 0; i < m; ++i)
      if (alpha[i] != 0.0 && i != r) ws.nonzero[nnz++] = i;
  }
  for (int k = 0; k < m; ++k) {
    double* col = binv_col(ws, k);
    const double v = col[r];
    if (v == 0.0) continue;
    const double f = v / ar;
    if (dense) {
      for (int i = 0; i < m; ++i) col[i] -= f * alpha[i];
    } else {
      for (int t = 0; t < nnz; ++t) col[ws.nonzero[t]] -= f * alpha[ws.nonzero[t]];
    }
    col[r] = f;
  }
  ws.pivots_since_refactor++;
}

namespace {

// out_j (= 0.0 if Init) += a_dj v_d for the K dense rows d, d + 1, ..., in row order.
template <bool Init, int K>
void dense_pass(const LpWorkspace& ws, int d, const double* v, double* out) {
  const int n = ws.cols;
  const std::size_t ns = static_cast<std::size_t>(n);
  const double* r[K];
  double vk[K];
  for (int k = 0; k < K; ++k) {
    r[k] = ws.dense_value + static_cast<std::size_t>(d + k) * ns;
    vk[k] = v[ws.dense_row[d + k]];
  }
  for (int j = 0; j < n; ++j) {
    double o = Init ? 0.0 : out[j];
    for (int k = 0; k < K; ++k) o = o + r[k][j] * vk[k];
    out[j] = o;
  }
}

}  // namespace

void price_columns(const LpWorkspace& ws, const double* v, double* out) {
  const int n = ws.cols;
  const int* col_start = ws.col_start;
  const int* row_index = ws.row_index;
  const double* value = ws.value;
  const VarState* state = ws.state;
  if (ws.dense_rows == 0) {
    for (int j = 0; j < n; ++j) {
      if (state[j] == VarState::kBasic) continue;
      double s = 0.0;
      for (int k = col_start[j]; k < col_start[j + 1]; ++k) s += value[k] * v[row_index[k]];
      out[j] = s;
    }
    return;
  }
  // Up to six rows per pass: fewer loads and stores of out. The additions stay in row order,
  // and the first pass starts each sum at 0.0 (the bits of one row at a time; no separate
  // zeroing pass, which a compiler turns into a memset).
  const int rows = ws.dense_rows;
  bool first = true;
  int d = 0;
  for (; d + 5 < rows; d += 6, first = false) {
    if (first)
      dense_pass<true, 6>(ws, d, v, out);
    else
      dense_pass<false, 6>(ws, d, v, out);
  }
  for (; d + 2 < rows; d += 3, first = false) {
    if (first)
      dense_pass<true, 3>(ws, d, v, out);
    else
      dense_pass<false, 3>(ws, d, v, out);
  }
  for (; d < rows; ++d, first = false) {
    if (first)
      dense_pass<true, 1>(ws, d, v, out);
    else
      dense_pass<false, 1>(ws, d, v, out);
  }
  // The other entries row by row (each column's in row order, as column_dot), skipping the
  // rows where v is zero.
  for (int i = 0; i < ws.rows; ++i) {
    const double vi = v[i];
    if (vi == 0.0) continue;
    const int a = ws.sparse_row_start[i], b = ws.sparse_row_start[i + 1];
    if (const int c = ws.unit_run_col[i]; c >= 0) {
      double* o = out + c;  // entries 1.0 in columns c, c + 1, ...: a contiguous add
      for (int k = 0; k < b - a; ++k) o[k] += vi;
      continue;
    }
    for (int k = a; k < b; ++k) out[ws.sparse_col[k]] += ws.sparse_val[k] * vi;
  }
}

// Residual of B alpha = a_q, relative: a cheap accuracy check of the inverse.
double ftran_residual(const LpWorkspace& ws, int q, const double* alpha, double* tmp) {
  const int m = ws.rows;
  for (int i = 0; i < m; ++i) tmp[i] = 0.0;
  double norm = 0.0;
  for (int i = 0; i < m; ++i) {
    const double ai = alpha[i];
    const double magnitude = std::fabs(ai);
    norm = magnitude > norm ? magnitude : norm;  // as fmax: a NaN is passed over
    if (ai == 0.0) continue;
    for_column(ws, ws.basis[i], [&](int r, double a) { tmp[r] += a * ai; });
  }
  for_column(ws, q, [&](int r, double a) { tmp[r] -= a; });
  double err = 0.0;
  for (int i = 0; i < m; ++i) {
    const double e = std::fabs(tmp[i]);
    err = e > err ? e : err;
  }
  return err / (1.0 + norm);
}

}  // namespace balance::lp_detail
