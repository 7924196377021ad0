// The report of `merge-studio render`: a Markdown page with the metric tables and the figures.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/render.hpp"

namespace merge::render {

namespace {
std::string escape_cell(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += "\\|";
    else if (c == '\n') o += ' ';
    else o += c;
  }
  return o;
}
std::string ms(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", v);
  return b;
}
}  // namespace

std::string metrics_markdown(const MetricTable& t) {
  if (t.rows.empty()) return "";
  std::ostringstream o;
  o << "| metric |";
  for (const auto& c : t.columns) o << ' ' << escape_cell(c) << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < t.columns.size(); ++i) o << "---:|";
  o << '\n';
  for (const auto& r : t.rows) {
    o << "| " << escape_cell(r.name) << " |";
    for (std::size_t i = 0; i < t.columns.size(); ++i)
      o << ' ' << (i < r.values.size() ? escape_cell(r.values[i]) : std::string()) << " |";
    o << '\n';
  }
  return o.str();
}

bool write_report(const std::string& dir, const std::vector<ReportSection>& sections,
                  const std::string& command_line, std::string* error) {
  std::ostringstream o;
  o << "# Merge Studio figures\n\n";
  o << "Rendered headless (OSMesa, ImGui OpenGL3 renderer) by\n\n```\n" << command_line
    << "\n```\n\n";
  for (const auto& s : sections) {
    if (s.data == nullptr) continue;
    const FigureData& d = *s.data;
    o << "## " << (d.scenario.empty() ? std::string("scenario") : d.scenario) << "\n\n";
    if (!d.description.empty()) o << d.description << "\n\n";
    const std::string table = metrics_markdown(d.metrics);
    if (!table.empty()) o << table << '\n';
    o << "Simulation and value map: " << ms(s.simulate_ms) << " ms; " << s.figures.size()
      << " figures rendered in " << ms(s.render_ms) << " ms.\n\n";
    for (const auto& f : s.figures)
      o << "### " << figure_title(f.kind) << "\n\n![" << figure_title(f.kind) << "](" << f.file
        << ")\n\n";
  }
  return write_text_atomically(std::filesystem::path(dir) / "report.md", o.str(), error);
}

bool write_text_atomically(const std::filesystem::path& path, const std::string& text, std::string* error) {
  std::string name = path.filename().string();
  name.insert(0, 1, '.');
  name.append(".tmp");
  std::filesystem::path tmp = path;
  tmp.replace_filename(name);
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) {
      if (error != nullptr) *error = "cannot write " + tmp.string();
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    if (error != nullptr) *error = "cannot write " + path.string() + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace merge::render
