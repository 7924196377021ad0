#pragma once
// Reading what a user typed into a number field: a number, optionally followed by a unit. The
// field's own unit may be typed or left out; in a speed field the other speed unit is accepted
// too and converted ("22 m/s" in a km/h field is 79.2 km/h). Anything else is refused with the
// reason, never read as the number it starts with.
#include <string>

namespace merge::gui {

struct TypedNumber {
  bool ok = false;
  double value = 0;  // in the field's unit
  std::string why;   // when refused: what was wrong, for the status bar
};

/// Reads `text` for a field whose values are in `unit` ("m", "km/h", "m/s", "m/s²", "veh/h";
/// "" for a plain number). Blanks around the number and the unit are ignored; the value must be
/// finite.
TypedNumber read_typed_number(const std::string& text, const std::string& unit);

/// The unit a label names in its brackets ("Ego position [m]" -> "m"), "" if none.
std::string unit_of_label(const std::string& label);

}  // namespace merge::gui
