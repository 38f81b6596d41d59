#include "cli/report_html.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cli/markup.h"

namespace kenning::cli {
namespace {

using nlohmann::json;

const json& At(const json& j, std::string_view key) {
  static const json kNull;
  if (!j.is_object()) return kNull;
  auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}
std::string Str(const json& j) { return j.is_string() ? j.get<std::string>() : ""; }
double Num(const json& j) { return j.is_number() ? j.get<double>() : 0.0; }

std::string Fixed(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

std::string E(std::string_view s) { return EscapeMarkup(s); }

// One assessment as its audit row holds it (reasoning/assessment_record.h),
// while the row is read.
struct Assessed {
  std::string time, session, action, source;
  double p_known = 0, competence = 0;
  int64_t prompt_id = 0;
  json explanation, nearest, versions;
};

Assessed ReadAssessed(const ontology::AuditRecord& row) {
  const json d = json::parse(row.details_json, nullptr, false);
  const json& in = At(d, "inputs");
  const json& out = At(d, "outputs");
  Assessed a;
  a.time = row.time;
  a.session = Str(At(in, "session"));
  a.action = Str(At(out, "action"));
  a.source = Str(At(out, "source"));
  a.p_known = Num(At(At(out, "known"), "p"));
  a.competence = Num(At(out, "competence"));
  a.nearest = At(At(out, "known"), "nearest");
  a.explanation = At(At(out, "expert"), "explanation");
  const json& prompt = At(out, "prompt");
  if (prompt.is_object() && At(prompt, "id").is_number_integer()) {
    a.prompt_id = At(prompt, "id").get<int64_t>();
  }
  a.versions = At(d, "versions");
  return a;
}

int64_t IdOf(const json& j) { return j.is_number_integer() ? j.get<int64_t>() : 0; }

// Why a frame was sent to request_assistance: a key (frames of a session in
// a row with the same key are one run) and the words.
std::pair<std::string, std::string> Because(const Assessed& a) {
  if (a.source == "expert" && a.explanation.is_object()) {
    std::string s = "\"" + Str(At(a.explanation, "statement")) + "\": looks like " +
                    Str(At(a.explanation, "environment")) + " " +
                    Fixed(Num(At(a.explanation, "visual"))) + " × relates " +
                    Fixed(Num(At(a.explanation, "semantic"))) + " = " +
                    Fixed(Num(At(a.explanation, "p")));
    const std::string path = Str(At(a.explanation, "path"));
    if (!path.empty()) s += " (" + path + ")";
    return {"expert " + std::to_string(IdOf(At(a.explanation, "statement_id"))) + " " +
                Str(At(a.explanation, "environment")),
            s};
  }
  if (a.source == "memory" && a.nearest.is_object()) {
    const int64_t id = IdOf(At(a.nearest, "id"));
    return {"memory " + std::to_string(id),
            "memory: P(known) " + Fixed(a.p_known) + ", nearest experience #" + std::to_string(id) +
                " (" + Str(At(a.nearest, "label")) + ") at distance " +
                Fixed(Num(At(a.nearest, "distance")))};
  }
  if (a.source == "timeout") {
    return {"timeout " + std::to_string(a.prompt_id),
            "prompt " + std::to_string(a.prompt_id) +
                " was not answered in time: the skill's fallback"};
  }
  return {a.source, a.source};
}

constexpr double kW = 900, kH = 200, kL = 44, kR = 10, kT = 10, kB = 34;
constexpr size_t kMaxPoints = 2000;

// A session's timeline: P(known) (blue) and signed P(competent) (orange) on
// [−1, 1], the action of each frame as a coloured tick below.
struct Point {
  double p_known = 0, competence = 0;
  char action = 'a';  // 'c' continue, 'a' ask_human, 's' request_assistance
};

// `frames` are every `stride`-th frame of the session.
std::string SessionSvg(const std::vector<Point>& frames, size_t stride) {
  const size_t n = frames.size();
  const double pw = kW - kL - kR, ph = kH - kT - kB;
  auto x = [&](size_t i) { return kL + (n <= 1 ? pw / 2 : pw * i / (n - 1)); };
  auto y = [&](double v) { return kT + ph * (1 - v) / 2; };
  std::string s = "<svg class=\"timeline\" viewBox=\"0 0 " + Fixed(kW, 0) + " " + Fixed(kH, 0) +
                  "\" role=\"img\" aria-label=\"P(known) and competence per frame\">";
  for (double v : {-1.0, 0.0, 1.0}) {
    s += "<line x1=\"" + Fixed(kL, 1) + "\" x2=\"" + Fixed(kW - kR, 1) + "\" y1=\"" +
         Fixed(y(v), 1) + "\" y2=\"" + Fixed(y(v), 1) + "\" stroke=\"#ccc\"/><text x=\"" +
         Fixed(kL - 6, 1) + "\" y=\"" + Fixed(y(v) + 4, 1) + "\" text-anchor=\"end\">" +
         Fixed(v, 0) + "</text>";
  }
  std::string known, competence, ticks;
  for (size_t i = 0; i < n; ++i) {
    known += Fixed(x(i), 1) + "," + Fixed(y(frames[i].p_known), 1) + " ";
    competence += Fixed(x(i), 1) + "," + Fixed(y(frames[i].competence), 1) + " ";
    const char act = frames[i].action;
    const char* colour = act == 'c' ? "#047857" : act == 's' ? "#b91c1c" : "#d97706";
    ticks += "<rect class=\"act\" x=\"" + Fixed(x(i) - 1, 1) + "\" y=\"" + Fixed(kH - kB + 6, 1) +
             "\" width=\"2\" height=\"10\" fill=\"" + colour + "\"/>";
  }
  s += "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"" + known +
       "\"/><polyline fill=\"none\" stroke=\"#ff7f0e\" stroke-width=\"1.5\" points=\"" +
       competence + "\"/>" + ticks;
  s += "<text x=\"" + Fixed(kL, 1) + "\" y=\"" + Fixed(kH - 4, 1) +
       "\">blue P(known), orange signed P(competent); ticks: green continue, amber ask_human, "
       "red request_assistance";
  if (stride > 1) s += " (every " + std::to_string(stride) + "th frame drawn)";
  s += "</text></svg>";
  return s;
}

std::string Row(const std::vector<std::string>& cells) {
  std::string s = "<tr>";
  for (const std::string& c : cells) s += "<td>" + c + "</td>";
  return s + "</tr>\n";
}

std::string Head(const std::vector<std::string>& cells) {
  std::string s = "<thead><tr>";
  for (const std::string& c : cells) s += "<th>" + E(c) + "</th>";
  return s + "</tr></thead>\n";
}

constexpr std::string_view kStyle =
    "body{font-family:sans-serif;margin:24px;color:#1f2933;max-width:1100px}"
    "h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ccd}"
    "table{border-collapse:collapse;width:100%;font-size:13px;margin:8px 0}"
    "td,th{border:1px solid #dde;padding:3px 6px;text-align:left;vertical-align:top}"
    "th{background:#f1f4f8}#versions{table-layout:fixed}#versions td{word-break:break-all}"
    ".ok{color:#047857;font-weight:600}"
    ".bad{color:#b91c1c;font-weight:700}.timeline{width:100%;height:auto;font-size:11px}"
    "dl{display:grid;grid-template-columns:max-content 1fr;gap:2px 12px}dt{font-weight:600}";

}  // namespace

struct Report::State {
  ReportHeader header;
  ontology::AuditVerification chain;
  int64_t assessments = 0;
  std::map<std::string, int64_t> actions;

