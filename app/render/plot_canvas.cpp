#include "render/plot_canvas.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "render/figure_svg.hpp"

namespace merge::render {

namespace {

ImFont* font_or_current(ImFont* f) { return f != nullptr ? f : ImGui::GetFont(); }

float fl(double v) { return static_cast<float>(v); }

ImVec2 add(ImVec2 a, ImVec2 b) { return {a.x + b.x, a.y + b.y}; }

/// Dash pattern (on, off, on, off, ...) in pixels at scale 1; empty = solid.
std::vector<float> dash_pattern(LineStyle l) {
  switch (l) {
    case LineStyle::kSolid: return {};
    case LineStyle::kDashed: return {16.0f, 9.0f};
    case LineStyle::kDotted: return {3.0f, 6.0f};
    case LineStyle::kDashDot: return {16.0f, 6.0f, 3.5f, 6.0f};
  }
  return {};
}

}  // namespace

bool Range::valid() const { return std::isfinite(lo) && std::isfinite(hi) && lo < hi; }

// ---- DataBounds -------------------------------------------------------------------------------

void DataBounds::add_x(double x) {
  if (!std::isfinite(x)) return;
  x_lo_ = std::min(x_lo_, x);
  x_hi_ = std::max(x_hi_, x);
}
void DataBounds::add_y(double y) {
  if (!std::isfinite(y)) return;
  y_lo_ = std::min(y_lo_, y);
  y_hi_ = std::max(y_hi_, y);
}
void DataBounds::add(std::span<const double> xs, std::span<const double> ys) {
  for (double x : xs) add_x(x);
  for (double y : ys) add_y(y);
}

DataBounds::Fitted DataBounds::fit(const std::optional<Range>& x, const std::optional<Range>& y,
                                   double pad_x, double pad_y) const {
  auto one = [](bool has, double lo, double hi, double pad) {
    if (!has) return Range{0.0, 1.0};
    if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
      const double h = std::max(0.5, std::abs(lo) * 0.05);
      return Range{lo - h, hi + h};
    }
    const double p = (hi - lo) * pad;
    return Range{lo - p, hi + p};
  };
  Fitted f;
  f.x = x && x->valid() ? *x : one(has_x(), x_lo_, x_hi_, pad_x);
  f.y = y && y->valid() ? *y : one(has_y(), y_lo_, y_hi_, pad_y);
  return f;
}

// ---- AxisMap ----------------------------------------------------------------------------------

ImVec2 AxisMap::to_pixel(double dx, double dy) const {
  const double fx = (dx - x.lo) / x.span(), fy = (dy - y.lo) / y.span();
  return {fl(min.x + fx * (max.x - min.x)), fl(max.y - fy * (max.y - min.y))};
}
double AxisMap::x_of(float px) const {
  return x.lo + (px - min.x) / static_cast<double>(max.x - min.x) * x.span();
}
double AxisMap::y_of(float py) const {
  return y.lo + (max.y - py) / static_cast<double>(max.y - min.y) * y.span();
}

// ---- Ticks ------------------------------------------------------------------------------------

