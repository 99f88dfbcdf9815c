#pragma once
// The spellings of the SI units that summary.json's column_units gives the output files'
// columns: ASCII, as its units map writes them (docs/output.md).

#include <string_view>

namespace monovbi::si {

inline constexpr std::string_view second = "s";
inline constexpr std::string_view metre = "m";
inline constexpr std::string_view metre_per_second = "m/s";
inline constexpr std::string_view metre_per_second_squared = "m/s^2";
inline constexpr std::string_view radian = "rad";
inline constexpr std::string_view newton = "N";
inline constexpr std::string_view newton_metre = "N*m";

}  // namespace monovbi::si
