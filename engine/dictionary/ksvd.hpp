#pragma once
// Dictionary learning by approximate K-SVD (Aharon, Elad and Bruckstein 2006;
// the fast variant of Rubinstein, Zibulevsky and Elad 2008): alternate batch
// OMP of all training signals with a sweep of rank-1 atom updates. With
// `grow`, the dictionary is enlarged between rounds of iterations until the
// residual drops below a target accuracy (Digne, Chaine and Valette, 4.3).
//
// Deterministic: the same signals and options give a bit-identical result.
// Unlike plain K-SVD, a signal whose new OMP code fits worse than its
// previous (updated) code keeps the previous one, so with target_rms = 0 the
// RMS history never increases.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "engine/dictionary/sparse_code.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

struct KsvdOptions {
  int atoms = 64;        // d, starting dictionary size
  int sparsity = 8;      // T, at most this many atoms per signal
  int iterations = 10;   // OMP + atom-update sweeps (per round when growing)
  double target_rms = 0; // per-sample RMS at which OMP stops early; 0: T only
  std::uint64_t seed = 1;
  bool grow = false;           // add atoms between rounds (see below)
  int max_atoms = 256;         // grow never exceeds this many atoms
  double grow_target_rms = 0;  // grow until the RMS is at most this
};

struct KsvdResult {
  // k by d, unit-norm columns. No atom is ever placed parallel to another
  // (|cos| > kParallelCosine); only k = 1 leaves no other choice.
  Eigen::MatrixXd dictionary;
  std::vector<SparseCode> codes;  // n codes of the training signals over it
  // Per iteration: the per-sample RMS residual sqrt(||Y - DX||_F^2 / (k n))
  // after its atom update, and the number of atoms during it.
  std::vector<double> rms_history;
  std::vector<int> atom_history;
  double rms = 0;  // RMS residual of `codes` over `dictionary`
};

// Learns a dictionary for the columns of signals (k by n, finite, n >= 1).
// initial_atoms (k by m, m <= options.atoms): fixed starting atoms, e.g. the
// constant and tilt patches; they are normalised and then updated like any
// other atom. The rest of the start is distinct nonzero training signals in
// a seeded random order, then seeded random directions if the signals run
// out. Atoms left unused by OMP are replaced by the worst-represented
// training signals.
//
// grow: after each round of `iterations` sweeps, while the RMS exceeds
// grow_target_rms and the dictionary has fewer than max_atoms atoms, add
// ceil(d/4) atoms (capped at max_atoms) from the residuals of the
// worst-represented signals and run another round.
//
// Throws InvalidArgument for bad options or inputs, LimitExceeded for more
// atoms than BatchOmp::kMaxAtoms.
// run_pieces: how the sparse coding of the signals, piece by piece, runs
// (empty: serially, on the calling thread).
KsvdResult learn_dictionary(const Eigen::MatrixXd& signals, const KsvdOptions& options,
                            const Eigen::MatrixXd* initial_atoms = nullptr,
                            const PieceRunner& run_pieces = {});

}  // namespace sspc::engine
