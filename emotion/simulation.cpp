#include "emotion/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "config/error.h"

namespace mien::emotion {
namespace {

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text == "-0.000000" || text == "-0.0" || text == "-0") text.erase(0, 1);  // one spelling of zero
  return text;
}

std::string escapeXml(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

double niceStep(double span, int target) {
  const double raw = span / target;
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    if (base * factor >= raw) return base * factor;
  }
  return base * 10;
}

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

}  // namespace

Trajectory simulate(const Model& model, std::span<const double> personality, const EventLog& log,
                    const SimulationOptions& options) {
  Engine engine(model, personality);
  return simulate(engine, log, options);
}

Trajectory simulate(Engine& engine, const EventLog& log, const SimulationOptions& options) {
  const Model& model = engine.model();
  const double start = engine.time();
  if (!(options.rate > 0) || !std::isfinite(options.rate)) {
    throw InputError(errorText("emotion::simulate", "rate", "a number of Hz > 0", fixed(options.rate, 3)));
  }
  double duration = options.duration;
  if (!std::isfinite(duration)) {
    throw InputError(errorText("emotion::simulate", "duration", "a number of seconds (negative: the default)",
                               fixed(duration, 3)));
  }
  if (duration < 0)
    duration = std::max(0.0, (log.events.empty() ? 0.0 : log.events.back().time) + 10.0 - start);
  const double samples = std::floor(duration * options.rate + 1e-9) + 1;
  if (samples > 5e6) {
    throw InputError(
        errorText("emotion::simulate", "samples (duration × rate)", "at most 5000000", fixed(samples, 0)));
  }
  Trajectory out;
  out.emotion_count = model.emotionCount();
  out.mood_count = model.moodCount();
  out.weight_count = model.expressionCount();
  for (std::size_t i = 0; i < model.emotionCount(); ++i) {
    out.columns.push_back(model.emotion_names[i]);
    out.low.push_back(model.emotion_low[i]);
    out.high.push_back(model.emotion_high[i]);
    out.baseline.push_back(engine.emotionBaselines()[i]);
  }
  for (std::size_t j = 0; j < model.moodCount(); ++j) {
    out.columns.push_back(model.mood_names[j]);
    out.low.push_back(model.mood_low[j]);
    out.high.push_back(model.mood_high[j]);
    out.baseline.push_back(engine.moodBaselines()[j]);
  }
  for (const std::string& name : model.expression_names) {
    out.columns.push_back("weight_" + name);
    out.low.push_back(0);
    out.high.push_back(1);
    out.baseline.push_back(0);
  }
  for (std::size_t e = 0; e < log.events.size(); ++e) {
    out.event_times.push_back(log.events[e].time);
    out.event_labels.push_back(log.labels[e]);
  }
  const auto rows = static_cast<std::size_t>(samples);
  out.times.reserve(rows);
  out.values.reserve(rows * out.columns.size());
  std::vector<float> weights(model.expressionCount());
  std::span<const TimedEvent> pending = log.events;
  while (!pending.empty() && pending.front().time < start) pending = pending.subspan(1);
  for (std::size_t row = 0; row < rows; ++row) {
    const double time = start + static_cast<double>(row) / options.rate;
    pending = pending.subspan(engine.advanceTo(time, pending));
    engine.expressionWeights(weights);
    out.times.push_back(time);
    out.values.insert(out.values.end(), engine.emotions().begin(), engine.emotions().end());
    out.values.insert(out.values.end(), engine.mood().begin(), engine.mood().end());
    for (float weight : weights) out.values.push_back(weight);
  }
  return out;
}

std::string trajectoryCsv(const Trajectory& trajectory) {
  std::string text = "time";
  for (const std::string& column : trajectory.columns) text += "," + column;
  text += "\n";
  const std::size_t width = trajectory.columns.size();
  for (std::size_t row = 0; row < trajectory.times.size(); ++row) {
    text += fixed(trajectory.times[row], 6);
    for (std::size_t c = 0; c < width; ++c) text += "," + fixed(trajectory.values[row * width + c], 6);
    text += "\n";
  }
  return text;
}