std::vector<double> nice_ticks(const Range& r, int target, double* step_out) {
  std::vector<double> ticks;
  if (!r.valid()) return ticks;
  target = std::max(2, target);
  const double raw = r.span() / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const std::array<double, 5> mults{1.0, 2.0, 2.5, 5.0, 10.0};
  double step = mag * 10.0;
  for (double m : mults)
    if (raw <= m * mag * 1.0000001) {
      step = m * mag;
      break;
    }
  const double first = std::ceil(r.lo / step - 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {
    double v = first + i * step;
    if (v > r.hi + step * 1e-9) break;
    if (std::abs(v) < step * 1e-9) v = 0.0;
    ticks.push_back(v);
  }
  if (step_out != nullptr) *step_out = step;
  return ticks;
}

std::string format_tick(double v, double step) {
  int decimals = 0;
  if (step > 0 && std::isfinite(step)) {
    // enough decimals for the step (2.5 -> 1, 0.25 -> 2)
    double s = step;
    while (decimals < 6 && std::abs(s - std::round(s)) > 1e-9 * std::max(1.0, s)) {
      s *= 10.0;
      ++decimals;
    }
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string out(buf);
  if (out == "-0" || out.rfind("-0.", 0) == 0) {
    bool all_zero = true;
    for (char c : out.substr(1))
      if (c != '0' && c != '.') all_zero = false;
    if (all_zero) out.erase(0, 1);
  }
  // a real minus sign reads better than a hyphen
  if (!out.empty() && out[0] == '-') out = "\xE2\x88\x92" + out.substr(1);
  return out;
}

// ---- Colour map -------------------------------------------------------------------------------

std::uint32_t viridis(double t) {
  // matplotlib's viridis sampled at 10 points, linearly interpolated.
  static constexpr std::array<std::array<int, 3>, 10> k{{{68, 1, 84},
                                                          {72, 40, 120},
                                                          {62, 74, 137},
                                                          {49, 104, 142},
                                                          {38, 130, 142},
                                                          {31, 158, 137},
                                                          {53, 183, 121},
                                                          {109, 205, 89},
                                                          {180, 222, 44},
                                                          {253, 231, 37}}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * 9.0;
  const int i = std::min(8, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int c) {
    return static_cast<std::uint8_t>(
        std::lround(k[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] * (1 - f) +
                    k[static_cast<std::size_t>(i + 1)][static_cast<std::size_t>(c)] * f));
  };
  return rgba(mix(0), mix(1), mix(2));
}

// ---- Text -------------------------------------------------------------------------------------

ImVec2 text_size(ImFont* font, float px, const std::string& text) {
  return font_or_current(font)->CalcTextSizeA(px, FLT_MAX, 0.0f, text.c_str(),
                                               text.c_str() + text.size());
}

std::string fitted_text(ImFont* font, float px, const std::string& text, float max_w) {
  if (text_size(font, px, text).x <= max_w) return text;
  const std::string ellipsis = "\xE2\x80\xA6";
  for (std::size_t n = text.size(); n-- > 0;) {
    if ((static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) continue;  // inside a character
    std::string cut = text.substr(0, n);
    while (!cut.empty() && cut.back() == ' ') cut.pop_back();
    if (text_size(font, px, cut + ellipsis).x <= max_w) return cut + ellipsis;
  }
  return std::string();
}

namespace {
// Whole pixels keep glyphs sharp and the output independent of sub-pixel layout noise.
void add_text(ImDrawList* dl, ImFont* font, float px, ImVec2 pos, std::uint32_t colour,
              const std::string& text) {
  dl->AddText(font_or_current(font), px, ImVec2(std::round(pos.x), std::round(pos.y)), colour,
              text.c_str(), text.c_str() + text.size());
}
}  // namespace

void draw_text(ImDrawList* dl, ImFont* font, float px, ImVec2 pos, std::uint32_t colour,
               const std::string& text) {
  record_text(*dl, font_or_current(font), px, ImVec2(std::round(pos.x), std::round(pos.y)), colour,
              text, false);
  add_text(dl, font, px, pos, colour, text);
}

void draw_text_vertical(ImDrawList* dl, ImFont* font, float px, ImVec2 centre,
                        std::uint32_t colour, const std::string& text) {
  // ImGui culls glyphs outside the clip rectangle while laying them out, so the text is laid out
  // horizontally at the clip rectangle's corner, then rotated and moved to `centre`.
  const ImVec2 sz = text_size(font, px, text);
  const ImVec2 origin(std::round(dl->GetClipRectMin().x + 2.0f), std::round(dl->GetClipRectMin().y + 2.0f));
  const int first = dl->VtxBuffer.Size;
  add_text(dl, font, px, origin, colour, text);
  const ImVec2 from(origin.x + std::round(sz.x * 0.5f), origin.y + std::round(sz.y * 0.5f));
  const ImVec2 to(std::round(centre.x), std::round(centre.y));
  record_text(*dl, font_or_current(font), px, to, colour, text, true);
  for (int i = first; i < dl->VtxBuffer.Size; ++i) {  // rotate by -90 degrees, then move
    ImVec2& p = dl->VtxBuffer[i].pos;
    const float dx = p.x - from.x, dy = p.y - from.y;
    p = ImVec2(to.x + dy, to.y - dx);
  }
}

// ---- PlotCanvas -------------------------------------------------------------------------------

PlotCanvas::PlotCanvas(ImDrawList* draw_list, ImVec2 rect_min, ImVec2 rect_max,
                       const PlotStyle& style)
    : dl_(draw_list), rect_min_(rect_min), rect_max_(rect_max), style_(style) {}

void PlotCanvas::add_legend_line(std::string text, const SeriesStyle& st) {
  legend_.push_back({std::move(text), LegendEntry::Kind::kLine, st, 0});
}
void PlotCanvas::add_legend_fill(std::string text, std::uint32_t fill) {
  legend_.push_back({std::move(text), LegendEntry::Kind::kFill, {}, fill});
}
void PlotCanvas::add_legend_outline(std::string text, const SeriesStyle& st) {
  legend_.push_back({std::move(text), LegendEntry::Kind::kOutline, st, 0});
}

float PlotCanvas::needed_legend_width() const {
  if (legend_.empty()) return 0.0f;
  float w = 0;
  for (const auto& e : legend_)
    w = std::max(w, text_size(style_.fonts.tick, style_.fonts.tick_px, e.text).x);
  return w + s(56.0f) + 2 * s(style_.pad_px);
}

float PlotCanvas::needed_left_margin(const Range& y) const {
  const float top = title_.empty() ? s(style_.pad_px) : style_.fonts.title_px + 2.2f * s(style_.pad_px);
  const float bottom = x_tick_labels_ ? s(style_.tick_len_px) + style_.fonts.tick_px +
                                            style_.fonts.label_px + 2.5f * s(style_.pad_px)
                                      : s(style_.tick_len_px) + s(style_.pad_px);
  const float h = (rect_max_.y - rect_min_.y) - top - bottom;
  double step = 1;
  const auto ticks = y_ticks_of(y, std::max(2, static_cast<int>(h / s(75.0f))), &step);
  float tw = 0;
  for (double t : ticks)
    tw = std::max(tw, text_size(style_.fonts.tick, style_.fonts.tick_px, format_tick(t * y_scale_, step)).x);
  const float label = y_label_.empty() ? 0.0f : style_.fonts.label_px + s(style_.pad_px);
  return s(style_.pad_px) + label + tw + s(style_.tick_len_px) + s(6.0f);
}

void PlotCanvas::begin(const DataBounds::Fitted& limits) {
  place_plot_area(limits);
  dl_->AddRectFilled(rect_min_, rect_max_, style_.background);
  const bool opaque = (style_.background >> IM_COL32_A_SHIFT & 0xFF) == 0xFF;
  if (style_.plot_background != style_.background || !opaque)  // (an opaque fill over itself: no change)
    dl_->AddRectFilled(map_.min, map_.max, style_.plot_background);
  draw_grid();
  draw_axis_labels(draw_ticks());
  dl_->PushClipRect(map_.min, map_.max, true);
  clipping_ = true;
}

void PlotCanvas::place_plot_area(const DataBounds::Fitted& limits) {
  const PlotStyle& st = style_;
  const Fonts& f = st.fonts;
  const float pad = s(st.pad_px);
  const float top = title_.empty() ? pad : f.title_px + 2.2f * pad;
  const float bottom = x_tick_labels_
                           ? s(st.tick_len_px) + f.tick_px + f.label_px + 2.5f * pad
                           : s(st.tick_len_px) + pad;
  const float left = left_margin_ > 0 ? left_margin_ : needed_left_margin(limits.y);
  const float legend_w = place_legend((rect_max_.y - rect_min_.y) - top - bottom);
  const float right = pad + reserve_right_ + (legend_w > 0 ? legend_w + pad : s(24.0f));
  const float below = legend_below_height();
  map_.x = limits.x;
  map_.y = limits.y;
  map_.min = ImVec2(std::round(rect_min_.x + left), std::round(rect_min_.y + top));
  map_.max = ImVec2(std::round(rect_max_.x - right), std::round(rect_max_.y - bottom - below));
  if (map_.max.x < map_.min.x + 10) map_.max.x = map_.min.x + 10;
  if (map_.max.y < map_.min.y + 10) map_.max.y = map_.min.y + 10;
  const float pw = map_.max.x - map_.min.x, ph = map_.max.y - map_.min.y;
  xticks_ = nice_ticks(map_.x, std::max(2, static_cast<int>(pw / s(130.0f))), &xstep_);
  yticks_ = y_ticks_of(map_.y, std::max(2, static_cast<int>(ph / s(75.0f))), &ystep_);
}

std::vector<double> PlotCanvas::y_ticks_of(const Range& y, int target, double* step) const {
  std::vector<double> t = nice_ticks(Range{y.lo * y_scale_, y.hi * y_scale_}, target, step);
  for (double& v : t) v /= y_scale_;
  return t;
}

void PlotCanvas::draw_grid() {
  for (double t : xticks_) {
    const float x = std::round(map_.to_pixel(t, 0).x) + 0.5f;
    dl_->AddLine(ImVec2(x, map_.min.y), ImVec2(x, map_.max.y), style_.grid, s(style_.grid_px));
  }
  for (double t : yticks_) {
    const float y = std::round(map_.to_pixel(0, t).y) + 0.5f;
    dl_->AddLine(ImVec2(map_.min.x, y), ImVec2(map_.max.x, y), style_.grid, s(style_.grid_px));
  }
}

float PlotCanvas::draw_ticks() {
  const PlotStyle& st = style_;
  const Fonts& f = st.fonts;
  const float tl = s(st.tick_len_px);
  for (double t : xticks_) {
    const float x = std::round(map_.to_pixel(t, 0).x) + 0.5f;
    dl_->AddLine(ImVec2(x, map_.max.y), ImVec2(x, map_.max.y + tl), st.axis, s(st.axis_px));
    if (x_tick_labels_) {
      const std::string txt = format_tick(t, xstep_);
      const ImVec2 sz = text_size(f.tick, f.tick_px, txt);
      draw_text(dl_, f.tick, f.tick_px, ImVec2(x - sz.x * 0.5f, map_.max.y + tl + 0.3f * s(st.pad_px)),
                st.text, txt);
    }
  }
  float max_tick_w = 0;
  for (double t : yticks_) {
    const float y = std::round(map_.to_pixel(0, t).y) + 0.5f;
    dl_->AddLine(ImVec2(map_.min.x - tl, y), ImVec2(map_.min.x, y), st.axis, s(st.axis_px));
    const std::string txt = format_tick(t * y_scale_, ystep_);
    const ImVec2 sz = text_size(f.tick, f.tick_px, txt);
    max_tick_w = std::max(max_tick_w, sz.x);
    draw_text(dl_, f.tick, f.tick_px, ImVec2(map_.min.x - tl - s(5.0f) - sz.x, y - sz.y * 0.5f),
              st.text, txt);
  }
  return max_tick_w;
}

void PlotCanvas::draw_axis_labels(float max_tick_w) {
  const PlotStyle& st = style_;
  const Fonts& f = st.fonts;
  const float pad = s(st.pad_px), tl = s(st.tick_len_px);
  if (x_tick_labels_ && !x_label_.empty()) {
    const ImVec2 sz = text_size(f.label, f.label_px, x_label_);
    draw_text(dl_, f.label, f.label_px,
              ImVec2((map_.min.x + map_.max.x - sz.x) * 0.5f,
                     map_.max.y + tl + f.tick_px + 1.0f * pad),
              st.text, x_label_);
  }
  if (!y_label_.empty()) {
    const float x = map_.min.x - tl - s(6.0f) - max_tick_w - pad - f.label_px * 0.5f;
    draw_text_vertical(dl_, f.label, f.label_px,
                       ImVec2(std::max(x, rect_min_.x + f.label_px * 0.5f + 2),
                              (map_.min.y + map_.max.y) * 0.5f),
                       st.text, y_label_);
  }
  if (!title_.empty()) {  // over the plot's middle, elided where the canvas is narrower
    const std::string title =
        fitted_text(f.title, f.title_px, title_, rect_max_.x - rect_min_.x - 2 * pad);
    const ImVec2 sz = text_size(f.title, f.title_px, title);
    const float x = std::max(rect_min_.x + pad,
                             std::min((map_.min.x + map_.max.x - sz.x) * 0.5f, rect_max_.x - pad - sz.x));
    draw_text(dl_, f.title, f.title_px, ImVec2(x, rect_min_.y + pad), st.text, title);
  }
}

void PlotCanvas::end() {
  if (clipping_) {
    dl_->PopClipRect();
    clipping_ = false;
  }
  dl_->AddRect(ImVec2(map_.min.x - 0.5f, map_.min.y - 0.5f), ImVec2(map_.max.x + 0.5f, map_.max.y + 0.5f),
               style_.axis, 0.0f, 0, s(style_.axis_px));
  draw_legend();
}

void PlotCanvas::draw_legend_swatch(const LegendEntry& e, ImVec2 a, ImVec2 b) {
  const float cy = (a.y + b.y) * 0.5f;
  switch (e.kind) {
    case LegendEntry::Kind::kFill:
      dl_->AddRectFilled(ImVec2(a.x, a.y + 2), ImVec2(b.x, b.y - 2), e.fill);
      break;
    case LegendEntry::Kind::kOutline:
      dl_->AddRect(ImVec2(a.x, a.y + 2), ImVec2(b.x, b.y - 2), e.style.colour, 0.0f, 0,
                   s(e.style.width_px));
      break;
    case LegendEntry::Kind::kLine: {
      std::vector<ImVec2> pts{ImVec2(a.x, cy), ImVec2(b.x, cy)};
      draw_polyline_dashed(pts, e.style);
      if (e.style.marker != Marker::kNone) {
        const float hs = s(e.style.marker_px);
        const float mx = std::round((a.x + b.x) * 0.5f);
        dl_->PushClipRect(rect_min_, rect_max_, false);  // the canvas, not the plot area
        marker(map_.x_of(mx), map_.y_of(cy), e.style.marker, e.style.colour, hs / style_.scale);
        dl_->PopClipRect();
      }
      break;
    }
  }
}

float PlotCanvas::legend_row_px() const {
  return std::max(style_.fonts.tick_px * 1.45f, s(22.0f));
}

float PlotCanvas::place_legend(float plot_h) {
  const float legend_w = legend_width_ > 0 ? legend_width_ : needed_legend_width();
  legend_below_ = legend_width_ <= 0 && legend_w > kMaxLegendShare * (rect_max_.x - rect_min_.x);
  if (!legend_below_) return legend_w;
  // Columns as wide as the widest entry (a column needs no frame padding of its own).
  lay_out_legend_below(legend_w - s(style_.pad_px), plot_h);
  return 0.0f;
}

// As many columns of column_w as the canvas holds, their rows closer where they would take more
// than kMaxLegendBelowShare of plot_h (down to 1.1 lines of text), more and narrower columns
// where that is not enough, and where even those are too many rows, the last slot says how many
// entries are left out.
void PlotCanvas::lay_out_legend_below(float column_w, float plot_h) {
  const float pad = s(style_.pad_px), width = rect_max_.x - rect_min_.x - 2 * pad;
  const int n = static_cast<int>(legend_.size());
  const float max_h = std::max(0.0f, kMaxLegendBelowShare * plot_h - pad * 1.2f);
  const float tightest = style_.fonts.tick_px * 1.1f;
  const int max_rows = std::max(1, static_cast<int>(max_h / tightest));
  const int narrowest = static_cast<int>(width / (s(54.0f) + 4 * style_.fonts.tick_px));
  const int fit = std::max(1, static_cast<int>((width + pad) / column_w));
  legend_columns_ =
      std::min({std::max(fit, (n + max_rows - 1) / max_rows), std::max(fit, narrowest), n});
  legend_rows_ = std::min((n + legend_columns_ - 1) / legend_columns_, max_rows);
  legend_row_below_ =
      std::clamp(max_h / static_cast<float>(legend_rows_), tightest, legend_row_px());
}

float PlotCanvas::legend_below_height() const {
  if (!legend_below_ || legend_.empty()) return 0.0f;
  return legend_row_below_ * static_cast<float>(legend_rows_) + s(style_.pad_px) * 1.2f;
}

// The legend under the x-axis label: entries in reading order, legend_columns_ a row, each text
// shortened to its column; "+N more" in the last slot for the entries that have no room.
void PlotCanvas::draw_legend_below() {
  const Fonts& f = style_.fonts;
  const float pad = s(style_.pad_px), row = legend_row_below_;
  const float col_w = (rect_max_.x - rect_min_.x - 2 * pad) / static_cast<float>(legend_columns_);
  const ImVec2 a(rect_min_.x + pad, rect_max_.y - legend_below_height());
  const std::size_t cols = static_cast<std::size_t>(legend_columns_);
  const std::size_t slots = std::min(legend_.size(), cols * static_cast<std::size_t>(legend_rows_));
  for (std::size_t i = 0; i < slots; ++i) {
    const float x = a.x + col_w * static_cast<float>(i % cols);
    const float y = a.y + row * static_cast<float>(i / cols);
    const bool more = i + 1 == slots && slots < legend_.size();
    const ImVec2 sa(x, y + row * 0.15f), sb(x + s(44.0f), y + row * 0.85f);
    if (!more) draw_legend_swatch(legend_[i], sa, sb);
    const std::string text =
        more ? std::string("+").append(std::to_string(legend_.size() - i)).append(" more")
             : fitted_text(f.tick, f.tick_px, legend_[i].text, col_w - s(54.0f) - pad);
    const ImVec2 sz = text_size(f.tick, f.tick_px, text);
    draw_text(dl_, f.tick, f.tick_px, ImVec2(more ? x : sb.x + s(10.0f), y + (row - sz.y) * 0.5f),
              style_.text, text);
  }
}

void PlotCanvas::draw_legend() {
  if (legend_.empty()) return;
  dl_->PushClipRect(rect_min_, rect_max_, true);  // a tall legend never spills out of its canvas
  if (legend_below_) draw_legend_below();
  else draw_legend_beside();
  dl_->PopClipRect();
}

void PlotCanvas::draw_legend_beside() {
  const Fonts& f = style_.fonts;
  const float pad = s(style_.pad_px);
  const float w = legend_width_ > 0 ? legend_width_ : needed_legend_width();
  const ImVec2 a(map_.max.x + reserve_right_ + pad, map_.min.y);
  // Rows closer together where the canvas is too short for them (down to 1.1 lines of text);
  // what still does not fit is clipped at the canvas.
  const float fit = (rect_max_.y - a.y - pad * 1.2f) / static_cast<float>(legend_.size());
  const float row = std::max(f.tick_px * 1.1f, std::min(std::max(f.tick_px * 1.45f, s(22.0f)), fit));
  const ImVec2 b(a.x + w, a.y + row * static_cast<float>(legend_.size()) + pad * 1.2f);
  dl_->AddRectFilled(a, b, style_.background);
  dl_->AddRect(a, b, style_.grid, 0.0f, 0, s(1.0f));
  float y = a.y + pad * 0.6f;
  for (const auto& e : legend_) {
    const ImVec2 sa(a.x + pad, y + row * 0.15f), sb(a.x + pad + s(44.0f), y + row * 0.85f);
    draw_legend_swatch(e, sa, sb);
    const ImVec2 sz = text_size(f.tick, f.tick_px, e.text);
    draw_text(dl_, f.tick, f.tick_px, ImVec2(sb.x + s(10.0f), y + (row - sz.y) * 0.5f),
              style_.text, e.text);
    y += row;
  }
}

void PlotCanvas::draw_polyline_dashed(const std::vector<ImVec2>& pts, const SeriesStyle& st) {
  // A width of 0 is markers only (ImGui would still draw an anti-aliased hairline).
  if (pts.size() < 2 || !(st.width_px > 0)) return;
  const float width = s(st.width_px);
  const std::vector<float> pattern = dash_pattern(st.line);
  if (pattern.empty()) {
    dl_->AddPolyline(pts.data(), static_cast<int>(pts.size()), st.colour, 0, width);
    return;
  }
  std::size_t pi = 0;
  float left = s(pattern[0]) * std::max(1.0f, width / 2.5f);
  bool on = true;
  std::vector<ImVec2> run{pts[0]};
  const float dash_scale = std::max(1.0f, width / 2.5f);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    ImVec2 p = pts[i - 1];
    const ImVec2 q = pts[i];
    float seg = std::hypot(q.x - p.x, q.y - p.y);
    while (seg > 0) {
      if (seg < left) {
        left -= seg;
        if (on) run.push_back(q);
        seg = 0;
      } else {
        const float f = left / seg;
        const ImVec2 m(p.x + (q.x - p.x) * f, p.y + (q.y - p.y) * f);
        if (on) {
          run.push_back(m);
          dl_->AddPolyline(run.data(), static_cast<int>(run.size()), st.colour, 0, width);
        }
        run.clear();
        run.push_back(m);
        seg -= left;
        p = m;
        on = !on;
        pi = (pi + 1) % pattern.size();
        left = s(pattern[pi]) * dash_scale;
      }
    }
  }
  if (on && run.size() >= 2)
    dl_->AddPolyline(run.data(), static_cast<int>(run.size()), st.colour, 0, width);
}

void PlotCanvas::marker(double x, double y, Marker m, std::uint32_t colour, float half_px) {
  const ImVec2 c = map_.to_pixel(x, y);
  const float h = s(half_px);
  const std::uint32_t edge = style_.marker_edge;
  switch (m) {
    case Marker::kNone: return;
    case Marker::kCircle:
      dl_->AddCircleFilled(c, h, colour, 20);
      dl_->AddCircle(c, h, edge, 20, s(1.2f));
      return;
    case Marker::kSquare: {
      const float q = h * 0.88f;
      dl_->AddRectFilled(ImVec2(c.x - q, c.y - q), ImVec2(c.x + q, c.y + q), colour);
      dl_->AddRect(ImVec2(c.x - q, c.y - q), ImVec2(c.x + q, c.y + q), edge, 0.0f, 0, s(1.2f));
      return;
    }
    case Marker::kTriangle: {
      const ImVec2 a(c.x, c.y - h * 1.15f), b(c.x - h * 1.05f, c.y + h * 0.75f),
          d(c.x + h * 1.05f, c.y + h * 0.75f);
      dl_->AddTriangleFilled(a, b, d, colour);
      dl_->AddTriangle(a, b, d, edge, s(1.2f));
      return;
    }
    case Marker::kDiamond: {
      const ImVec2 p[4] = {ImVec2(c.x, c.y - h * 1.2f), ImVec2(c.x + h, c.y),
                           ImVec2(c.x, c.y + h * 1.2f), ImVec2(c.x - h, c.y)};
      dl_->AddConvexPolyFilled(p, 4, colour);
      dl_->AddPolyline(p, 4, edge, ImDrawFlags_Closed, s(1.2f));
      return;
    }
    case Marker::kCross:
      dl_->AddLine(ImVec2(c.x - h, c.y - h), ImVec2(c.x + h, c.y + h), colour, s(2.5f));
      dl_->AddLine(ImVec2(c.x - h, c.y + h), ImVec2(c.x + h, c.y - h), colour, s(2.5f));
      return;
  }
}

void PlotCanvas::draw_markers(const std::vector<ImVec2>& pts, const SeriesStyle& st,
                              float phase) {
  if (st.marker == Marker::kNone || pts.empty()) return;
  const float spacing = s(st.marker_spacing_px);
  float next = s(phase);
  float acc = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const ImVec2 p = pts[i - 1], q = pts[i];
    const float seg = std::hypot(q.x - p.x, q.y - p.y);
    while (seg > 0 && next <= acc + seg) {
      const float f = (next - acc) / seg;
      const ImVec2 m(p.x + (q.x - p.x) * f, p.y + (q.y - p.y) * f);
      if (map_.inside(m)) marker(map_.x_of(m.x), map_.y_of(m.y), st.marker, st.colour, st.marker_px);
      next += spacing;
    }
    acc += seg;
  }
}

namespace {

// [px^2] the squared distance from p to the segment [a, b]
float squared_distance_to_segment(ImVec2 p, ImVec2 a, ImVec2 b) {
  const float dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const float u = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0f, 1.0f) : 0.0f;
  const float ex = p.x - (a.x + u * dx), ey = p.y - (a.y + u * dy);
  return ex * ex + ey * ey;
}

}  // namespace

std::vector<std::size_t> kept_points(const std::vector<ImVec2>& a, const std::vector<ImVec2>* b,
                                     float tolerance_px) {
  const std::size_t n = b != nullptr ? std::min(a.size(), b->size()) : a.size();
  std::vector<std::size_t> kept;
  if (n == 0) return kept;
  kept.push_back(0);
  // A chord replaces at most this many points: each candidate chord is checked against every
  // point it replaces, so this bounds the cost (every band of every figure, every frame).
  constexpr std::size_t kLongestChord = 16;
  const float tol2 = tolerance_px * tolerance_px;
  auto within = [&](const std::vector<ImVec2>& p, std::size_t from, std::size_t to) {
    for (std::size_t j = from + 1; j < to; ++j)
      if (!(squared_distance_to_segment(p[j], p[from], p[to]) <= tol2)) return false;
    return true;
  };
  std::size_t anchor = 0;
  for (std::size_t i = 2; i < n; ++i) {
    const bool replaces = i - anchor <= kLongestChord && tolerance_px > 0 && within(a, anchor, i) &&
                          (b == nullptr || within(*b, anchor, i));
    if (!replaces) kept.push_back(anchor = i - 1);
  }
  if (n > 1) kept.push_back(n - 1);
  return kept;
}

void PlotCanvas::line(std::span<const double> xs, std::span<const double> ys,
                      const SeriesStyle& st, float marker_phase_px) {
  const std::size_t n = std::min(xs.size(), ys.size());
  std::vector<ImVec2> pts;
  pts.reserve(n);
  auto flush = [&] {
    if (pts.size() >= 2) {
      draw_polyline_dashed(pts, st);
      draw_markers(pts, st, marker_phase_px);
    }
    pts.clear();
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {  // a gap
      flush();
      continue;
    }
    const ImVec2 p = map_.to_pixel(xs[i], ys[i]);
    if (!pts.empty() && i + 1 < n && std::hypot(p.x - pts.back().x, p.y - pts.back().y) < 0.75f)
      continue;  // thin points closer than a pixel
    pts.push_back(p);
  }
  flush();
}

void PlotCanvas::band(std::span<const double> xs, std::span<const double> lo,
                      std::span<const double> hi, std::uint32_t fill) {
  const std::size_t n = std::min({xs.size(), lo.size(), hi.size()});
  const ImDrawListFlags saved = dl_->Flags;
  dl_->Flags &= ~ImDrawListFlags_AntiAliasedFill;
  std::vector<ImVec2> bottom, top;  // a run of finite samples, in pixels
  auto flush = [&] {
    const std::vector<std::size_t> k = kept_points(bottom, &top, kBandSimplifyPx);
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
      const ImVec2 p[4] = {bottom[k[i]], bottom[k[i + 1]], top[k[i + 1]], top[k[i]]};
      dl_->AddConvexPolyFilled(p, 4, fill);
    }
    bottom.clear();
    top.clear();
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(xs[i] + lo[i] + hi[i])) {
      flush();
      continue;
    }
    bottom.push_back(map_.to_pixel(xs[i], lo[i]));
    top.push_back(map_.to_pixel(xs[i], hi[i]));
  }
  flush();
  dl_->Flags = saved;
}

