// SVG drawing of a balance region: see svg_writer.hpp.
#include "svg_writer.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

namespace balance::io {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr const char* kRegionFill = "#4a90d9";
constexpr const char* kRegionStroke = "#1f5fa8";
constexpr const char* kContactColor = "#d0021b";
constexpr const char* kNormalColor = "#e08a00";
constexpr double kPanelPx = 420.0;  // largest side of a 3D view
constexpr double kPlotPx = 720.0;   // largest side of the 2D plot
constexpr double kMargin = 70.0;

std::string escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Drop control characters, which XML 1.0 forbids.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out.push_back(c);
    }
  }
  return out;
}

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

// 1, 2 or 5 times a power of ten, giving about `target` intervals over span.
double nice_step(double span, double target) {
  const double raw = span / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

std::string tick_label(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < 0.5 * step * 1e-6 ? 0.0 : v);
  return buf;
}

// Andrew's monotone chain; counter-clockwise, no collinear points.
std::vector<Vector2d> hull2d(std::vector<Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// One orthographic panel: world axes (u, v) = (coordinate iu, coordinate iv) of 3D points.
struct Panel {
  int iu = 0, iv = 1;
  std::string name, ulabel, vlabel;
  double umin = 0, umax = 1, vmin = 0, vmax = 1;  // world window (m)
  double x0 = 0, y0 = 0;                          // top-left corner (px)
  double scale = 1;                               // px per m
  [[nodiscard]] double width() const { return (umax - umin) * scale; }
  [[nodiscard]] double height() const { return (vmax - vmin) * scale; }
  [[nodiscard]] double X(double u) const { return x0 + (u - umin) * scale; }
  [[nodiscard]] double Y(double v) const { return y0 + (vmax - v) * scale; }
  [[nodiscard]] double X(const Vector3d& p) const { return X(p[iu]); }
  [[nodiscard]] double Y(const Vector3d& p) const { return Y(p[iv]); }
};

class Svg {
 public:
  void add(const std::string& s) {
    body_ += s;
    body_ += '\n';
  }
  void line(double x1, double y1, double x2, double y2, const std::string& style) {
    add("<line x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) + "\" y2=\"" + px(y2) +
        "\" " + style + "/>");
  }
  void text(double x, double y, std::string_view s, const std::string& style) {
    add("<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" " + style + ">" + escape(s) + "</text>");
  }
  void circle(double x, double y, double r, const std::string& style) {
    add("<circle cx=\"" + px(x) + "\" cy=\"" + px(y) + "\" r=\"" + px(r) + "\" " + style + "/>");
  }
  void polygon(const std::vector<std::pair<double, double>>& pts, const std::string& style) {
    std::string s = "<polygon points=\"";
    for (const auto& [x, y] : pts) s += px(x) + "," + px(y) + " ";
    add(s + "\" " + style + "/>");
  }
  [[nodiscard]] std::string document(double width, double height, std::string_view title) const {
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(width) + "\" height=\"" +
           px(height) + "\" viewBox=\"0 0 " + px(width) + " " + px(height) +
           "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
    out += "<title>" + escape(title) + "</title>\n";
    out +=
        "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" "
        "markerWidth=\"6\" markerHeight=\"6\" orient=\"auto-start-reverse\">"
        "<path d=\"M 0 0 L 10 5 L 0 10 z\" fill=\"" +
        std::string(kNormalColor) + "\"/></marker></defs>\n";
    out += "<rect x=\"0\" y=\"0\" width=\"" + px(width) + "\" height=\"" + px(height) +
           "\" fill=\"white\"/>\n";
    out += body_;
    out += "</svg>\n";
    return out;
  }

 private:
  std::string body_;
};

void draw_axes(Svg& svg, const Panel& p, double step) {
  svg.add("<g class=\"axes\">");
  svg.add("<rect x=\"" + px(p.x0) + "\" y=\"" + px(p.y0) + "\" width=\"" + px(p.width()) +
          "\" height=\"" + px(p.height()) +
          "\" fill=\"none\" stroke=\"#888\" stroke-width=\"1\"/>");
  const std::string grid = "stroke=\"#e4e4e4\" stroke-width=\"1\"";
  const std::string label = "font-size=\"11\" fill=\"#444\"";
  for (double u = std::ceil(p.umin / step) * step; u <= p.umax + 1e-9 * step; u += step) {
    svg.line(p.X(u), p.y0, p.X(u), p.y0 + p.height(), grid);
    svg.text(p.X(u), p.y0 + p.height() + 15, tick_label(u, step),
             label + " text-anchor=\"middle\"");
  }
  for (double v = std::ceil(p.vmin / step) * step; v <= p.vmax + 1e-9 * step; v += step) {
    svg.line(p.x0, p.Y(v), p.x0 + p.width(), p.Y(v), grid);
    svg.text(p.x0 - 6, p.Y(v) + 4, tick_label(v, step), label + " text-anchor=\"end\"");
  }
  // The world axes through the origin, when visible.
  const std::string axis = "stroke=\"#999\" stroke-width=\"1\" stroke-dasharray=\"4 3\"";
  if (p.umin < 0 && p.umax > 0) svg.line(p.X(0.0), p.y0, p.X(0.0), p.y0 + p.height(), axis);
  if (p.vmin < 0 && p.vmax > 0) svg.line(p.x0, p.Y(0.0), p.x0 + p.width(), p.Y(0.0), axis);
  svg.text(p.x0 + p.width() / 2, p.y0 + p.height() + 34, p.ulabel,
           "font-size=\"13\" text-anchor=\"middle\"");
  svg.text(p.x0 - 48, p.y0 + p.height() / 2, p.vlabel,
           "font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 " + px(p.x0 - 48) + " " +
               px(p.y0 + p.height() / 2) + ")\"");
  svg.text(p.x0, p.y0 - 8, p.name, "font-size=\"14\" font-weight=\"bold\"");
  svg.add("</g>");
}

void draw_region_view(Svg& svg, const Panel& p, const Region& r) {
  const int nv = r.vertices.size();
  if (nv == 0) return;
  svg.add("<g class=\"region\">");
  std::vector<Vector2d> pts;
  pts.reserve(static_cast<std::size_t>(nv));
  for (const Vector3d& v : r.vertices) pts.emplace_back(v[p.iu], v[p.iv]);
  if (r.dimension == 2) {
    // Vertices are already counter-clockwise: draw them in order.
    std::vector<std::pair<double, double>> poly;
    for (const Vector2d& q : pts) poly.emplace_back(p.X(q.x()), p.Y(q.y()));
    svg.polygon(poly, "fill=\"" + std::string(kRegionFill) + "\" fill-opacity=\"0.35\" stroke=\"" +
                          kRegionStroke + "\" stroke-width=\"2\" stroke-linejoin=\"round\"");
  } else {
    // Silhouette, then every face edge once.
    std::vector<std::pair<double, double>> poly;
    for (const Vector2d& q : hull2d(pts)) poly.emplace_back(p.X(q.x()), p.Y(q.y()));
    if (poly.size() >= 3) {
      svg.polygon(poly, "fill=\"" + std::string(kRegionFill) +
                            "\" fill-opacity=\"0.25\" stroke=\"" + kRegionStroke +
                            "\" stroke-width=\"2\" stroke-linejoin=\"round\"");
    }
    std::set<std::pair<int, int>> edges;
    const int nf = r.face_start.size() - 1;
    for (int f = 0; f < nf; ++f) {
      const int b = r.face_start[f], e = r.face_start[f + 1];
      for (int k = b; k < e; ++k) {
        const int i = r.face_indices[k];
        const int j = r.face_indices[k + 1 < e ? k + 1 : b];
        if (i < 0 || j < 0 || i >= nv || j >= nv || i == j) continue;
        edges.emplace(std::min(i, j), std::max(i, j));
      }
    }
    std::string path = "<path d=\"";
    for (const auto& [i, j] : edges) {
      path += "M" + px(p.X(r.vertices[i])) + " " + px(p.Y(r.vertices[i])) + "L" +
              px(p.X(r.vertices[j])) + " " + px(p.Y(r.vertices[j]));
    }
    svg.add(path + "\" fill=\"none\" stroke=\"" + kRegionStroke +
            "\" stroke-width=\"0.6\" stroke-opacity=\"0.6\"/>");
    if (edges.empty()) {
      for (const Vector3d& v : r.vertices) {
        svg.circle(p.X(v), p.Y(v), 1.5, "fill=\"" + std::string(kRegionStroke) + "\"");
      }
    }
  }
  svg.add("</g>");
}

void draw_contacts(Svg& svg, const Panel& p, const BalanceProblem& problem,
                   const std::vector<std::string>& names, double normal_length, bool normals) {
  svg.add("<g class=\"contacts\">");
  for (int i = 0; i < problem.contacts.size(); ++i) {
    const ContactPoint& c = problem.contacts[i];
    if (normals) {
      const Vector3d tip = c.position_m + normal_length * c.normal;
      const double dx = p.X(tip) - p.X(c.position_m), dy = p.Y(tip) - p.Y(c.position_m);
      if (dx * dx + dy * dy > 4.0) {  // skip normals seen end-on
        svg.line(p.X(c.position_m), p.Y(c.position_m), p.X(tip), p.Y(tip),
                 "stroke=\"" + std::string(kNormalColor) +
                     "\" stroke-width=\"1.5\" marker-end=\"url(#arrow)\"");
      }
    }
    svg.circle(p.X(c.position_m), p.Y(c.position_m), 3.5,
               "fill=\"" + std::string(kContactColor) + "\" stroke=\"white\" stroke-width=\"0.8\"");
  }
  // Labels last, skipping those that would overlap one already placed (dense contact
  // clusters, e.g. the corners of a sole seen from the side, stay readable).
  std::vector<std::array<double, 4>> placed;  // x0, y0, x1, y1 (px)
  for (int i = 0; i < problem.contacts.size() && static_cast<std::size_t>(i) < names.size(); ++i) {
    const std::string& name = names[static_cast<std::size_t>(i)];
    const double x = p.X(problem.contacts[i].position_m) + 5;
    const double y = p.Y(problem.contacts[i].position_m) - 5;
    const std::array<double, 4> box = {x, y - 9, x + 5.2 * static_cast<double>(name.size()), y + 1};
    const bool overlaps = std::any_of(placed.begin(), placed.end(), [&](const auto& b) {
      return box[0] < b[2] && b[0] < box[2] && box[1] < b[3] && b[1] < box[3];
    });
    if (overlaps) continue;
    placed.push_back(box);
    svg.text(x, y, name, "font-size=\"9\" fill=\"#7a0010\"");
  }
  svg.add("</g>");
}

// A scale bar of `step` meters with its left end at (x, y).
void draw_scale_bar(Svg& svg, double x, double y, double step, double scale) {
  const double bar = step * scale;
  svg.add("<g class=\"scale\">");
  svg.line(x, y, x + bar, y, "stroke=\"black\" stroke-width=\"2\"");
  svg.line(x, y - 4, x, y + 4, "stroke=\"black\" stroke-width=\"1\"");
  svg.line(x + bar, y - 4, x + bar, y + 4, "stroke=\"black\" stroke-width=\"1\"");
  svg.text(x + bar + 6, y + 4, tick_label(step, step) + " m", "font-size=\"12\"");
  svg.add("</g>");
}

// Legend starting at (x, y); returns the y below it.
double draw_legend(Svg& svg, double x, double y, bool normals, bool has_region,
                   std::string_view note) {
  svg.add("<g class=\"legend\">");
  double yy = y;
  if (has_region) {
    svg.add("<rect x=\"" + px(x) + "\" y=\"" + px(yy - 9) +
            "\" width=\"16\" height=\"10\" fill=\"" + kRegionFill +
            "\" fill-opacity=\"0.35\" stroke=\"" + kRegionStroke + "\"/>");
    svg.text(x + 22, yy, "CoM balance region", "font-size=\"12\"");
    yy += 18;
  }
  svg.circle(x + 8, yy - 4, 3.5, "fill=\"" + std::string(kContactColor) + "\"");
  svg.text(x + 22, yy, "contact point", "font-size=\"12\"");
  yy += 18;
  if (normals) {
    svg.line(x, yy - 4, x + 16, yy - 4,
             "stroke=\"" + std::string(kNormalColor) +
                 "\" stroke-width=\"1.5\" marker-end=\"url(#arrow)\"");
    svg.text(x + 22, yy, "contact normal (into the robot)", "font-size=\"12\"");
    yy += 18;
  }
  svg.text(x, yy, note, "font-size=\"11\" fill=\"#444\"");
  yy += 18;
  svg.add("</g>");
  return yy;
}

struct Box3 {
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  void add(const Vector3d& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

}  // namespace

std::string region_to_svg(const Region& region, const BalanceProblem& problem,
                          const std::vector<std::string>& contact_names, std::string_view title) {
  Box3 box;
  for (const Vector3d& v : region.vertices) box.add(v);
  for (const ContactPoint& c : problem.contacts) box.add(c.position_m);
  if (box.lo.x() > box.hi.x()) {
    box.lo = Vector3d::Constant(-0.5);
    box.hi = Vector3d::Constant(0.5);
  }
  const double max_span = std::max(0.05, (box.hi - box.lo).maxCoeff());
  const bool is2d = region.dimension == 2;
  const double normal_length = 0.12 * max_span;
  if (!is2d) {
    for (const ContactPoint& c : problem.contacts) box.add(c.position_m + normal_length * c.normal);
  }
  // Pad each axis by 8% of its span; give flat axes (e.g. z of ground contacts in 2D) an
  // extent of 10% of the largest span.
  const double largest = std::max(0.05, (box.hi - box.lo).maxCoeff());
  Vector3d lo = box.lo, hi = box.hi;
  for (int k = 0; k < 3; ++k) {
    const double span = std::max(hi[k] - lo[k], 0.1 * largest);
    const double mid = 0.5 * (lo[k] + hi[k]);
    lo[k] = mid - 0.58 * span;
    hi[k] = mid + 0.58 * span;
  }
  Svg svg;
  std::string subtitle =
      std::string(is2d ? "static CoM polygon (x-y)" : "3D CoM region") +
      " | method: " + to_string(region.stats.method) + " | status: " + to_string(region.status) +
      " | " + std::to_string(region.vertices.size()) + " vertices, " +
      std::to_string(region.halfspaces.size()) + " half-spaces, " +
      std::to_string(problem.contacts.size()) + " contacts, mass " + px(problem.mass_kg) + " kg";
  const bool has_region = region.vertices.size() > 0;

  double width = 0, height = 0;
  if (is2d) {
    Panel p;
    p.iu = 0;
    p.iv = 1;
    p.name = "top view";
    p.ulabel = "x (m)";
    p.vlabel = "y (m)";
    p.umin = lo.x();
    p.umax = hi.x();
    p.vmin = lo.y();
    p.vmax = hi.y();
    p.scale = kPlotPx / std::max(p.umax - p.umin, p.vmax - p.vmin);
    p.x0 = kMargin;
    p.y0 = kMargin + 10;
    const double step = nice_step(std::max(p.umax - p.umin, p.vmax - p.vmin), 8.0);
    draw_axes(svg, p, step);
    draw_region_view(svg, p, region);
    draw_contacts(svg, p, problem, contact_names, 0.0, false);
    if (!has_region) {
      svg.text(p.x0 + p.width() / 2, p.y0 + 24,
               "no region (" + std::string(to_string(region.status)) + ")",
               "font-size=\"16\" fill=\"#b00\" text-anchor=\"middle\"");
    }
    const double below = draw_legend(svg, p.x0 + p.width() + 30, p.y0 + 20, false, has_region,
                                     "axes in meters (equal scales)");
    draw_scale_bar(svg, p.x0 + p.width() + 30, below + 6, step, p.scale);
    width = std::max(p.x0 + p.width() + 240, 760.0);
    height = p.y0 + p.height() + 60;
  } else {
    // Each view is isotropic and fits kPanelPx; ticks and a scale bar per view.
    const std::array<std::array<int, 2>, 3> axes = {{{0, 1}, {0, 2}, {1, 2}}};
    const std::array<const char*, 3> names = {"top view (x-y)", "front view (x-z)",
                                              "side view (y-z)"};
    const std::array<const char*, 3> labels = {"x (m)", "y (m)", "z (m)"};
    double x = kMargin;
    double panel_h = 0;
    for (int k = 0; k < 3; ++k) {
      Panel p;
      p.iu = axes[static_cast<std::size_t>(k)][0];
      p.iv = axes[static_cast<std::size_t>(k)][1];
      p.name = names[static_cast<std::size_t>(k)];
      p.ulabel = labels[static_cast<std::size_t>(p.iu)];
      p.vlabel = labels[static_cast<std::size_t>(p.iv)];
      p.umin = lo[p.iu];
      p.umax = hi[p.iu];
      p.vmin = lo[p.iv];
      p.vmax = hi[p.iv];
      const double span = std::max(p.umax - p.umin, p.vmax - p.vmin);
      p.scale = kPanelPx / span;
      p.x0 = x;
      p.y0 = kMargin + 10;
      const double step = nice_step(span, 6.0);
      draw_axes(svg, p, step);
      draw_region_view(svg, p, region);
      draw_contacts(svg, p, problem, contact_names, normal_length, true);
      if (!has_region) {
        svg.text(p.x0 + p.width() / 2, p.y0 + 24,
                 "no region (" + std::string(to_string(region.status)) + ")",
                 "font-size=\"16\" fill=\"#b00\" text-anchor=\"middle\"");
      }
      draw_scale_bar(svg, p.x0, p.y0 + p.height() + 56, step, p.scale);
      x += std::max(p.width(), 140.0) + kMargin + 20;
      panel_h = std::max(panel_h, p.height());
    }
    const double below = draw_legend(svg, kMargin, kMargin + 10 + panel_h + 90, true, has_region,
                                     "axes in meters, equal scales within each view");
    width = std::max(x, 760.0);
    height = below + 10;
  }
  svg.text(kMargin, 26, title, "font-size=\"18\" font-weight=\"bold\"");
  svg.text(kMargin, 46, subtitle, "font-size=\"12\" fill=\"#444\"");
  return svg.document(width, height, title);
}

}  // namespace balance::io
