// Figure data as long-form CSV (figure_csv.hpp).
#include "render/figure_csv.hpp"

#include <cmath>
#include <cstdio>

namespace merge::render {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// The series name as a CSV field (quoted when it holds a comma or a quote).
std::string field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void series(std::string& out, const std::string& name, const std::vector<double>& xs,
            const std::vector<double>& ys) {
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i)
    if (std::isfinite(xs[i]) && std::isfinite(ys[i]))
      out += field(name) + "," + num(xs[i]) + "," + num(ys[i]) + "\n";
}

// The position or the velocity over time; the velocity figure also draws the speed limit at the
// first ego's position (plot_velocity_time.cpp), under the name its legend gives it.
void time_series(std::string& out, const FigureData& d, bool position) {
  for (const auto& e : d.egos) series(out, ego_series_name(e), e.t_s, position ? e.l_m : e.v_mps);
  for (const auto& v : d.vehicles) series(out, v.name, v.t_s, position ? v.l_m : v.v_mps);
  if (!position && !d.egos.empty())
    series(out, speed_limit_series_name(d.egos.front()), d.egos.front().t_s,
           d.egos.front().v_max_mps);
}

void speed_over_position(std::string& out, const FigureData& d) {
  for (const auto& e : d.egos) {
    series(out, ego_series_name(e), e.l_m, e.v_mps);
    series(out, "v_max at " + ego_series_name(e), e.l_m, e.v_max_mps);
  }
}

void accel_jerk(std::string& out, const FigureData& d) {
  for (const auto& e : d.egos) series(out, "a " + ego_series_name(e), e.t_s, e.a_mps2);
  for (const auto& e : d.egos) series(out, "j " + ego_series_name(e), e.t_s, e.j_mps3);
}

void value_cells(std::string& out, const FigureData& d) {
  for (const auto& c : d.value_map.cells)
    out += "V," + num(c.t_s) + "," + num(c.l_m) + "," + num(c.value) + "\n";
}

}  // namespace

std::string figure_csv(FigureKind kind, const FigureData& d) {
  std::string out;
  switch (kind) {
    case FigureKind::kPositionTime: time_series(out, d, true); break;
    case FigureKind::kVelocityTime: time_series(out, d, false); break;
    case FigureKind::kVelocityPosition: speed_over_position(out, d); break;
    case FigureKind::kAccelJerk: accel_jerk(out, d); break;
    case FigureKind::kValueMap: if (d.has_value_map) value_cells(out, d); break;
    case FigureKind::kCalcTime:
      for (const auto& e : d.egos) series(out, ego_series_name(e), e.plan_t_s, e.plan_ms);
      break;
  }
  if (out.empty()) return "";
  static constexpr const char* kHeader[] = {
      "series,t_s,l_m\n", "series,t_s,v_mps\n", "series,l_m,v_mps\n",
      "series,t_s,value (a: m/s^2, j: m/s^3)\n", "series,t_s,l_m,V\n", "series,t_s,plan_ms\n"};
  return kHeader[static_cast<int>(kind)] + out;
}

}  // namespace merge::render