void PlotCanvas::fill_above(std::span<const double> xs, std::span<const double> curve, double top,
                            std::uint32_t fill) {
  std::vector<double> hi(std::min(xs.size(), curve.size()), top);
  band(xs.first(hi.size()), curve.first(hi.size()), hi, fill);
}

void PlotCanvas::hline(double y, const SeriesStyle& st) {
  const double xs[2] = {map_.x.lo, map_.x.hi}, ys[2] = {y, y};
  line(xs, ys, st);
}

void PlotCanvas::vline(double x, const SeriesStyle& st) {
  const double xs[2] = {x, x}, ys[2] = {map_.y.lo, map_.y.hi};
  line(xs, ys, st);
}

void PlotCanvas::heat_map(const HeatGrid& g, double lo, double hi, std::uint32_t zero_colour) {
  const double span = hi > lo ? hi - lo : 1.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double v = g.at(i, j);
      if (!std::isfinite(v)) continue;
      const std::uint32_t c =
          (v == 0.0 && zero_colour != 0) ? zero_colour : viridis((v - lo) / span);
      const ImVec2 a = map_.to_pixel(g.x0 + i * g.dx, g.y0 + (j + 1) * g.dy);
      const ImVec2 b = map_.to_pixel(g.x0 + (i + 1) * g.dx, g.y0 + j * g.dy);
      dl_->AddRectFilled(a, b, c);
    }
}

