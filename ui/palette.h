#pragma once
/// @file
/// The plot colours shared by the design plots (ui/plots_widget.cpp) and the trade-off view
/// (ui/tradeoff_view.cpp): matplotlib's "tab10" hues, which read on light and dark backgrounds
/// alike. The trade-off's family curves take blue, orange, green, purple, brown in that order.

#include <QColor>

namespace waterbed::ui {

/// |Q|, |S| with the DOB and the attenuation area (design plots); the first trade-off family.
inline constexpr QColor kBlue(0x1f, 0x77, 0xb4);
/// The phase of Q; the second trade-off family.
inline constexpr QColor kOrange(0xff, 0x7f, 0x0e);
/// The robust-stability bound; the trade-off's "meets the specification" area, third family.
inline constexpr QColor kGreen(0x2c, 0xa0, 0x2c);
/// |1 - z^-m Q|, its ln, the amplification area, the worst case; the trade-off's current design.
inline constexpr QColor kRed(0xd6, 0x27, 0x28);
/// The baseline |S_o| and the zero line; the trade-off's specification marker (darkened).
inline constexpr QColor kGrey(0x7f, 0x7f, 0x7f);
/// Snapshot "B" of the design plots; the fourth trade-off family.
inline constexpr QColor kPurple(0x94, 0x67, 0xbd);
/// The quantized design (issue 17); the fifth trade-off family.
inline constexpr QColor kBrown(0x8c, 0x56, 0x4b);

}  // namespace waterbed::ui
