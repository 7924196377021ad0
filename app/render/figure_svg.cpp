#include "render/figure_svg.hpp"

#include <cmath>
#include <cstdio>

namespace merge::render {

namespace {

struct Recording {
  std::vector<SvgText>* out = nullptr;
  const ImFont* bold = nullptr;
};
thread_local Recording g_recording;

std::string hex_colour(std::uint32_t c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c & 0xFF, (c >> 8) & 0xFF, (c >> 16) & 0xFF);
  return b;
}

// fill="#rrggbb" and, when not opaque, its opacity.
std::string fill_attributes(std::uint32_t c) {
  std::string s = "fill=\"" + hex_colour(c) + "\"";
  const unsigned a = (c >> 24) & 0xFF;
  if (a != 255) {
    char b[32];
    std::snprintf(b, sizeof b, " fill-opacity=\"%.3f\"", a / 255.0);
    s += b;
  }
  return s;
}

std::string xml_escaped(const std::string& t) {
  std::string s;
  for (char ch : t) {
    if (ch == '<') s += "&lt;";
    else if (ch == '>') s += "&gt;";
    else if (ch == '&') s += "&amp;";
    else if (ch == '"') s += "&quot;";
    else s += ch;
  }
  return s;
}

std::string num(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", static_cast<double>(v));
  std::string s = b;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

// The clip paths: one per distinct rectangle, named c0, c1, ...
struct Clips {
  std::vector<ImVec4> rects;
  std::string defs;
  int id_of(const ImVec4& r) {
    for (std::size_t i = 0; i < rects.size(); ++i)
      if (rects[i].x == r.x && rects[i].y == r.y && rects[i].z == r.z && rects[i].w == r.w)
        return static_cast<int>(i);
    rects.push_back(r);
    const int id = static_cast<int>(rects.size()) - 1;
    defs += "<clipPath id=\"c" + std::to_string(id) + "\"><rect x=\"" + num(r.x) + "\" y=\"" + num(r.y) +
            "\" width=\"" + num(r.z - r.x) + "\" height=\"" + num(r.w - r.y) + "\"/></clipPath>\n";
    return id;
  }
};

bool is_white(const ImDrawVert& v, ImVec2 white_uv) {
  return std::abs(v.uv.x - white_uv.x) < 1e-6f && std::abs(v.uv.y - white_uv.y) < 1e-6f;
}

// A triangle with two sides along the axes and the third from corner to corner: half of an
// axis-aligned rectangle (what AddRectFilled draws).
bool is_rectangle_half(const ImDrawVert* const v[3]) {
  int same_x = 0, same_y = 0;
  for (int a = 0; a < 3; ++a) {
    const ImVec2 p = v[a]->pos, q = v[(a + 1) % 3]->pos;
    same_x += p.x == q.x ? 1 : 0;
    same_y += p.y == q.y ? 1 : 0;
  }
  return same_x == 1 && same_y == 1;
}

// The shapes of one draw command: consecutive untextured triangles of one colour, one path each.
// A path of rectangles only (cells, bars, bands) is drawn with crisp edges: anti-aliased, two
// cells that share an edge would each blend it with what is behind and leave a hairline seam.
void shapes_of_command(const ImDrawList& dl, const ImDrawCmd& cmd, ImVec2 white_uv, int clip,
                       std::string& body) {
  std::string path;
  std::uint32_t colour = 0;
  bool rectangles = true;
  auto flush = [&] {
    if (path.empty()) return;
    body += "<path clip-path=\"url(#c" + std::to_string(clip) + ")\" " + fill_attributes(colour) +
            " d=\"" + path + "\"";
    body += rectangles ? " shape-rendering=\"crispEdges\"/>\n" : "/>\n";
    path.clear();
    rectangles = true;
  };
  for (unsigned i = 0; i + 2 < cmd.ElemCount; i += 3) {
    const ImDrawVert* v[3];
    for (int k = 0; k < 3; ++k)
      v[k] = &dl.VtxBuffer[static_cast<int>(cmd.VtxOffset + dl.IdxBuffer[static_cast<int>(cmd.IdxOffset + i + k)])];
    if (!is_white(*v[0], white_uv) || !is_white(*v[1], white_uv) || !is_white(*v[2], white_uv)) continue;
    if ((v[0]->col >> 24) == 0) continue;  // invisible
    if (v[0]->col != colour) flush();
    colour = v[0]->col;
    rectangles = rectangles && is_rectangle_half(v);
    for (int k = 0; k < 3; ++k) {
      path += k == 0 ? 'M' : 'L';
      path += num(v[k]->pos.x);
      path += ' ';
      path += num(v[k]->pos.y);
    }
    path += 'Z';
  }
  flush();
}

// ImGui sizes a font by its line height (ascent - descent), SVG by its em: DejaVu Sans, the
// plots' font, is 1.164 em high.
constexpr float kLineHeightPerEm = 1.164f;

std::string text_element(const SvgText& t, int clip) {
  const std::string font = "font-family=\"DejaVu Sans, Verdana, sans-serif\" font-size=\"" +
                           num(t.px / kLineHeightPerEm) +
                           "\"" + (t.bold ? " font-weight=\"bold\"" : "") + " " + fill_attributes(t.colour);
  const std::string clip_attr = " clip-path=\"url(#c" + std::to_string(clip) + ")\"";
  if (t.vertical) {
    const std::string x = num(t.pos.x), y = num(t.pos.y);
    return "<text x=\"" + x + "\" y=\"" + y + "\" transform=\"rotate(-90 " + x + " " + y +
           ")\" text-anchor=\"middle\" dominant-baseline=\"central\" " + font + ">" +
           xml_escaped(t.text) + "</text>\n";
  }
  return "<text" + clip_attr + " x=\"" + num(t.pos.x) + "\" y=\"" + num(t.pos.y + t.ascent_px) + "\" " +
         font + " xml:space=\"preserve\">" + xml_escaped(t.text) + "</text>\n";
}

}  // namespace

TextRecorder::TextRecorder(std::vector<SvgText>* out, const ImFont* bold_font) {
  g_recording = {out, bold_font};
}

TextRecorder::~TextRecorder() { g_recording = {}; }

void record_text(const ImDrawList& dl, const ImFont* font, float px, ImVec2 pos, std::uint32_t colour,
                 const std::string& text, bool vertical) {
  if (g_recording.out == nullptr || text.empty()) return;
  SvgText t;
  t.text = text;
  t.pos = pos;
  t.px = px;
  t.ascent_px = font != nullptr && font->FontSize > 0 ? font->Ascent * px / font->FontSize : 0.8f * px;
  t.colour = colour;
  t.bold = font != nullptr && font == g_recording.bold;
  t.vertical = vertical;
  const ImVec4 c = dl._CmdHeader.ClipRect;
  t.clip_min = ImVec2(c.x, c.y);
  t.clip_max = ImVec2(c.z, c.w);
  g_recording.out->push_back(std::move(t));
}

std::string svg_document(const ImDrawList& dl, const std::vector<SvgText>& texts, ImVec2 size,
                         ImVec2 white_uv) {
  Clips clips;
  std::string body;
  for (const ImDrawCmd& cmd : dl.CmdBuffer) {
    if (cmd.UserCallback != nullptr || cmd.ElemCount == 0) continue;
    shapes_of_command(dl, cmd, white_uv, clips.id_of(cmd.ClipRect), body);
  }
  for (const SvgText& t : texts)
    body += text_element(t, clips.id_of(ImVec4(t.clip_min.x, t.clip_min.y, t.clip_max.x, t.clip_max.y)));
  const std::string w = num(size.x), h = num(size.y);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h +
         "\" viewBox=\"0 0 " + w + " " + h + "\">\n<defs>\n" + clips.defs + "</defs>\n" + body + "</svg>\n";
}

SvgDrawing::SvgDrawing(ImVec2 size_px, const ImFont* bold_font)
    : dl_(ImGui::GetDrawListSharedData()), recorder_(&texts_, bold_font), size_px_(size_px) {
  dl_._ResetForNewFrame();
  dl_.Flags = ImDrawListFlags_None;  // no anti-aliasing fringes: every shape a flat triangle set
  dl_.PushClipRect(ImVec2(0, 0), size_px);
  dl_.PushTextureID(ImGui::GetIO().Fonts->TexID);
}

std::string SvgDrawing::document() const {
  return svg_document(dl_, texts_, size_px_, ImGui::GetIO().Fonts->TexUvWhitePixel);
}

std::string figure_svg(FigureKind k, const FigureData& d, const PlotStyle& style,
                       const FigureView& view, ImVec2 size) {
  SvgDrawing svg(size, style.fonts.title);
  plot_figure(k, svg.draw_list(), ImVec2(0, 0), size, d, style, view);
  return svg.document();
}

}  // namespace merge::render