float PlotCanvas::colour_bar_width(double lo, double hi, const std::string& label) const {
  double step = 1;
  const auto ticks = nice_ticks({lo, hi}, 6, &step);
  float tw = 0;
  for (double t : ticks)
    tw = std::max(tw, text_size(style_.fonts.tick, style_.fonts.tick_px, format_tick(t, step)).x);
  return s(style_.pad_px) * 3 + s(26.0f) + s(style_.tick_len_px) + tw +
         (label.empty() ? 0.0f : style_.fonts.label_px + s(style_.pad_px));
}

void PlotCanvas::colour_bar(double lo, double hi, const std::string& label) {
  if (clipping_) dl_->PushClipRect(rect_min_, rect_max_, false);  // the canvas, not the plot area
  const float pad = s(style_.pad_px);
  const float x0 = map_.max.x + pad * 2, x1 = x0 + s(26.0f);
  const float y0 = map_.min.y, y1 = map_.max.y;
  const int strips = 128;
  for (int i = 0; i < strips; ++i) {
    const float ya = y1 - (y1 - y0) * static_cast<float>(i + 1) / strips;
    const float yb = y1 - (y1 - y0) * static_cast<float>(i) / strips;
    dl_->AddRectFilled(ImVec2(x0, ya), ImVec2(x1, yb), viridis((i + 0.5) / strips));
  }
  dl_->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), style_.axis, 0.0f, 0, s(1.0f));
  double step = 1;
  const auto ticks = nice_ticks({lo, hi}, 6, &step);
  float tw = 0;
  const Fonts& f = style_.fonts;
  for (double t : ticks) {
    const float y = std::round(y1 - fl((t - lo) / (hi - lo)) * (y1 - y0)) + 0.5f;
    dl_->AddLine(ImVec2(x1, y), ImVec2(x1 + s(style_.tick_len_px), y), style_.axis, s(1.5f));
    const std::string txt = format_tick(t, step);
    const ImVec2 sz = text_size(f.tick, f.tick_px, txt);
    tw = std::max(tw, sz.x);
    draw_text(dl_, f.tick, f.tick_px, ImVec2(x1 + s(style_.tick_len_px) + s(4.0f), y - sz.y * 0.5f),
              style_.text, txt);
  }
  if (!label.empty())
    draw_text_vertical(dl_, f.label, f.label_px,
                       ImVec2(x1 + s(style_.tick_len_px) + s(4.0f) + tw + pad + f.label_px * 0.5f,
                              (y0 + y1) * 0.5f),
                       style_.text, label);
  if (clipping_) dl_->PopClipRect();
}

