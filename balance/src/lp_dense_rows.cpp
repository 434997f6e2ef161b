// The dense-row layout of the constraint matrix that the pricing (price_columns in
// lp_basis.cpp) runs on: the dense rows row-major, each column's dense-row entries first, and a
// row-wise copy of the other entries. Built once per problem by lp_end().
#include <cstddef>

#include "lp_internal.hpp"

namespace balance::lp_detail {

// Picks the dense rows (a non-zero in at least half of the columns, the first max_dense_rows
// of them), copies them row-major and moves each column's dense-row entries to its front (in
// row order), so that a column's sum over its entries runs in the same order as the dense
// products. No dense rows if a column repeats a row more often than the scratch can hold.
void build_dense_rows(LpWorkspace& ws) {
  ws.dense_rows = 0;
  const int m = ws.rows, n = ws.cols;
  for (int j = 0; j < n; ++j) ws.sparse_start[j] = ws.col_start[j];
  if (ws.max_dense_rows == 0 || n < 16) return;
  int* slot = ws.nonzero;  // per row: non-zero count, then its dense index or -1
  for (int i = 0; i < m; ++i) slot[i] = 0;
  for (int k = 0; k < ws.nonzeros; ++k) slot[ws.row_index[k]]++;
  for (int j = 0; j < n; ++j)
    if (ws.col_start[j + 1] - ws.col_start[j] > m) return;
  for (int i = 0; i < m; ++i) {
    const bool dense = 2 * slot[i] >= n && ws.dense_rows < ws.max_dense_rows;
    slot[i] = dense ? ws.dense_rows : -1;
    if (dense) ws.dense_row[ws.dense_rows++] = i;
  }
  if (ws.dense_rows == 0) return;
  const std::size_t ns = static_cast<std::size_t>(n);
  for (std::size_t k = 0; k < static_cast<std::size_t>(ws.dense_rows) * ns; ++k)
    ws.dense_value[k] = 0.0;
  int* tmp_row = ws.work_perm_cols;  // m entries: a column has at most m here
  double* tmp_val = ws.scratch;
  for (int j = 0; j < n; ++j) {
    const int a = ws.col_start[j], b = ws.col_start[j + 1];
    // One pass: the dense values, and whether the column is already in the wanted order (the
    // usual case: columns are added row by row).
    bool ordered = true, seen_sparse = false;
    int last_dense_row = -1, dense_count = 0;
    for (int k = a; k < b; ++k) {
      const int r = ws.row_index[k];
      const int d = slot[r];
      if (d < 0) {
        seen_sparse = true;
        continue;
      }
      ws.dense_value[static_cast<std::size_t>(d) * ns + static_cast<std::size_t>(j)] += ws.value[k];
      if (seen_sparse || r <= last_dense_row) ordered = false;
      last_dense_row = r;
      ++dense_count;
    }
    ws.sparse_start[j] = a + dense_count;
    if (ordered) continue;
    // Reorder: dense entries first (sorted by row), then the others in their order.
    int c = 0;
    for (int pass = 0; pass < 2; ++pass) {
      for (int k = a; k < b; ++k) {
        if ((slot[ws.row_index[k]] >= 0) != (pass == 0)) continue;
        tmp_row[c] = ws.row_index[k];
        tmp_val[c++] = ws.value[k];
      }
    }
    for (int u = 1; u < dense_count; ++u) {
      for (int t = u; t > 0 && tmp_row[t - 1] > tmp_row[t]; --t) {
        const int r = tmp_row[t];
        tmp_row[t] = tmp_row[t - 1];
        tmp_row[t - 1] = r;
        const double v = tmp_val[t];
        tmp_val[t] = tmp_val[t - 1];
        tmp_val[t - 1] = v;
      }
    }
    for (int t = 0; t < c; ++t) {
      ws.row_index[a + t] = tmp_row[t];
      ws.value[a + t] = tmp_val[t];
    }
  }
  // Row-wise copy of the other entries (counting sort by row; columns in increasing order).
  int* start = ws.sparse_row_start;
  for (int i = 0; i <= m; ++i) start[i] = 0;
  for (int j = 0; j < n; ++j)
    for (int k = ws.sparse_start[j]; k < ws.col_start[j + 1]; ++k) start[ws.row_index[k] + 1]++;
  for (int i = 0; i < m; ++i) start[i + 1] += start[i];
  int* fill = ws.nonzero;  // slot no longer needed
  for (int i = 0; i < m; ++i) fill[i] = start[i];
  for (int j = 0; j < n; ++j) {
    for (int k = ws.sparse_start[j]; k < ws.col_start[j + 1]; ++k) {
      const int at = fill[ws.row_index[k]]++;
      ws.sparse_col[at] = j;
      ws.sparse_val[at] = ws.value[k];
    }
  }
  // The rows whose other entries are 1.0 in consecutive columns (x 1.0 is exact: adding the
  // multiplier itself gives the same bits).
  for (int i = 0; i < m; ++i) {
    const int a = start[i], b = start[i + 1];
    bool unit = b > a;
    for (int k = a; k < b && unit; ++k)
      unit = ws.sparse_val[k] == 1.0 && ws.sparse_col[k] == ws.sparse_col[a] + (k - a);
    ws.unit_run_col[i] = unit ? ws.sparse_col[a] : -1;
  }
}

}  // namespace balance::lp_detail
