// merge-studio render FILE... --out DIR: the figures of every scenario as PNG, headless
// (OSMesa, the ImGui OpenGL3 renderer; no DISPLAY, no GLFW), and a Markdown report.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "analysis/figure_data_builder.hpp"
#include "render/render.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio render FILE... --out DIR [--size WxH] [--figures LIST] [--svg]\n"
    "                                   [--value-at T] [--set key=value ...]\n"
    "\n"
    "Simulates every scenario with the DMDP planner and the IDM baseline and writes its figures\n"
    "as PNG files DIR/<scenario>_<figure>.png, and DIR/report.md (metrics tables and figures).\n"
    "Needs no display: an OSMesa context and the ImGui OpenGL3 renderer (docs/figures.md).\n"
    "\n"
    "  --out DIR        output folder (created)\n"
    "  --size WxH       image size in pixels (default 1600x900; fonts scale with it)\n"
    "  --figures LIST   comma-separated subset of: position, velocity, speed-limit, accel-jerk,\n"
    "                   value-map, calc-time (default: all)\n"
    "  --svg            also write each figure as SVG, DIR/<scenario>_<figure>.svg (vectors\n"
    "                   and text, the same drawing as the PNG at the same size)\n"
    "  --value-at T     simulation time [s] of the DMDP plan shown in the value map (default:\n"
    "                   the step from which the ego reaches the merge start in half a horizon)\n"
    "  --set key=value  override a field of every scenario (repeatable)\n"
    "\n"
    "Exit status: 0 written, 1 rendering or a planner failed, 2 bad input.\n";

void parse_size(const std::string& s, int* w, int* h) {
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t a = 0, b = 0;
    *w = std::stoi(s.substr(0, x), &a);
    *h = std::stoi(s.substr(x + 1), &b);
    if (a != x || b != s.size() - x - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw UsageError("--size wants WxH (e.g. 1600x900), got '" + s + "'");
  }
  if (*w < 320 || *h < 200 || *w > 8192 || *h > 8192)
    throw UsageError("--size must be within 320x200 .. 8192x8192, got '" + s + "'");
}

std::vector<render::FigureKind> parse_figures(const std::string& list) {
  std::vector<render::FigureKind> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto k = render::figure_from_name(item);
    if (!k) {
      std::string names;
      for (auto f : render::kAllFigures) names += std::string(names.empty() ? "" : ", ") + render::figure_name(f);
      throw UsageError("unknown figure '" + item + "' (known: " + names + ")");
    }
    out.push_back(*k);
  }
  if (out.empty()) throw UsageError("--figures is empty");
  return out;
}

int run_render(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"out", "size", "figures", "value-at", "set"}, {"svg"});
  if (p.positional.empty()) throw UsageError("render wants at least one scenario FILE");
  const auto out = p.get("out");
  if (!out || out->empty()) throw UsageError("render wants --out DIR");
  int w = 1600, h = 900;
  if (auto s = p.get("size")) parse_size(*s, &w, &h);
  std::vector<render::FigureKind> kinds;
  if (auto f = p.get("figures")) kinds = parse_figures(*f);
  analysis::FigureOptions fo;
  if (auto v = p.get("value-at")) {
    try {
      fo.value_map_t_s = std::stod(*v);
    } catch (const std::exception&) {
      throw UsageError("--value-at wants a time in seconds, got '" + *v + "'");
    }
  }
  const std::vector<Override> ov = single_overrides(p, "render");
  std::vector<scenario::Scenario> scenarios;
  for (const auto& f : p.positional) scenarios.push_back(load_with_overrides(f, ov));

  std::string err;
  const auto t_ctx = std::chrono::steady_clock::now();
  auto ctx = render::OffscreenContext::create({w, h, 0.0f, {}}, &err);
  if (!ctx) {
    std::cerr << "render: " << err << "\n";
    return kExitFailed;
  }
  const double ctx_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_ctx).count();

  std::vector<render::FigureData> data;
  data.reserve(scenarios.size());
  std::vector<render::ReportSection> sections;
  bool failed = false;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<sim::Run> runs;
    data.push_back(analysis::simulate_figure_data(scenarios[i], fo, &runs));
    for (const auto& r : runs)
      if (r.end == sim::EndReason::kPlannerError) {
        std::cerr << p.positional[i] << ": planner refused a request: " << r.error << "\n";
        failed = true;
      }
    const auto t1 = std::chrono::steady_clock::now();
    render::ReportSection sec;
    sec.data = &data.back();
    if (!render::render_to_files(*ctx, data.back(), kinds, *out, &sec.figures, &err) ||
        (p.get("svg") && !render::render_svg_files(*ctx, data.back(), kinds, *out, &err))) {
      std::cerr << "render: " << err << "\n";
      return kExitFailed;
    }
    const auto t2 = std::chrono::steady_clock::now();
    sec.simulate_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    sec.render_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    std::fprintf(stderr, "render: %s: simulation + value map %.0f ms, %zu figures %.0f ms, total %.0f ms\n",
                 scenarios[i].name.c_str(), sec.simulate_ms, sec.figures.size(), sec.render_ms,
                 sec.simulate_ms + sec.render_ms);
    sections.push_back(std::move(sec));
  }
  std::string cmd = "merge-studio render";
  for (const auto& a : args) cmd += " " + a;
  if (!render::write_report(*out, sections, cmd, &err)) {
    std::cerr << "render: " << err << "\n";
    return kExitFailed;
  }
  std::fprintf(stderr, "render: OpenGL context %.0f ms; wrote %s/report.md\n", ctx_ms, out->c_str());
  return failed ? kExitFailed : kExitOk;
}

const Registration reg{{"render", "Figures of scenarios as PNG files and a report (headless)",
                        kHelp, run_render}};

}  // namespace
}  // namespace merge::cli