void PlotCanvas::annotate(double x, double y, const std::string& text, ImVec2 offset,
                          std::uint32_t colour) {
  const Fonts& f = style_.fonts;
  // keep the label inside the plot area (shortened where the plot is narrower)
  const std::string shown = fitted_text(f.tick, f.tick_px, text, map_.max.x - map_.min.x - 8);
  const ImVec2 sz = text_size(f.tick, f.tick_px, shown);
  ImVec2 p = add(map_.to_pixel(x, y), ImVec2(s(offset.x), s(offset.y)));
  if (offset.y < 0) p.y -= sz.y;
  if (offset.x < 0) p.x -= sz.x;
  p.x = std::max(map_.min.x + 4, std::min(p.x, map_.max.x - sz.x - 4));
  p.y = std::max(map_.min.y + 4, std::min(p.y, map_.max.y - sz.y - 4));
  dl_->AddRectFilled(ImVec2(p.x - 4, p.y - 2), ImVec2(p.x + sz.x + 4, p.y + sz.y + 2),
                     with_alpha(style_.background, 215), s(3.0f));
  draw_text(dl_, f.tick, f.tick_px, p, colour != 0 ? colour : style_.text, shown);
}

// (lines shortened where the plot area is narrower than they are)
void PlotCanvas::corner_text(const std::vector<std::string>& all_lines) {
  if (all_lines.empty()) return;
  const Fonts& f = style_.fonts;
  const float pad = s(style_.pad_px);
  std::vector<std::string> lines;
  for (const auto& l : all_lines)
    lines.push_back(fitted_text(f.tick, f.tick_px, l, map_.max.x - map_.min.x - 4 * pad));
  float w = 0;
  for (const auto& l : lines) w = std::max(w, text_size(f.tick, f.tick_px, l).x);
  const float row = f.tick_px * 1.3f;
  const ImVec2 a(map_.min.x + pad, map_.min.y + pad);
  const ImVec2 b(a.x + w + 2 * pad, a.y + row * static_cast<float>(lines.size()) + pad);
  dl_->AddRectFilled(a, b, with_alpha(style_.background, 230));
  dl_->AddRect(a, b, style_.grid, 0.0f, 0, s(1.0f));
  float y = a.y + pad * 0.5f;
  for (const auto& l : lines) {
    draw_text(dl_, f.tick, f.tick_px, ImVec2(a.x + pad, y), style_.text, l);
    y += row;
  }
}

}  // namespace merge::render
