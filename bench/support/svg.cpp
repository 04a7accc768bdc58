#include "svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "slosh/io/result_writer.hpp"

namespace slosh::bench::svg {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

}  // namespace

const char* palette(std::size_t i) {
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                   "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}


Document::Document(double width, double height) : width_(width), height_(height) {
  rect(0, 0, width, height, "#fff");
}

void Document::line(double x1, double y1, double x2, double y2, const std::string& stroke,
                    double width, const std::string& dash) {
  body_ << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\""
        << num(y2) << "\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\"";
  if (!dash.empty()) body_ << " stroke-dasharray=\"" << dash << "\"";
  body_ << "/>\n";
}

void Document::polyline(const std::vector<double>& xs, const std::vector<double>& ys,
                        const std::string& stroke, double width, const std::string& dash) {
  if (xs.size() < 2) return;
  body_ << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\"";
  if (!dash.empty()) body_ << " stroke-dasharray=\"" << dash << "\"";
  body_ << " points=\"";
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i)
    body_ << (i ? " " : "") << num(xs[i]) << "," << num(ys[i]);
  body_ << "\"/>\n";
}

void Document::circle(double cx, double cy, double r, const std::string& fill,
                      const std::string& stroke) {
  body_ << "<circle cx=\"" << num(cx) << "\" cy=\"" << num(cy) << "\" r=\"" << num(r)
        << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\"/>\n";
}

void Document::rect(double x, double y, double w, double h, const std::string& fill,
                    const std::string& stroke) {
  body_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
        << "\" height=\"" << num(h) << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\"/>\n";
}

void Document::text(double x, double y, const std::string& s, double size,
                    const std::string& anchor, double rotate, const std::string& fill) {
  body_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\"" << size
        << "\" font-family=\"sans-serif\" text-anchor=\"" << anchor << "\" fill=\"" << fill << "\"";
  if (rotate != 0.0)
    body_ << " transform=\"rotate(" << rotate << " " << num(x) << " " << num(y) << ")\"";
  body_ << ">" << io::xml_escaped(s) << "</text>\n";
}

std::string Document::str() const {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width_) << "\" height=\""
      << num(height_) << "\" viewBox=\"0 0 " << num(width_) << " " << num(height_) << "\">\n"
      << body_.str() << "</svg>\n";
  return out.str();
}

Plot::Plot(Document& doc, double left, double top, double width, double height, Axis x, Axis y)
    : doc_(doc),
      left_(left),
      top_(top),
      width_(width),
      height_(height),
      x_(std::move(x)),
      y_(std::move(y)) {}

namespace {
double fraction(const Axis& a, double v) {
  if (a.log) return (std::log10(v) - std::log10(a.lo)) / (std::log10(a.hi) - std::log10(a.lo));
  return (v - a.lo) / (a.hi - a.lo);
}
}  // namespace

double Plot::px(double x) const { return left_ + width_ * fraction(x_, x); }
double Plot::py(double y) const { return top_ + height_ * (1.0 - fraction(y_, y)); }

bool Plot::inside(double x, double y) const {
  const auto in = [](const Axis& a, double v) {
    if (!std::isfinite(v) || (a.log && v <= 0.0)) return false;
    const double f = fraction(a, v);
    return f >= -1e-9 && f <= 1.0 + 1e-9;
  };
  return in(x_, x) && in(y_, y);
}

