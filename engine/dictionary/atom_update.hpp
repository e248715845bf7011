#pragma once
// The dictionary-update half of approximate K-SVD (Rubinstein, Zibulevsky and
// Elad, 2008). For each atom j in turn, with I the signals whose codes use j,
// g the row of X for atom j restricted to I, and E = Y_I - D X_I + d_j g^T
// the residual of those signals without atom j:
//   d_j <- E g / ||E g||,   g <- E^T d_j
// which is one power-iteration step towards the rank-1 SVD of E. Each step
// minimises ||E - d g^T|| over one factor with the other fixed, so the total
// error never increases. E is never formed: E g = Y_I g - D (X_I g) with the
// j entry of X_I g left out, and E^T d = Y_I^T d - X_I^T (D^T d) likewise.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/dictionary/sparse_code.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// One sweep over all atoms, in index order.
//   signals:    k by n training signals Y.
//   dictionary: k by d, updated in place; an atom with users ends unit-norm,
//               an atom without users (or whose E g vanishes) keeps its
//               direction.
//   codes:      n codes over `dictionary`; supports are kept, values are
//               updated in place. Throws InvalidArgument for a code that
//               names an atom out of range or twice.
//   run:        how each atom's users, in fixed pieces, are gathered and
//               refitted (the result is the same however).
void update_atoms(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                  Eigen::MatrixXd& dictionary, std::vector<SparseCode>& codes,
                  const PieceRunner& run = {});

// How many codes use each atom: d counts.
std::vector<std::uint32_t> atom_usage(const std::vector<SparseCode>& codes,
                                      Eigen::Index atom_count);

// ||y_i - D x_i||^2 for every column, formed explicitly.  signals: k by n.
std::vector<double> residual_norms_sq(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                                      const Eigen::MatrixXd& dictionary,
                                      std::span<const SparseCode> codes);

}  // namespace sspc::engine
