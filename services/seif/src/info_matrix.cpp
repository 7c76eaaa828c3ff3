#include "reloc/seif/info_matrix.h"

#include <cassert>

namespace reloc::seif {

int InfoMatrix::AddVariable(int dim) {
  assert(dim == 2 || dim == 3);
  dims_.push_back(dim);
  offsets_.push_back(total_dim_);
  rows_.emplace_back();
  total_dim_ += dim;
  return size() - 1;
}

Eigen::MatrixXd InfoMatrix::Gather(const std::vector<int>& vars) const {
  std::vector<int> local(vars.size());
  int n = 0;
  for (std::size_t a = 0; a < vars.size(); ++a) {
    local[a] = n;
    n += dims_[vars[a]];
  }
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t a = 0; a < vars.size(); ++a) {
    const Row& r = rows_[vars[a]];
    for (std::size_t b = 0; b < vars.size(); ++b) {
      const auto it = r.find(vars[b]);
      if (it == r.end()) continue;
      dense.block(local[a], local[b], dims_[vars[a]], dims_[vars[b]]) =
          it->second.topLeftCorner(dims_[vars[a]], dims_[vars[b]]);
    }
  }
  return dense;
}

void InfoMatrix::Scatter(const std::vector<int>& vars,
                         const Eigen::MatrixXd& dense,
                         double drop_below) {
  std::vector<int> local(vars.size());
  int n = 0;
  for (std::size_t a = 0; a < vars.size(); ++a) {
    local[a] = n;
    n += dims_[vars[a]];
  }
  for (std::size_t a = 0; a < vars.size(); ++a) {
    for (std::size_t b = 0; b < vars.size(); ++b) {
      const int i = vars[a];
      const int j = vars[b];
      const auto part = dense.block(local[a], local[b], dims_[i], dims_[j]);
      if (i != j && part.cwiseAbs().maxCoeff() <= drop_below) {
        rows_[i].erase(j);
        continue;
      }
      Block block = Block::Zero();
      block.topLeftCorner(dims_[i], dims_[j]) = part;
      rows_[i][j] = block;
    }
  }
}

Eigen::MatrixXd InfoMatrix::Gather(const std::vector<int>& vars, BlockCache* cache) {
  const std::size_t count = vars.size();
  cache->vars = vars;
  cache->blocks.assign(count * count, nullptr);
  std::vector<int> local(count);
  int n = 0;
  for (std::size_t a = 0; a < count; ++a) {
    local[a] = n;
    n += dims_[vars[a]];
  }
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t a = 0; a < count; ++a) {
    Row& r = rows_[vars[a]];
    for (std::size_t b = 0; b < count; ++b) {
      const auto it = r.find(vars[b]);
      if (it == r.end()) continue;
      cache->blocks[a * count + b] = &it->second;
      dense.block(local[a], local[b], dims_[vars[a]], dims_[vars[b]]) =
          it->second.topLeftCorner(dims_[vars[a]], dims_[vars[b]]);
    }
  }
  return dense;
}

void InfoMatrix::Scatter(const BlockCache& cache, const Eigen::MatrixXd& dense, double drop_below) {
  const std::vector<int>& vars = cache.vars;
  const std::size_t count = vars.size();
  int row_at = 0;
  for (std::size_t a = 0; a < count; ++a) {
    const int i = vars[a];
    int col_at = 0;
    for (std::size_t b = 0; b < count; ++b) {
      const int j = vars[b];
      const auto part = dense.block(row_at, col_at, dims_[i], dims_[j]);
      col_at += dims_[j];
      Block* stored = cache.blocks[a * count + b];
      if (i != j && part.cwiseAbs().maxCoeff() <= drop_below) {
        if (stored != nullptr) rows_[i].erase(j);
        continue;
      }
      if (stored == nullptr) stored = &rows_[i].try_emplace(j, Block::Zero()).first->second;
      stored->topLeftCorner(dims_[i], dims_[j]) = part;
    }
    row_at += dims_[i];
  }
}

void InfoMatrix::AddBlock(int i, int j, const Eigen::MatrixXd& block) {
  Block& ij = rows_[i].try_emplace(j, Block::Zero()).first->second;
  ij.topLeftCorner(dims_[i], dims_[j]) += block;
  if (i == j) return;
  Block& ji = rows_[j].try_emplace(i, Block::Zero()).first->second;
  ji.topLeftCorner(dims_[j], dims_[i]) += block.transpose();
}

void InfoMatrix::Erase(int i, int j) {
  rows_[i].erase(j);
  rows_[j].erase(i);
}

Eigen::MatrixXd InfoMatrix::ToDense() const {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(total_dim_, total_dim_);
  for (int i = 0; i < size(); ++i) {
    for (const auto& [j, block] : rows_[i]) {
      dense.block(offsets_[i], offsets_[j], dims_[i], dims_[j]) =
          block.topLeftCorner(dims_[i], dims_[j]);
    }
  }
  return dense;
}

}  // namespace reloc::seif
