#pragma once
// Where new K-SVD atoms come from: the caller's fixed starting atoms, distinct
// training signals in a seeded random order, the worst-represented signals or
// their residuals, and as a last resort seeded random directions. Every
// placed atom is unit-norm and not parallel to another live atom.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/dictionary/prng.hpp"
#include "engine/dictionary/sparse_code.hpp"

namespace sspc::engine {

// Two unit atoms with |<a, b>| above this count as the same atom.
inline constexpr double kParallelCosine = 1.0 - 1e-6;

// The columns of a dictionary under construction; `live` marks those that
// already hold an atom (others are free to be filled).
class AtomSlots {
 public:
  AtomSlots(Eigen::MatrixXd& dictionary, std::vector<unsigned char> live);

  // Normalises candidate (k samples) into `column` and marks it live, unless
  // it is zero or parallel to a live atom; returns whether it was placed.
  bool try_place(Eigen::Index column, const double* candidate);
  // A seeded random direction; duplicates are accepted only if none of a few
  // attempts is new (k = 1 has a single direction).
  void place_random(Eigen::Index column, Xoshiro256& rng);

 private:
  Eigen::MatrixXd& dictionary_;
  std::vector<unsigned char> live_;
  std::vector<double> unit_;
};

// Signal indices by decreasing residual, ties by increasing index.
std::vector<std::uint32_t> worst_first(const std::vector<double>& residual_sq);

// k by atoms. initial_atoms (k by m, m <= atoms) first, normalised; then
// training signals in a random order drawn from rng, skipping zero and
// duplicate ones; random directions if signals run out. Throws
// InvalidArgument for a zero, non-finite or repeated initial atom.
Eigen::MatrixXd seed_dictionary(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                                const Eigen::MatrixXd* initial_atoms, Eigen::Index atoms,
                                Xoshiro256& rng);

// Replaces every atom with usage 0 by the normalised worst-represented
// signal not yet an atom. Returns how many atoms were replaced.
std::size_t replace_unused_atoms(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                                 const std::vector<double>& residual_sq,
                                 const std::vector<std::uint32_t>& usage,
                                 Eigen::MatrixXd& dictionary, Xoshiro256& rng);

// Appends `count` atoms: the normalised residuals y_i - D x_i of the
// worst-represented signals.
void add_atoms_from_residuals(const Eigen::Ref<const Eigen::MatrixXd>& signals,
                              const std::vector<SparseCode>& codes,
                              const std::vector<double>& residual_sq, Eigen::Index count,
                              Eigen::MatrixXd& dictionary, Xoshiro256& rng);

}  // namespace sspc::engine
