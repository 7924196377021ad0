#pragma once
// Key indices of io.KeysDown[]: GLFW's key codes, used by both platforms (the offscreen driver
// fills the same indices, so shortcuts and scripts work the same way in both).
namespace merge::gui::keys {
inline constexpr int kSpace = 32;
inline constexpr int kA = 65, kN = 78, kO = 79, kQ = 81, kS = 83, kY = 89, kZ = 90;
inline constexpr int kEscape = 256, kEnter = 257, kTab = 258, kBackspace = 259, kInsert = 260,
                     kDelete = 261, kRight = 262, kLeft = 263, kDown = 264, kUp = 265,
                     kPageUp = 266, kPageDown = 267, kHome = 268, kEnd = 269;
inline constexpr int kF5 = 294, kF11 = 300, kKeypadEnter = 335;
inline constexpr int kLeftShift = 340, kLeftControl = 341, kLeftAlt = 342, kLeftSuper = 343;
}  // namespace merge::gui::keys