std::string trajectorySvg(const Trajectory& trajectory, std::string_view title) {
  const double width = 1200, left = 70, right = 250, top = 60, panel_height = 230, gap = 50;
  const double plot_width = width - left - right;
  struct Panel {
    std::string name;
    std::size_t first, count;
  };
  std::vector<Panel> panels = {
      {"Emotions", 0, trajectory.emotion_count},
      {"Mood", trajectory.emotion_count, trajectory.mood_count},
      {"Expression weights", trajectory.emotion_count + trajectory.mood_count, trajectory.weight_count}};
  std::erase_if(panels, [](const Panel& panel) { return panel.count == 0; });
  const double height = top + static_cast<double>(panels.size()) * (panel_height + gap) + 10;
  const double t0 = trajectory.times.empty() ? 0 : trajectory.times.front();
  double t1 = trajectory.times.empty() ? 1 : trajectory.times.back();
  if (t1 <= t0) t1 = t0 + 1;
  auto xOf = [&](double t) { return left + (t - t0) / (t1 - t0) * plot_width; };
  const std::size_t width_columns = trajectory.columns.size();

  std::string svg;
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fixed(width, 0) + "\" height=\"" +
         fixed(height, 0) + "\" viewBox=\"0 0 " + fixed(width, 0) + " " + fixed(height, 0) +
         "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + fixed(left, 0) + "\" y=\"28\" font-size=\"20\" font-weight=\"bold\">" +
         escapeXml(title) + "</text>\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& panel = panels[p];
    const double y_top = top + static_cast<double>(p) * (panel_height + gap);
    double low = 1e300, high = -1e300;
    for (std::size_t c = panel.first; c < panel.first + panel.count; ++c) {
      low = std::min(low, trajectory.low[c]);
      high = std::max(high, trajectory.high[c]);
    }
    auto yOf = [&](double v) { return y_top + (high - v) / (high - low) * panel_height; };
    svg += "<text x=\"" + fixed(left, 0) + "\" y=\"" + fixed(y_top - 8, 1) +
           "\" font-size=\"15\" font-weight=\"bold\">" + panel.name + "</text>\n";
    svg += "<rect x=\"" + fixed(left, 1) + "\" y=\"" + fixed(y_top, 1) + "\" width=\"" +
           fixed(plot_width, 1) + "\" height=\"" + fixed(panel_height, 1) +
           "\" fill=\"#fafafa\" stroke=\"#444\"/>\n";
    const double y_step = niceStep(high - low, 4);
    for (double v = std::ceil(low / y_step) * y_step; v <= high + 1e-9; v += y_step) {
      const double y = yOf(v);
      svg += "<line x1=\"" + fixed(left, 1) + "\" x2=\"" + fixed(left + plot_width, 1) + "\" y1=\"" +
             fixed(y, 1) + "\" y2=\"" + fixed(y, 1) + "\" stroke=\"#ddd\"/>\n";
      svg += "<text x=\"" + fixed(left - 6, 1) + "\" y=\"" + fixed(y + 4, 1) +
             "\" font-size=\"12\" text-anchor=\"end\">" + fixed(std::fabs(v) < 1e-12 ? 0 : v, 1) +
             "</text>\n";
    }
    const double x_step = niceStep(t1 - t0, 10);
    for (double t = std::ceil(t0 / x_step) * x_step; t <= t1 + 1e-9; t += x_step) {
      const double x = xOf(t);
      svg += "<line x1=\"" + fixed(x, 1) + "\" x2=\"" + fixed(x, 1) + "\" y1=\"" + fixed(y_top, 1) +
             "\" y2=\"" + fixed(y_top + panel_height, 1) + "\" stroke=\"#eee\"/>\n";
      svg += "<text x=\"" + fixed(x, 1) + "\" y=\"" + fixed(y_top + panel_height + 16, 1) +
             "\" font-size=\"12\" text-anchor=\"middle\">" + fixed(t, x_step < 1 ? 1 : 0) + "</text>\n";
    }
    svg += "<text x=\"" + fixed(left + plot_width, 1) + "\" y=\"" + fixed(y_top + panel_height + 32, 1) +
           "\" font-size=\"12\" text-anchor=\"end\">time (s)</text>\n";
    // Event markers.
    for (std::size_t e = 0; e < trajectory.event_times.size(); ++e) {
      const double x = xOf(trajectory.event_times[e]);
      svg += "<line x1=\"" + fixed(x, 1) + "\" x2=\"" + fixed(x, 1) + "\" y1=\"" + fixed(y_top, 1) +
             "\" y2=\"" + fixed(y_top + panel_height, 1) + "\" stroke=\"#666\" stroke-dasharray=\"4,3\"/>\n";
      if (p == 0) {
        const std::string label = trajectory.event_labels[e].empty() ? "event " + std::to_string(e + 1)
                                                                     : trajectory.event_labels[e];
        svg += "<text x=\"" + fixed(x + 3, 1) + "\" y=\"" + fixed(y_top + 4, 1) +
               "\" font-size=\"11\" fill=\"#333\"" + " transform=\"rotate(90 " + fixed(x + 3, 1) + " " +
               fixed(y_top + 4, 1) + ")\">" + escapeXml(label) + "</text>\n";
      }
    }
    // One line per active dimension, legend ordered by how far each one moved.
    struct Line {
      std::size_t column;
      double peak, excursion;
    };
    std::vector<Line> lines;
    for (std::size_t c = panel.first; c < panel.first + panel.count; ++c) {
      double excursion = 0, peak = trajectory.baseline[c];
      for (std::size_t row = 0; row < trajectory.times.size(); ++row) {
        const double v = trajectory.values[row * width_columns + c];
        if (std::fabs(v - trajectory.baseline[c]) > excursion) {
          excursion = std::fabs(v - trajectory.baseline[c]);
          peak = v;
        }
      }
      if (excursion > 1e-3) lines.push_back({c, peak, excursion});
    }
    std::stable_sort(lines.begin(), lines.end(),
                     [](const Line& a, const Line& b) { return a.excursion > b.excursion; });
    if (lines.empty()) {
      svg += "<text x=\"" + fixed(left + plot_width / 2, 1) + "\" y=\"" + fixed(y_top + panel_height / 2, 1) +
             "\" font-size=\"14\" fill=\"#888\" text-anchor=\"middle\">no activity</text>\n";
    }
    for (std::size_t l = 0; l < lines.size(); ++l) {
      const std::size_t c = lines[l].column;
      const std::string color = kColors[l % 10];
      const std::string dash = l >= 10 ? " stroke-dasharray=\"7,3\"" : "";
      std::string points;
      for (std::size_t row = 0; row < trajectory.times.size(); ++row) {
        if (row) points += ' ';
        points += fixed(xOf(trajectory.times[row]), 1) + "," +
                  fixed(yOf(trajectory.values[row * width_columns + c]), 1);
      }
      svg += "<polyline fill=\"none\" stroke=\"" + color + "\" stroke-width=\"2\"" + dash + " points=\"" +
             points + "\"/>\n";
      const double legend_y = y_top + 12 + static_cast<double>(l) * 17;
      if (legend_y > y_top + panel_height + gap - 20) continue;
      const double lx = left + plot_width + 15;
      svg += "<line x1=\"" + fixed(lx, 1) + "\" x2=\"" + fixed(lx + 22, 1) + "\" y1=\"" +
             fixed(legend_y - 4, 1) + "\" y2=\"" + fixed(legend_y - 4, 1) + "\" stroke=\"" + color +
             "\" stroke-width=\"3\"" + dash + "/>\n";
      std::string name = trajectory.columns[c];
      if (name.rfind("weight_", 0) == 0) name = name.substr(7);
      svg += "<text x=\"" + fixed(lx + 28, 1) + "\" y=\"" + fixed(legend_y, 1) + "\" font-size=\"12\">" +
             escapeXml(name) + " (peak " + fixed(lines[l].peak, 2) + ")</text>\n";
    }
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace mien::emotion
