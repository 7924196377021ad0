#include "render/theme.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace merge::render {
namespace {

using nlohmann::json;

// A refusal at a JSON pointer; caught in parse_theme.
struct ThemeError : std::runtime_error {
  ThemeError(const std::string& where, const std::string& what)
      : std::runtime_error((where.empty() ? std::string("/") : where) + ": " + what) {}
};

const json& field(const json& object, const std::string& where, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) throw ThemeError(where, std::string("missing field \"") + key + "\"");
  return *it;
}

const json& object_at(const json& parent, const std::string& where, const char* key,
                      const std::set<std::string>& allowed) {
  const json& o = field(parent, where, key);
  const std::string here = where + "/" + key;
  if (!o.is_object()) throw ThemeError(here, "must be an object");
  for (const auto& [name, value] : o.items())
    if (allowed.count(name) == 0) throw ThemeError(here, "unknown field \"" + name + "\"");
  return o;
}

float number(const json& parent, const std::string& where, const char* key) {
  const json& v = field(parent, where, key);
  if (!v.is_number() || v.get<double>() < 0)
    throw ThemeError(where + "/" + key, "must be a number >= 0");
  return v.get<float>();
}

std::uint32_t hex_colour(const std::string& text, const std::string& where) {
  const bool ok = (text.size() == 7 || text.size() == 9) && text[0] == '#' &&
                  text.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
  if (!ok) throw ThemeError(where, "\"" + text + "\" is neither #RRGGBB, #RRGGBBAA nor a palette name");
  auto byte = [&](std::size_t i) {
    return static_cast<std::uint8_t>(std::stoul(text.substr(i, 2), nullptr, 16));
  };
  return rgba(byte(1), byte(3), byte(5), text.size() == 9 ? byte(7) : 255);
}

// The palette entries by name (filled first, so that the other sections may use the names).
struct Names {
  std::pair<const char*, std::uint32_t Palette::*> entries[8] = {
      {"black", &Palette::black},         {"orange", &Palette::orange},
      {"sky_blue", &Palette::sky_blue},   {"bluish_green", &Palette::bluish_green},
      {"yellow", &Palette::yellow},       {"blue", &Palette::blue},
      {"vermillion", &Palette::vermillion}, {"reddish_purple", &Palette::reddish_purple}};
};

std::uint32_t colour(const json& v, const Palette& palette, const std::string& where) {
  if (v.is_object()) {
    for (const auto& [name, value] : v.items())
      if (name != "colour" && name != "alpha") throw ThemeError(where, "unknown field \"" + name + "\"");
    const std::uint32_t c = colour(field(v, where, "colour"), palette, where + "/colour");
    const json& a = field(v, where, "alpha");
    if (!a.is_number_integer() || a.get<int>() < 0 || a.get<int>() > 255)
      throw ThemeError(where + "/alpha", "must be an integer in 0 .. 255");
    return with_alpha(c, static_cast<std::uint8_t>(a.get<int>()));
  }
  if (!v.is_string()) throw ThemeError(where, "a colour must be a string or {colour, alpha}");
  const std::string text = v.get<std::string>();
  for (const auto& [name, member] : Names{}.entries)
    if (text == name) return palette.*member;
  return hex_colour(text, where);
}

template <class E, std::size_t N>
E keyword(const json& v, const std::string& where, const std::pair<const char*, E> (&names)[N]) {
  const std::string text = v.is_string() ? v.get<std::string>() : std::string();
  for (const auto& [name, value] : names)
    if (text == name) return value;
  std::string list;
  for (const auto& [name, value] : names) list += (list.empty() ? "" : ", ") + std::string(name);
  throw ThemeError(where, "\"" + text + "\" is not one of " + list);
}

constexpr std::pair<const char*, LineStyle> kLines[] = {{"solid", LineStyle::kSolid},
                                                        {"dashed", LineStyle::kDashed},
                                                        {"dotted", LineStyle::kDotted},
                                                        {"dash_dot", LineStyle::kDashDot}};
constexpr std::pair<const char*, Marker> kMarkers[] = {
    {"none", Marker::kNone},         {"circle", Marker::kCircle}, {"square", Marker::kSquare},
    {"triangle", Marker::kTriangle}, {"diamond", Marker::kDiamond}, {"cross", Marker::kCross}};

SeriesStyle series(const json& all, const Palette& palette, const char* role) {
  const std::string where = "/series";
  const json& s = object_at(all, where, role,
                            {"colour", "width_px", "line", "marker", "marker_px", "marker_spacing_px"});
  const std::string here = where + "/" + role;
  SeriesStyle out;
  out.colour = colour(field(s, here, "colour"), palette, here + "/colour");
  out.width_px = number(s, here, "width_px");
  if (s.contains("line")) out.line = keyword(s["line"], here + "/line", kLines);
  if (s.contains("marker")) out.marker = keyword(s["marker"], here + "/marker", kMarkers);
  if (s.contains("marker_px")) out.marker_px = number(s, here, "marker_px");
  if (s.contains("marker_spacing_px")) out.marker_spacing_px = number(s, here, "marker_spacing_px");
  return out;
}

