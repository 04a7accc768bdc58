#pragma once
// A small hand-written SVG writer for the benchmark charts: a document of lines, polylines,
// circles and text, axes with linear or logarithmic scales, and three figures built on them
// (a log-log scatter with its Pareto front, line plots, and a grid of line plots).

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace slosh::bench::svg {

/// A colour from a fixed palette of distinguishable hues, cycling.
const char* palette(std::size_t i);

/// Replaces &, <, >, " by their XML entities.
std::string escape(const std::string& text);

/// An SVG document in pixel coordinates, y downwards. Elements are appended in drawing order.
class Document {
 public:
  Document(double width, double height);
  void line(double x1, double y1, double x2, double y2, const std::string& stroke,
            double width = 1.0, const std::string& dash = {});
  void polyline(const std::vector<double>& xs, const std::vector<double>& ys,
                const std::string& stroke, double width = 1.5, const std::string& dash = {});
  void circle(double cx, double cy, double r, const std::string& fill,
              const std::string& stroke = "none");
  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& stroke = "none");
  /// anchor: "start", "middle" or "end"; rotate in degrees about (x, y).
  void text(double x, double y, const std::string& s, double size = 11.0,
            const std::string& anchor = "start", double rotate = 0.0,
            const std::string& fill = "#000");
  std::string str() const;  // the whole document, with the closing tag

 private:
  double width_, height_;
  std::ostringstream body_;
};

/// One axis of a plot: the data range shown and its scale. For a log axis lo > 0.
struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  bool log = false;
  std::string label;
};

/// A rectangular plotting area of a document mapping data to pixels.
class Plot {
 public:
  Plot(Document& doc, double left, double top, double width, double height, Axis x, Axis y);
  double px(double x) const;              // pixel column of data x
  double py(double y) const;              // pixel row of data y
  bool inside(double x, double y) const;  // the point lies in the data range
  /// Frame, grid, tick labels, axis labels and a title above the frame.
  void draw_axes(const std::string& title);
  /// A polyline of the data points, broken where a point is not finite or outside the range.
  void series(const std::vector<double>& xs, const std::vector<double>& ys,
              const std::string& colour, double width = 1.5, const std::string& dash = {});
  void markers(const std::vector<double>& xs, const std::vector<double>& ys,
               const std::string& colour, double r = 2.0);
  Document& doc() { return doc_; }
  double left() const { return left_; }
  double top() const { return top_; }
  double width() const { return width_; }
  double height() const { return height_; }

 private:
  Document& doc_;
  double left_, top_, width_, height_;
  Axis x_, y_;
};

/// Tick positions of an axis: decades (and 2, 5 within them when the range spans less than
/// three decades) for log axes, steps of 1, 2 or 5 times a power of ten for linear ones.
std::vector<double> ticks(const Axis& axis);

/// A point of a speed-against-accuracy chart.
struct ScatterPoint {
  double x = 0.0;  // cost (s)
  double y = 0.0;  // error; not finite = the configuration failed (drawn on the top edge)
  std::string label;
  bool highlight = false;  // drawn larger, labelled in bold (the paper's configuration)
};

/// Log-log scatter of error against cost with the Pareto front (indices into points, by cost)
/// joined by a dashed line, each point labelled.
std::string scatter_chart(const std::string& title, const Axis& x_axis, const Axis& y_axis,
                          const std::vector<ScatterPoint>& points,
                          const std::vector<std::size_t>& front, const std::string& note = {});

/// One curve of a line plot.
struct Series {
  std::string name;
  std::vector<double> x, y;
  bool markers_only = false;  // reference data as dots
  std::string dash;
};

/// One panel of line plots.
struct LinePanel {
  std::string title;
  Axis x, y;
  std::vector<Series> series;
  bool legend = true;
};

/// Panels on a grid of `columns` (each panel_width x panel_height px), series coloured by their
/// index in the panel.
std::string panel_grid(const std::vector<LinePanel>& panels, int columns, double panel_width,
                       double panel_height, const std::string& title = {});

/// Smallest and largest finite value of a list of vectors, with a relative margin; for a log
/// axis only the positive values count.
Axis fit_axis(const std::vector<const std::vector<double>*>& data, bool log, double margin,
              const std::string& label);

}  // namespace slosh::bench::svg
