#pragma once
// What a column of tyres.csv holds (docs/output.md): a tyre's radial force against its
// surface (compression positive: a low one is a tyre unloading), or one of a running tyre's
// signed forces in the surface's plane, its cornering force (".lateral") and, when the train's
// speed changes, its longitudinal force (".longitudinal"). "The lowest tyre force" means the
// lowest radial one; the signed forces are reported apart from it.

#include <string_view>

namespace monovbi {

enum class TyreForce { radial, lateral, longitudinal };

/// The kind of a tyres.csv column other than t, from the suffix of its name.
inline TyreForce tyre_force_of(std::string_view column) {
  if (column.ends_with(".lateral")) return TyreForce::lateral;
  if (column.ends_with(".longitudinal")) return TyreForce::longitudinal;
  return TyreForce::radial;
}

inline const char* to_string(TyreForce kind) {
  switch (kind) {
    case TyreForce::radial: return "radial";
    case TyreForce::lateral: return "lateral";
    case TyreForce::longitudinal: return "longitudinal";
  }
  return "";
}

}  // namespace monovbi