std::vector<double> ticks(const Axis& a) {
  std::vector<double> t;
  if (!(a.hi > a.lo)) return t;
  if (a.log) {
    const int k0 = int(std::floor(std::log10(a.lo))), k1 = int(std::ceil(std::log10(a.hi)));
    const bool fine = k1 - k0 <= 3;
    for (int k = k0; k <= k1; ++k) {
      const double d = std::pow(10.0, k);
      for (double m : {1.0, 2.0, 5.0}) {
        if (m != 1.0 && !fine) continue;
        const double v = m * d;
        if (v >= a.lo * (1 - 1e-9) && v <= a.hi * (1 + 1e-9)) t.push_back(v);
      }
    }
    return t;
  }
  const double raw = (a.hi - a.lo) / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  for (double v = std::ceil(a.lo / step - 1e-9) * step; v <= a.hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

void Plot::draw_axes(const std::string& title) {
  for (double v : ticks(x_)) {
    const double x = px(v);
    doc_.line(x, top_, x, top_ + height_, "#ddd", 0.7);
    doc_.text(x, top_ + height_ + 14, tick_label(v), 10, "middle");
  }
  for (double v : ticks(y_)) {
    const double y = py(v);
    doc_.line(left_, y, left_ + width_, y, "#ddd", 0.7);
    doc_.text(left_ - 5, y + 3.5, tick_label(v), 10, "end");
  }
  doc_.rect(left_, top_, width_, height_, "none", "#333");
  if (!x_.label.empty()) doc_.text(left_ + width_ / 2, top_ + height_ + 30, x_.label, 11, "middle");
  if (!y_.label.empty()) doc_.text(left_ - 42, top_ + height_ / 2, y_.label, 11, "middle", -90.0);
  if (!title.empty()) doc_.text(left_ + width_ / 2, top_ - 8, title, 12, "middle");
}

void Plot::series(const std::vector<double>& xs, const std::vector<double>& ys,
                  const std::string& colour, double width, const std::string& dash) {
  std::vector<double> px_run, py_run;
  const auto flush = [&] {
    doc_.polyline(px_run, py_run, colour, width, dash);
    px_run.clear();
    py_run.clear();
  };
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
    if (!inside(xs[i], ys[i])) {
      flush();
      continue;
    }
    px_run.push_back(px(xs[i]));
    py_run.push_back(py(ys[i]));
  }
  flush();
}

void Plot::markers(const std::vector<double>& xs, const std::vector<double>& ys,
                   const std::string& colour, double r) {
  for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i)
    if (inside(xs[i], ys[i])) doc_.circle(px(xs[i]), py(ys[i]), r, colour);
}

std::string scatter_chart(const std::string& title, const Axis& x_axis, const Axis& y_axis,
                          const std::vector<ScatterPoint>& points,
                          const std::vector<std::size_t>& front, const std::string& note) {
  const double width = 820, height = 560, left = 80, top = 40, pw = 560, ph = 440;
  Document doc(width, height);
  Plot plot(doc, left, top, pw, ph, x_axis, y_axis);
  plot.draw_axes(title);
  // the front: a dashed line through its points, by cost
  std::vector<double> fx, fy;
  for (std::size_t i : front)
    if (plot.inside(points[i].x, points[i].y)) {
      fx.push_back(plot.px(points[i].x));
      fy.push_back(plot.py(points[i].y));
    }
  doc.polyline(fx, fy, "#d62728", 1.5, "6,4");
  std::vector<bool> on_front(points.size(), false);
  for (std::size_t i : front) on_front[i] = true;
  double failed_x = left + 6;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ScatterPoint& p = points[i];
    const std::string colour = on_front[i] ? "#d62728" : "#1f77b4";
    if (!std::isfinite(p.y)) {  // a failed configuration: a cross on the top edge
      const double x =
          std::isfinite(p.x) && p.x > 0 ? plot.px(std::clamp(p.x, x_axis.lo, x_axis.hi)) : failed_x;
      failed_x += 14;
      doc.line(x - 4, top + 4, x + 4, top + 12, "#555", 1.5);
      doc.line(x - 4, top + 12, x + 4, top + 4, "#555", 1.5);
      doc.text(x + 6, top + 22, p.label + " (failed)", 9, "start", 0, "#555");
      continue;
    }
    if (!plot.inside(p.x, p.y)) continue;
    const double x = plot.px(p.x), y = plot.py(p.y);
    doc.circle(x, y, p.highlight ? 6.0 : 4.0, p.highlight ? "#ff7f0e" : colour, "#000");
  }
  // labels: the first of eight places around the marker whose box overlaps no label placed
  // before (boxes estimated from the character count), else the first place
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> placed;
  struct TopLabel {
    double x, y;
    std::string text;
    double size, w, h;
  };
  std::vector<TopLabel> on_top;
  std::vector<std::size_t> label_order;  // highlighted points choose their place first
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].highlight) label_order.push_back(i);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].highlight) label_order.push_back(i);
  for (std::size_t i : label_order) {
    const ScatterPoint& p = points[i];
    if (!std::isfinite(p.y) || !plot.inside(p.x, p.y)) continue;
    const double x = plot.px(p.x), y = plot.py(p.y), size = p.highlight ? 12.0 : 9.0;
    const double w = 0.58 * size * double(p.label.size()), h = size;
    const double offsets[8][2] = {{7, -5},      {7, 12},      {-7 - w, -5}, {-7 - w, 12},
                                  {-w / 2, -9}, {-w / 2, 18}, {7, -16},     {-7 - w, -16}};
    int chosen = 0;
    for (int k = 0; k < 8; ++k) {
      const Box b{x + offsets[k][0], y + offsets[k][1] - h, x + offsets[k][0] + w,
                  y + offsets[k][1]};
      const bool clear = std::none_of(placed.begin(), placed.end(), [&](const Box& o) {
        return b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1;
      });
      if (clear) {
        chosen = k;
        break;
      }
    }
    const double tx = x + offsets[chosen][0], ty = y + offsets[chosen][1];
    placed.push_back({tx, ty - h, tx + w, ty});
    if (p.highlight) {
      on_top.push_back({tx, ty, p.label, size, w, h});
      continue;
    }
    doc.text(tx, ty, p.label, size, "start", 0, "#333");
  }
  // highlighted labels last, on a white box, so that no other label covers them
  for (const TopLabel& t : on_top) {
    doc.rect(t.x - 2, t.y - t.h, t.w + 4, t.h + 3, "#fff", "#ff7f0e");
    doc.text(t.x, t.y, t.text, t.size, "start", 0, "#000");
  }
  // legend
  const double lx = left + pw + 20;
  doc.circle(lx, top + 10, 4, "#d62728", "#000");
  doc.text(lx + 10, top + 14, "on the Pareto front", 10);
  doc.circle(lx, top + 28, 4, "#1f77b4", "#000");
  doc.text(lx + 10, top + 32, "dominated", 10);
  doc.circle(lx, top + 46, 6, "#ff7f0e", "#000");
  doc.text(lx + 10, top + 50, "paper, fast, accurate", 10);
  doc.line(lx - 6, top + 64, lx + 6, top + 64, "#d62728", 1.5, "6,4");
  doc.text(lx + 10, top + 68, "Pareto front", 10);
  if (!note.empty()) {
    // the note, wrapped at about 34 characters per line
    double y = top + 96;
    std::string line, word;
    std::istringstream words(note);
    while (words >> word) {
      if (line.size() + word.size() + 1 > 34) {
        doc.text(lx - 6, y, line, 9);
        y += 12;
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
    }
    if (!line.empty()) doc.text(lx - 6, y, line, 9);
  }
  return doc.str();
}

