#pragma once
/// @file
/// Flat indices of the simulator's small row-major matrices, computed in std::size_t so that no
/// int product is widened after the fact (bugprone-implicit-widening-of-multiplication-result).

#include <cstddef>

namespace waterbed::sim {

/// Index of element (row, col) of a row-major matrix with `cols` columns; all three >= 0.
inline std::size_t rowMajor(int row, int col, int cols) {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(col);
}

}  // namespace waterbed::sim