void parse_palette(const json& root, PlotStyle& st) {
  std::set<std::string> names;
  for (const auto& [name, member] : Names{}.entries) names.insert(name);
  const json& p = object_at(root, "", "palette", names);
  for (const auto& [name, member] : Names{}.entries) {
    const json& v = field(p, "/palette", name);
    st.palette.*member = hex_colour(v.is_string() ? v.get<std::string>() : std::string(),
                                    std::string("/palette/") + name);
  }
}

using ColourField = std::pair<const char*, std::uint32_t PlotStyle::*>;

template <std::size_t N>
void read_colours(const json& section, const std::string& where, const ColourField (&fields)[N],
                  PlotStyle& st) {
  for (const auto& [key, member] : fields)
    st.*member = colour(field(section, where, key), st.palette, where + "/" + key);
}

void parse_plot(const json& root, PlotStyle& st) {
  const json& p = object_at(root, "", "plot",
                            {"background", "plot_background", "text", "axis", "grid",
                             "marker_edge", "axis_px", "grid_px", "tick_len_px", "pad_px"});
  constexpr ColourField kColours[] = {
      {"background", &PlotStyle::background}, {"plot_background", &PlotStyle::plot_background},
      {"text", &PlotStyle::text},              {"axis", &PlotStyle::axis},
      {"grid", &PlotStyle::grid},              {"marker_edge", &PlotStyle::marker_edge}};
  read_colours(p, "/plot", kColours, st);
  st.axis_px = number(p, "/plot", "axis_px");
  st.grid_px = number(p, "/plot", "grid_px");
  st.tick_len_px = number(p, "/plot", "tick_len_px");
  st.pad_px = number(p, "/plot", "pad_px");
}

void parse_series(const json& root, PlotStyle& st) {
  const std::pair<const char*, SeriesStyle PlotStyle::*> roles[] = {
      {"ego_dmdp", &PlotStyle::ego_dmdp},
      {"ego_idm", &PlotStyle::ego_idm},
      {"ego_other", &PlotStyle::ego_other},
      {"vehicle", &PlotStyle::vehicle},
      {"merge_point", &PlotStyle::merge_point},
      {"limit", &PlotStyle::limit},
      {"statistic", &PlotStyle::statistic},
      {"unsafe", &PlotStyle::unsafe},
      {"value_trajectory", &PlotStyle::value_trajectory},
      {"value_halo", &PlotStyle::value_halo},
      {"value_prohibited", &PlotStyle::value_prohibited},
      {"value_caution", &PlotStyle::value_caution}};
  std::set<std::string> names;
  for (const auto& [name, member] : roles) names.insert(name);
  const json& s = object_at(root, "", "series", names);
  for (const auto& [name, member] : roles) st.*member = series(s, st.palette, name);
}

void parse_fills(const json& root, PlotStyle& st) {
  const json& f = object_at(root, "", "fills",
                            {"prohibited", "caution", "value_zero", "value_unreachable"});
  constexpr ColourField kFills[] = {{"prohibited", &PlotStyle::prohibited_fill},
                                    {"caution", &PlotStyle::caution_fill},
                                    {"value_zero", &PlotStyle::value_zero_fill},
                                    {"value_unreachable", &PlotStyle::value_unreachable_fill}};
  read_colours(f, "/fills", kFills, st);
}

}  // namespace

bool parse_theme(const std::string& json_text, PlotStyle* style, std::string* error) {
  const json root = json::parse(json_text, nullptr, false);
  try {
    if (root.is_discarded() || !root.is_object()) throw ThemeError("", "not a JSON object");
    for (const auto& [name, value] : root.items())
      if (name != "palette" && name != "plot" && name != "series" && name != "fills")
        throw ThemeError("", "unknown field \"" + name + "\"");
    PlotStyle st = *style;
    parse_palette(root, st);
    parse_plot(root, st);
    parse_series(root, st);
    parse_fills(root, st);
    *style = st;
    return true;
  } catch (const std::exception& e) {  // ThemeError, or a number out of range
    if (error != nullptr) *error = std::string("theme ") + e.what();
    return false;
  }
}

bool load_theme(const std::filesystem::path& file, PlotStyle* style, std::string* error) {
  std::ifstream in(file);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) {
    if (error != nullptr) *error = file.string() + ": cannot be read";
    return false;
  }
  std::string e;
  if (parse_theme(text.str(), style, &e)) return true;
  if (error != nullptr) *error = file.string() + ": " + e;
  return false;
}

}  // namespace merge::render
