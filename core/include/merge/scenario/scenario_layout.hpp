#pragma once
// Saving an edited scenario over the file it came from with the smallest diff: the file's own
// layout (its keys in its order, the fields it left out, `horizon_s` rather than
// `horizon_steps`, whole numbers written as integers) is kept for everything that did not change.
#include <string>

#include "merge/scenario/scenario.hpp"

namespace merge::scenario {

/// `s` as pretty JSON (2 spaces) laid out like `original` (the text of a valid scenario file):
///  - the original's keys in the original order; an unchanged subtree is copied verbatim;
///  - a field the original left out is written only when its value now differs from the value
///    it had when the original was loaded (its default);
///  - `horizon_s` stays `horizon_s` (the steps times dt_s).
/// The result always loads back to exactly `s`; when a layout cannot express it (or `original`
/// does not parse as a scenario), the result is scenario_to_json(s) in full.
std::string scenario_text_like(const Scenario& s, const std::string& original);

}  // namespace merge::scenario
