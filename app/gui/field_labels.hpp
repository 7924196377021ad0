#pragma once
// The on-screen names of the scenario's fields: a validation error names a JSON pointer of the
// file format ("/vehicles/1/v_mps"); the editor shows it as the label the user sees ("Vehicle
// v2 > Speed"), outlines that field and scrolls it into view.
#include <optional>
#include <string>
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace merge::gui {

/// The field a validation error is about.
struct FieldError {
  std::string pointer;       // JSON pointer of the format ("" none)
  std::string reason;        // "must be >= 0, got -3"
  std::string label;         // the widget's label on screen ("Speed"); "" when no widget shows it
  std::string where;         // the label with its place: "Vehicle v2 > Speed"
  std::string tab;           // the editor tab that shows it ("Scenario", "Speed limit", "Planner")
  int vehicle = -1;          // the vehicle it belongs to (index), -1 none
  int change = -1;           // the scripted speed change it belongs to (index), -1 none
  bool scroll_to = false;    // scroll the field into view once
  std::optional<scenario::SpeedBound> bound;  // a speed over the limit another field sets
  std::string bound_where;   // that field as on screen: "Speed cap (Planner tab)"
};

/// The field of `pointer` in s; a pointer with no widget keeps its pointer as `where`.
FieldError field_of_pointer(const scenario::Scenario& s, const std::string& pointer,
                            const std::string& reason);

/// The field of a refused scenario s. `edited`: the pointer of the field the user typed into
/// when its value set others (the total flow sets every lane's flow); an error about one of
/// those is named as that field, the part in the reason ("Total flow [veh/h]: Lane 1 (target)
/// [veh/h] must be >= 0, got -50").
FieldError field_of_error(const scenario::Scenario& s, const scenario::ScenarioError& e,
                          const std::string& edited = "");

/// The reason in the UI's speed unit where it compares speeds ("must be <= Speed cap (Planner
/// tab) = 126 km/h, got 150 km/h"), else the validation's own.
std::string shown_reason(const FieldError& f, bool speeds_in_kmh);

/// A validation error as the editor shows it: "Vehicle v2 > Length [m]: must be > 0, got 0
/// (/vehicles/1/length_m)", the pointer in brackets where the label is not the pointer itself.
std::string on_screen_error(const FieldError& f, bool speeds_in_kmh);

/// A numeric field of the scenario, for sweeps.
struct FieldChoice {
  std::string pointer;  // "/vehicles/1/v_mps"
  std::string where;    // "Vehicle v2 > Speed"
};
/// Every numeric field of s that the editor shows, list entries expanded (each vehicle, each
/// speed-limit point, each speed change), in the editor's order.
std::vector<FieldChoice> numeric_fields(const scenario::Scenario& s);

/// The list entries the widgets being drawn belong to (set by the editors around their fields).
struct FieldScope {
  int vehicle = -1, change = -1;
};

}  // namespace merge::gui
