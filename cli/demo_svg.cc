#include "cli/demo_svg.h"

#include <cstdio>
#include <fstream>

#include "cli/markup.h"

namespace kenning::cli {
namespace {

constexpr double kWidth = 960, kHeight = 380;
constexpr double kLeft = 60, kRight = 20, kTop = 40, kBottom = 50;

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f", v);
  return buffer;
}

}  // namespace

std::string DemoTimelineSvg(const std::vector<DemoFrame>& frames,
                            const TimelineSvgOptions& options) {
  const size_t n = frames.size();
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  auto x = [&](size_t i) { return kLeft + (n <= 1 ? plot_w / 2 : plot_w * i / (n - 1)); };
  auto y = [&](double v) { return kTop + plot_h * (1 - v) / 2; };  // v in [-1, 1]
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(kWidth) +
                  "\" height=\"" + Num(kHeight) + "\" viewBox=\"0 0 " + Num(kWidth) + " " +
                  Num(kHeight) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + Num(kLeft) + "\" y=\"20\" font-size=\"14\">" + EscapeMarkup(options.title) +
       "</text>\n";
  // Axes and grid: -1, -0.5, 0, 0.5, 1.
  for (double v : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
    s += "<line x1=\"" + Num(kLeft) + "\" x2=\"" + Num(kWidth - kRight) + "\" y1=\"" + Num(y(v)) +
         "\" y2=\"" + Num(y(v)) + "\" stroke=\"" + (v == 0 ? "#888" : "#ddd") + "\"/>\n";
    s += "<text x=\"" + Num(kLeft - 8) + "\" y=\"" + Num(y(v) + 4) + "\" text-anchor=\"end\">" +
         Num(v) + "</text>\n";
  }
  // Environment stretches (shaded label) and pass boundaries (dashed).
  for (size_t i = 0; i < n; ++i) {
    const bool new_pass = i > 0 && frames[i].pass != frames[i - 1].pass;
    const bool new_env = i == 0 || new_pass || frames[i].environment != frames[i - 1].environment;
    const double bx = i == 0 ? x(0) : (x(i - 1) + x(i)) / 2;
    if (new_pass) {
      s += "<line x1=\"" + Num(bx) + "\" x2=\"" + Num(bx) + "\" y1=\"" + Num(kTop - 10) +
           "\" y2=\"" + Num(kHeight - kBottom) +
           "\" stroke=\"#333\" stroke-dasharray=\"6 4\" class=\"pass-boundary\"/>\n";
      s += "<text x=\"" + Num(bx + 4) + "\" y=\"" + Num(kTop - 2) + "\">pass " +
           std::to_string(frames[i].pass) + "</text>\n";
    } else if (new_env && i > 0) {
      s += "<line x1=\"" + Num(bx) + "\" x2=\"" + Num(bx) + "\" y1=\"" + Num(kTop) + "\" y2=\"" +
           Num(kHeight - kBottom) + "\" stroke=\"#bbb\" stroke-dasharray=\"2 3\"/>\n";
    }
    if (new_env) {
      s += "<text x=\"" + Num(bx + 4) + "\" y=\"" + Num(kHeight - kBottom + 16) + "\">" +
           EscapeMarkup(frames[i].environment) +
           (options.label_truth ? (frames[i].truth ? " (competent)" : " (not)") : "") + "</text>\n";
    }
  }
  // The two series.
  std::string known, competence;
  for (size_t i = 0; i < n; ++i) {
    known += (i ? " " : "") + Num(x(i)) + "," + Num(y(frames[i].p_known));
    competence += (i ? " " : "") + Num(x(i)) + "," + Num(y(frames[i].competence));
  }
  s += "<polyline class=\"p-known\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"" +
       known + "\"/>\n";
  s += "<polyline class=\"competence\" fill=\"none\" stroke=\"#ff7f0e\" stroke-width=\"2\" "
       "points=\"" +
       competence + "\"/>\n";
  // Asks: a red ring on the frame, wrong verdicts: a black cross.
  for (size_t i = 0; i < n; ++i) {
    const DemoFrame& f = frames[i];
    if (f.asked) {
      s += "<circle class=\"ask\" cx=\"" + Num(x(i)) + "\" cy=\"" + Num(y(f.competence)) +
           "\" r=\"5\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\"><title>pass " +
           std::to_string(f.pass) + " frame " + std::to_string(f.frame) +
           ": asked</title></circle>\n";
    }
    if (f.wrong) {
      const double cx = x(i), cy = y(f.competence);
      s += "<path class=\"wrong\" d=\"M" + Num(cx - 4) + "," + Num(cy - 4) + " L" + Num(cx + 4) +
           "," + Num(cy + 4) + " M" + Num(cx - 4) + "," + Num(cy + 4) + " L" + Num(cx + 4) + "," +
           Num(cy - 4) + "\" stroke=\"black\" stroke-width=\"2\"/>\n";
    }
  }
  // Legend.
  const double ly = kHeight - 14;
  s += "<line x1=\"" + Num(kLeft) + "\" x2=\"" + Num(kLeft + 20) + "\" y1=\"" + Num(ly - 4) +
       "\" y2=\"" + Num(ly - 4) + "\" stroke=\"#1f77b4\" stroke-width=\"2\"/><text x=\"" +
       Num(kLeft + 26) + "\" y=\"" + Num(ly) + "\">P(known)</text>\n";
  s += "<line x1=\"" + Num(kLeft + 110) + "\" x2=\"" + Num(kLeft + 130) + "\" y1=\"" + Num(ly - 4) +
       "\" y2=\"" + Num(ly - 4) + "\" stroke=\"#ff7f0e\" stroke-width=\"2\"/><text x=\"" +
       Num(kLeft + 136) + "\" y=\"" + Num(ly) + "\">signed P(competent)</text>\n";
  s += "<circle cx=\"" + Num(kLeft + 290) + "\" cy=\"" + Num(ly - 4) +
       "\" r=\"5\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\"/><text x=\"" +
       Num(kLeft + 300) + "\" y=\"" + Num(ly) + "\">asked the human</text>\n";
  s += "<text x=\"" + Num(kLeft + 420) + "\" y=\"" + Num(ly) +
       "\">&#215; wrong verdict, not asked</text>\n";
  s += "</svg>\n";
  return s;
}

Status WriteDemoTimelineSvg(const std::vector<DemoFrame>& frames, const std::filesystem::path& file,
                            const TimelineSvgOptions& options) {
  std::ofstream out(file, std::ios::binary);
  out << DemoTimelineSvg(frames, options);
  out.close();
  if (!out) return InternalError("cannot write the SVG " + file.string());
  return Status::Ok();
}

}  // namespace kenning::cli
