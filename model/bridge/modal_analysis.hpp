#pragma once
// Undamped natural modes of the bridge: K φ = ω² M φ with the lumped (diagonal) M.

#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "model/bridge/bridge.hpp"

namespace monovbi {

/// The motion that carries most of a mode's kinetic energy.
enum class ModeKind { vertical, lateral, torsional, axial, pier };
std::string_view to_string(ModeKind kind);

struct Mode {
  double frequency_hz = 0.0;
  ModeKind kind = ModeKind::vertical;
  /// Shares of the modal mass φᵀMφ = 1 in the girder's vertical (uz, θy), lateral (uy, θz),
  /// torsional (θx) and axial (ux) DOFs, and in the piers and cap beams; they sum to 1.
  double vertical_share = 0, lateral_share = 0, torsional_share = 0, axial_share = 0, pier_share = 0;
  Vector shape;  ///< mass-normalised, over the bridge's unknowns
};

/// A request beyond what the modal analysis accepts (too many modes, none of a kind within
/// the search's bound): bad input, not a failure of the solver.
class ModeLimitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The most modes one bridge's modal analysis computes: the Lanczos basis holds about twice
/// as many vectors of the bridge's size.
inline constexpr int kMaxModes = 1000;

/// The lowest modes of one bridge, kept: asking for more later extends the set (deflated
/// against the modes already found) instead of starting again. Shift-invert Lanczos
/// (Spectra) on M^-½ K M^-½ with a sparse LDLᵀ factorization, so the cost grows about
/// linearly with the unknowns; a Sturm count (the inertia of a second factorization)
/// proves that no mode below the highest returned one was missed, repeated frequencies of
/// identical spans included. Bridges with few unknowns beside the count use a dense solver.
class LowestModes {
 public:
  explicit LowestModes(const Bridge& bridge);
  ~LowestModes();
  LowestModes(const LowestModes&) = delete;
  LowestModes& operator=(const LowestModes&) = delete;

  /// The lowest `count` modes (all of them when the bridge has fewer unknowns), ascending.
  /// Throws ModeLimitError above kMaxModes.
  std::vector<Mode> lowest(int count);

 private:
  struct Eigenproblem;
  const Bridge& bridge_;
  std::unique_ptr<Eigenproblem> problem_;
};

/// The lowest `count` modes, ascending (LowestModes).
std::vector<Mode> modal_analysis(const Bridge& bridge, int count);

}  // namespace monovbi