std::string panel_grid(const std::vector<LinePanel>& panels, int columns, double panel_width,
                       double panel_height, const std::string& title) {
  columns = std::max(columns, 1);
  const int rows = (int(panels.size()) + columns - 1) / columns;
  const double margin_left = 70, margin_top = title.empty() ? 30 : 50, gap_x = 60, gap_y = 60;
  const double cell_w = panel_width + gap_x, cell_h = panel_height + gap_y;
  Document doc(margin_left + columns * cell_w, margin_top + rows * cell_h);
  if (!title.empty()) doc.text(margin_left + columns * cell_w / 2, 22, title, 14, "middle");
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const LinePanel& panel = panels[k];
    const double left = margin_left + double(k % columns) * cell_w;
    const double top = margin_top + double(k / columns) * cell_h;
    Plot plot(doc, left, top, panel_width, panel_height, panel.x, panel.y);
    plot.draw_axes(panel.title);
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& ser = panel.series[s];
      if (ser.markers_only)
        plot.markers(ser.x, ser.y, palette(s), 2.0);
      else
        plot.series(ser.x, ser.y, palette(s), 1.3, ser.dash);
    }
    if (!panel.legend) continue;
    double ly = top + 12;
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const double lx = left + 8;
      if (panel.series[s].markers_only)
        doc.circle(lx + 7, ly - 3, 2.5, palette(s));
      else
        doc.line(lx, ly - 3, lx + 14, ly - 3, palette(s), 2.0, panel.series[s].dash);
      doc.text(lx + 18, ly, panel.series[s].name, 9);
      ly += 12;
    }
  }
  return doc.str();
}

Axis fit_axis(const std::vector<const std::vector<double>*>& data, bool log, double margin,
              const std::string& label) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const std::vector<double>* v : data)
    for (double x : *v)
      if (std::isfinite(x) && (!log || x > 0.0)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
  Axis a;
  a.log = log;
  a.label = label;
  if (!std::isfinite(lo)) {
    a.lo = log ? 1.0 : 0.0;
    a.hi = log ? 10.0 : 1.0;
    return a;
  }
  if (log) {
    const double f = std::pow(10.0, margin);
    a.lo = lo / f;
    a.hi = hi * f;
    if (a.hi / a.lo < 10.0) {  // at least one decade
      const double c = std::sqrt(a.lo * a.hi);
      a.lo = c / std::sqrt(10.0);
      a.hi = c * std::sqrt(10.0);
    }
  } else {
    const double span = hi > lo ? hi - lo : std::max(std::abs(hi), 1.0);
    a.lo = lo - margin * span;
    a.hi = hi + margin * span;
  }
  return a;
}

}  // namespace slosh::bench::svg
