#pragma once
// A symmetric block-sparse matrix over the SEIF's variables: the robot pose (variable 0, 3
// dimensions) and landmarks (variables 1.., 2 dimensions each). Each row keeps only its non-zero
// blocks, so the cost of touching a variable is proportional to its links, not to the map.
// Blocks are stored in 3x3 fixed-size matrices (the top-left dim_i x dim_j part is used), both
// (i, j) and (j, i) = (i, j)^T, so that a variable's neighbours are one row away.

#include <Eigen/Core>
#include <unordered_map>
#include <vector>

namespace reloc::seif {

class InfoMatrix {
 public:
  using Block = Eigen::Matrix3d;
  using Row = std::unordered_map<int, Block>;

  // Adds a variable of dimension 2 or 3 with no links; returns its index.
  int AddVariable(int dim);
  int size() const { return static_cast<int>(rows_.size()); }
  int dim(int v) const { return dims_[v]; }
  // Offset of variable v in the stacked state vector.
  int offset(int v) const { return offsets_[v]; }
  int total_dim() const { return total_dim_; }

  const Row& row(int v) const { return rows_[v]; }
  bool Linked(int i, int j) const { return rows_[i].count(j) > 0; }
  // Stored blocks, both triangles and the diagonal (memory: each holds a 3x3 of doubles).
  std::size_t block_count() const {
    std::size_t count = 0;
    for (const auto& r : rows_) count += r.size();
    return count;
  }

  // Gathers the dense symmetric sub-matrix over `vars` (in that order).
  Eigen::MatrixXd Gather(const std::vector<int>& vars) const;
  // Replaces every block (i, j) with i, j in `vars` by the corresponding part of `dense`; blocks
  // whose largest entry is at most `drop_below` in magnitude are removed (off-diagonal only).
  void Scatter(const std::vector<int>& vars, const Eigen::MatrixXd& dense, double drop_below);

  // The same pair for an update that rewrites the whole sub-matrix it read: Gather remembers where
  // each block lives (unordered_map elements never move), so Scatter writes in place and hashes
  // only for blocks that appear or vanish. Any other change to the matrix in between invalidates
  // `cache`.
  struct BlockCache {
    std::vector<int> vars;
    std::vector<Block*> blocks;  // vars.size()^2, row-major; nullptr where no block was stored
  };
  Eigen::MatrixXd Gather(const std::vector<int>& vars, BlockCache* cache);
  void Scatter(const BlockCache& cache, const Eigen::MatrixXd& dense, double drop_below);
  // Adds `block` (dim_i x dim_j) to (i, j) and its transpose to (j, i).
  void AddBlock(int i, int j, const Eigen::MatrixXd& block);
  void Erase(int i, int j);

  Eigen::MatrixXd ToDense() const;  // tests and exact recovery of small problems

 private:
  std::vector<int> dims_;
  std::vector<int> offsets_;
  std::vector<Row> rows_;
  int total_dim_ = 0;
};

}  // namespace reloc::seif
