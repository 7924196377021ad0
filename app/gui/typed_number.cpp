#include "typed_number.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

namespace merge::gui {
namespace {

std::string trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return std::string(s);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Whether `typed` spells `unit` (any case; "kmh", "kph" for km/h, "mps" for m/s, "m/s^2" for m/s²).
bool is_spelling_of(const std::string& typed, const std::string& unit) {
  const std::string t = lower(typed);
  if (t == lower(unit)) return true;
  if (unit == "km/h") return t == "kmh" || t == "kph";
  if (unit == "m/s") return t == "mps";
  if (unit == "m/s\xc2\xb2") return t == "m/s^2" || t == "m/s2";
  return false;
}

constexpr double kKmhPerMps = 3.6;

// `value` typed in `typed_unit`, in the field's `unit`: the same, or the other speed unit.
bool convert(double value, const std::string& typed_unit, const std::string& unit, double* out) {
  if (typed_unit.empty() || is_spelling_of(typed_unit, unit)) {
    *out = value;
    return true;
  }
  if (unit == "km/h" && is_spelling_of(typed_unit, "m/s")) {
    *out = value * kKmhPerMps;
    return true;
  }
  if (unit == "m/s" && is_spelling_of(typed_unit, "km/h")) {
    *out = value / kKmhPerMps;
    return true;
  }
  return false;
}

}  // namespace

TypedNumber read_typed_number(const std::string& text, const std::string& unit) {
  TypedNumber r;
  const std::string t = trimmed(text);
  const char* begin = t.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v)) {
    r.why = "\"" + t + "\" is not a number";
    return r;
  }
  const std::string typed_unit = trimmed(end);
  if (!convert(v, typed_unit, unit, &r.value)) {
    r.why = "\"" + t + "\": " + (unit.empty() ? "a plain number is expected here"
                                              : "the unit here is " + unit);
    if (unit == "km/h" || unit == "m/s") r.why += " (or " + std::string(unit == "m/s" ? "km/h" : "m/s") + ")";
    return r;
  }
  r.ok = true;
  return r;
}

std::string unit_of_label(const std::string& label) {
  const auto open = label.rfind('[');
  const auto close = label.rfind(']');
  if (open == std::string::npos || close == std::string::npos || close < open) return "";
  return label.substr(open + 1, close - open - 1);
}

}  // namespace merge::gui