  // A session: its counts and every stride-th frame (the stride doubles,
  // and every other point is dropped, whenever 2 × kMaxPoints are kept).
  struct Session {
    int64_t frames = 0;
    std::string first, last;
    std::map<std::string, int64_t> actions;
    std::vector<Point> points;
    size_t stride = 1;
  };
  std::map<std::string, Session> sessions;

  struct Span {
    std::string key, from, to;
    int64_t count = 0;
    json versions;
  };
  std::vector<Span> versions;

  struct Prompt {
    std::string raised_at, session, skill;
    double p_known = 0;
    std::vector<std::string> answers, retractions;  // as HTML
  };
  std::map<int64_t, Prompt> prompts;

  struct StopRun {
    std::string session, from, to, source, key, because;
    int64_t frames = 0;
    double competence = 0;  // of the run's first frame
  };
  std::vector<StopRun> stops;
  std::map<std::string, size_t> open_run;  // session -> its run in `stops`, while it lasts

  std::vector<std::pair<int64_t, std::string>> changes;  // by seq, rows as HTML
};

Report::Report(ReportHeader header) : s_(std::make_unique<State>()) {
  s_->header = std::move(header);
}
Report::~Report() = default;

int64_t Report::assessments() const { return s_->assessments; }
void Report::SetChain(const ontology::AuditVerification& chain) { s_->chain = chain; }

void Report::AddAssessment(const ontology::AuditRecord& row) {
  const Assessed a = ReadAssessed(row);
  ++s_->assessments;
  ++s_->actions[a.action];
  State::Session& session = s_->sessions[a.session];
  if (session.frames == 0) session.first = a.time;
  session.last = a.time;
  ++session.actions[a.action];
  if (session.frames % static_cast<int64_t>(session.stride) == 0) {
    const char act = a.action == "continue" ? 'c' : a.action == "request_assistance" ? 's' : 'a';
    session.points.push_back({a.p_known, a.competence, act});
    if (session.points.size() >= 2 * kMaxPoints) {
      std::vector<Point> kept;
      for (size_t i = 0; i < session.points.size(); i += 2) kept.push_back(session.points[i]);
      session.points = std::move(kept);
      session.stride *= 2;
    }
  }
  ++session.frames;

  const std::string key = a.versions.dump();
  if (s_->versions.empty() || s_->versions.back().key != key) {
    s_->versions.push_back({key, a.time, a.time, 0, a.versions});
  }
  s_->versions.back().to = a.time;
  ++s_->versions.back().count;

  auto run = s_->open_run.find(a.session);
  if (a.action != "request_assistance") {
    if (run != s_->open_run.end()) s_->open_run.erase(run);
    return;
  }
  auto [because_key, because] = Because(a);
  if (run != s_->open_run.end() && s_->stops[run->second].key == because_key) {
    State::StopRun& r = s_->stops[run->second];
    r.to = a.time;
    ++r.frames;
    return;
  }
  s_->stops.push_back({a.session, a.time, a.time, a.source, because_key, because, 1, a.competence});
  s_->open_run[a.session] = s_->stops.size() - 1;
}

void Report::AddPromptEvent(const ontology::AuditRecord& row) {
  const json d = json::parse(row.details_json, nullptr, false);
  State::Prompt& p = s_->prompts[std::atoll(row.entity_id.c_str())];
  if (row.action == "prompt.create") {
    p.raised_at = row.time;
    p.session = Str(At(d, "session"));
    p.skill = Str(At(d, "skill"));
    p.p_known = Num(At(d, "p_known"));
  } else if (row.action == "prompt.answer") {
    const bool competent = At(d, "competent").is_boolean() && At(d, "competent").get<bool>();
    const std::string comment = Str(At(d, "comment"));
    p.answers.push_back(std::string(competent ? "competent" : "not competent") + " by " +
                        E(row.actor) + " at " + E(row.time) +
                        (comment.empty() ? "" : ": " + E(comment)));
  } else if (row.action == "prompt.retract") {
    const std::string reason = Str(At(d, "reason"));
    p.retractions.push_back("by " + E(row.actor) + " at " + E(row.time) +
                            (reason.empty() ? "" : ": " + E(reason)));
  }
}

void Report::AddChange(const ontology::AuditRecord& c) {
  s_->changes.emplace_back(
      c.seq, Row({E(c.time), E(c.actor), E(c.action), E(c.entity + " " + c.entity_id)}));
}

std::string Report::Html() const {
  const State& st = *s_;
  const ReportHeader& in = st.header;
  auto counts = [](const std::map<std::string, int64_t>& by_action) {
    std::string c;
    for (const auto& [action, count] : by_action) {
      c += (c.empty() ? "" : ", ") + E(action) + " " + std::to_string(count);
    }
    return c.empty() ? std::string("none") : c;
  };
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>kenning audit report: " +
      E(in.robot) + "</title><style>" + std::string(kStyle) + "</style></head><body>\n";
  h += "<h1>kenning audit report: robot " + E(in.robot) + "</h1>\n<dl>";
  auto fact = [&](const std::string& k, const std::string& v) {
    h += "<dt>" + E(k) + "</dt><dd>" + v + "</dd>";
  };
  fact("period", E(in.since.empty() ? "the beginning" : in.since) + " to " +
                     E(in.until.empty() ? "the end of the trail" : in.until));
  fact("generated", E(in.generated_at));
  fact("store", E(in.store));
  fact("assessments",
       std::to_string(st.assessments) + " in " + std::to_string(st.sessions.size()) + " sessions");
  fact("actions", counts(st.actions));
  fact("prompts", std::to_string(st.prompts.size()));
  h += "</dl>\n<h2>Audit chain</h2>\n";
  if (st.chain.ok) {
    h += "<p class=\"ok\" id=\"chain\">Verified: the hash chain of all " +
         std::to_string(st.chain.rows) +
         " rows is intact, so no row of this period was changed, removed or inserted.</p>\n";
  } else {
    h += "<p class=\"bad\" id=\"chain\">FAILED at row " +
         std::to_string(st.chain.first_bad.value_or(0)) + " of " + std::to_string(st.chain.rows) +
         ": " + E(st.chain.message) +
         ". The trail was changed after it was written; what follows cannot be trusted.</p>\n";
  }

  h += "<h2>Versions in force</h2>\n<table id=\"versions\">" +
       Head({"from", "to", "assessments", "method", "embedder", "references", "calibration",
             "vectors", "knowledge", "skill settings"});
  for (const State::Span& span : st.versions) {
    const json& v = span.versions;
    h += Row({E(span.from), E(span.to), std::to_string(span.count), E(Str(At(v, "method"))),
              E(Str(At(v, "embedder"))), E(Str(At(v, "references"))), E(Str(At(v, "calibration"))),
              E(Str(At(v, "vectors"))), E(Str(At(v, "knowledge"))), E(Str(At(v, "settings")))});
  }
  h += "</table>\n<h2>Sessions</h2>\n";
  for (const auto& [name, session] : st.sessions) {
    h += "<h3 class=\"session\">" + E(name.empty() ? "(no session)" : name) + "</h3><p>" +
         std::to_string(session.frames) + " frames, " + E(session.first) + " to " +
         E(session.last) + ": " + counts(session.actions) + "</p>\n" +
         SessionSvg(session.points, session.stride) + "\n";
  }

  h += "<h2>Asks and answers</h2>\n<table id=\"prompts\">" +
       Head({"prompt", "raised", "session", "skill", "P(known)", "answers", "retractions"});
  for (const auto& [id, p] : st.prompts) {
    std::string answers, retractions;
    for (const std::string& a : p.answers) answers += a + "<br>";
    for (const std::string& r : p.retractions) retractions += r + "<br>";
    h += Row({std::to_string(id), E(p.raised_at), E(p.session), E(p.skill), Fixed(p.p_known),
              answers.empty() ? "<span class=\"bad\">unanswered</span>" : answers, retractions});
  }
  h += "</table>\n";

  h += "<h2>Every request_assistance</h2>\n<p>Consecutive frames of a session stopped for the "
       "same reason are one row; the reason is that of the run's first frame.</p>\n"
       "<table id=\"assistance\">" +
       Head({"from", "to", "frames", "session", "decided by", "competence", "because"});
  for (const State::StopRun& r : st.stops) {
    h += Row({E(r.from), E(r.to), "<span class=\"frames\">" + std::to_string(r.frames) + "</span>",
              E(r.session), E(r.source), Fixed(r.competence), E(r.because)});
  }
  h += "</table>\n";

  h += "<h2>Knowledge and settings changes</h2>\n<table id=\"changes\">" +
       Head({"time", "by", "change", "entity"});
  std::vector<std::pair<int64_t, std::string>> changes = st.changes;
  std::sort(changes.begin(), changes.end());
  for (const auto& [seq, row] : changes) h += row;
  h += "</table>\n</body></html>\n";
  return h;
}

}  // namespace kenning::cli
