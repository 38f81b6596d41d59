#include "cli/report_html.h"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string_view>

#include "cli/markup.h"

namespace kenning::cli {
namespace {

using nlohmann::json;

// One assessment as its audit row holds it (reasoning/assessment_record.h).
struct Assessed {
  int64_t seq = 0;
  std::string time, session, skill, action, verdict, source;
  double p_known = 0, competence = 0;
  int64_t prompt_id = 0;
  bool prompt_created = false, timed_out = false;
  json explanation, nearest, versions;
};

// A prompt of the robot: raised, answered, retracted, from their rows.
struct PromptStory {
  int64_t id = 0;
  std::string raised_at, session, skill;
  double p_known = 0;
  struct Answer {
    std::string by, at, comment;
    bool competent = false;
  };
  std::vector<Answer> answers;
  struct Retraction {
    std::string by, at, reason;
  };
  std::vector<Retraction> retractions;
};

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

Assessed ReadAssessed(const ontology::AuditRecord& row) {
  const json d = json::parse(row.details_json, nullptr, false);
  const json& in = At(d, "inputs");
  const json& out = At(d, "outputs");
  Assessed a;
  a.seq = row.seq;
  a.time = row.time;
  a.session = Str(At(in, "session"));
  a.skill = Str(At(in, "skill"));
  a.action = Str(At(out, "action"));
  a.verdict = Str(At(out, "verdict"));
  a.source = Str(At(out, "source"));
  a.p_known = Num(At(At(out, "known"), "p"));
  a.competence = Num(At(out, "competence"));
  a.nearest = At(At(out, "known"), "nearest");
  a.explanation = At(At(out, "expert"), "explanation");
  const json& prompt = At(out, "prompt");
  if (prompt.is_object()) {
    a.prompt_id = At(prompt, "id").is_number_integer() ? At(prompt, "id").get<int64_t>() : 0;
    a.prompt_created = At(prompt, "created").is_boolean() && At(prompt, "created").get<bool>();
    a.timed_out = At(prompt, "timed_out").is_boolean() && At(prompt, "timed_out").get<bool>();
  }
  a.versions = At(d, "versions");
  return a;
}

// Why a frame was sent to request_assistance, in words.
std::string Because(const Assessed& a) {
  if (a.source == "expert" && a.explanation.is_object()) {
    std::string s = "\"" + Str(At(a.explanation, "statement")) + "\": looks like " +
                    Str(At(a.explanation, "environment")) + " " +
                    Fixed(Num(At(a.explanation, "visual"))) + " × relates " +
                    Fixed(Num(At(a.explanation, "semantic"))) + " = " +
                    Fixed(Num(At(a.explanation, "p")));
    const std::string path = Str(At(a.explanation, "path"));
    if (!path.empty()) s += " (" + path + ")";
    return s;
  }
  if (a.source == "memory" && a.nearest.is_object()) {
    return "memory: P(known) " + Fixed(a.p_known) + ", nearest experience #" +
           std::to_string(At(a.nearest, "id").is_number() ? At(a.nearest, "id").get<int64_t>()
                                                          : 0) +
           " (" + Str(At(a.nearest, "label")) + ") at distance " +
           Fixed(Num(At(a.nearest, "distance")));
  }
  if (a.source == "timeout") {
    return "prompt " + std::to_string(a.prompt_id) +
           " was not answered in time: the skill's fallback";
  }
  return a.source;
}

constexpr double kW = 900, kH = 200, kL = 44, kR = 10, kT = 10, kB = 34;
constexpr size_t kMaxPoints = 2000;

// A session's timeline: P(known) (blue) and signed P(competent) (orange) on
// [−1, 1], the action of each frame as a coloured tick below.
std::string SessionSvg(const std::vector<const Assessed*>& frames) {
  const size_t n = frames.size();
  const size_t stride = n > kMaxPoints ? (n + kMaxPoints - 1) / kMaxPoints : 1;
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
  for (size_t i = 0; i < n; i += stride) {
    known += Fixed(x(i), 1) + "," + Fixed(y(frames[i]->p_known), 1) + " ";
    competence += Fixed(x(i), 1) + "," + Fixed(y(frames[i]->competence), 1) + " ";
    const std::string& act = frames[i]->action;
    const char* colour = act == "continue"             ? "#047857"
                         : act == "request_assistance" ? "#b91c1c"
                                                       : "#d97706";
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

std::string ReportHtml(const ReportInput& in) {
  std::vector<Assessed> assessed;
  std::map<int64_t, PromptStory> prompts;
  for (const ontology::AuditRecord& row : in.rows) {
    if (row.action == "assess") {
      assessed.push_back(ReadAssessed(row));
      continue;
    }
    const json d = json::parse(row.details_json, nullptr, false);
    const int64_t id = std::atoll(row.entity_id.c_str());
    PromptStory& p = prompts[id];
    p.id = id;
    if (row.action == "prompt.create") {
      p.raised_at = row.time;
      p.session = Str(At(d, "session"));
      p.skill = Str(At(d, "skill"));
      p.p_known = Num(At(d, "p_known"));
    } else if (row.action == "prompt.answer") {
      p.answers.push_back({row.actor, row.time, Str(At(d, "comment")),
                           At(d, "competent").is_boolean() && At(d, "competent").get<bool>()});
    } else if (row.action == "prompt.retract") {
      p.retractions.push_back({row.actor, row.time, Str(At(d, "reason"))});
    }
  }
  std::map<std::string, std::vector<const Assessed*>> sessions;
  std::map<std::string, int64_t> actions;
  for (const Assessed& a : assessed) {
    sessions[a.session].push_back(&a);
    ++actions[a.action];
  }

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
       std::to_string(assessed.size()) + " in " + std::to_string(sessions.size()) + " sessions");
  std::string acts;
  for (const auto& [action, count] : actions) {
    acts += (acts.empty() ? "" : ", ") + E(action) + " " + std::to_string(count);
  }
  fact("actions", acts.empty() ? "none" : acts);
  fact("prompts", std::to_string(prompts.size()));
  h += "</dl>\n<h2>Audit chain</h2>\n";
  if (in.chain.ok) {
    h += "<p class=\"ok\" id=\"chain\">Verified: the hash chain of all " +
         std::to_string(in.chain.rows) +
         " rows is intact, so no row of this period was changed, removed or inserted.</p>\n";
  } else {
    h += "<p class=\"bad\" id=\"chain\">FAILED at row " +
         std::to_string(in.chain.first_bad.value_or(0)) + " of " + std::to_string(in.chain.rows) +
         ": " + E(in.chain.message) +
         ". The trail was changed after it was written; what follows cannot be trusted.</p>\n";
  }

  // Versions in force: each distinct set, with when it was used.
  h += "<h2>Versions in force</h2>\n<table id=\"versions\">" +
       Head({"from", "to", "assessments", "method", "embedder", "references", "calibration",
             "vectors", "knowledge", "skill settings"});
  std::vector<std::pair<std::string, std::vector<const Assessed*>>> spans;
  for (const Assessed& a : assessed) {
    const std::string key = a.versions.dump();
    if (spans.empty() || spans.back().first != key) spans.push_back({key, {}});
    spans.back().second.push_back(&a);
  }
  for (const auto& [key, list] : spans) {
    const json& v = list.front()->versions;
    h += Row({E(list.front()->time), E(list.back()->time), std::to_string(list.size()),
              E(Str(At(v, "method"))), E(Str(At(v, "embedder"))), E(Str(At(v, "references"))),
              E(Str(At(v, "calibration"))), E(Str(At(v, "vectors"))), E(Str(At(v, "knowledge"))),
              E(Str(At(v, "settings")))});
  }
  h += "</table>\n";

  h += "<h2>Sessions</h2>\n";
  for (const auto& [session, frames] : sessions) {
    std::map<std::string, int64_t> counts;
    for (const Assessed* a : frames) ++counts[a->action];
    std::string c;
    for (const auto& [action, count] : counts) {
      c += (c.empty() ? "" : ", ") + E(action) + " " + std::to_string(count);
    }
    h += "<h3 class=\"session\">" + E(session.empty() ? "(no session)" : session) + "</h3><p>" +
         std::to_string(frames.size()) + " frames, " + E(frames.front()->time) + " to " +
         E(frames.back()->time) + ": " + c + "</p>\n" + SessionSvg(frames) + "\n";
  }

  h += "<h2>Asks and answers</h2>\n<table id=\"prompts\">" +
       Head({"prompt", "raised", "session", "skill", "P(known)", "answers", "retractions"});
  for (const auto& [id, p] : prompts) {
    std::string answers, retractions;
    for (const auto& a : p.answers) {
      answers += (a.competent ? "competent" : "not competent") + std::string(" by ") + E(a.by) +
                 " at " + E(a.at) + (a.comment.empty() ? "" : ": " + E(a.comment)) + "<br>";
    }
    for (const auto& r : p.retractions) {
      retractions += "by " + E(r.by) + " at " + E(r.at) +
                     (r.reason.empty() ? "" : ": " + E(r.reason)) + "<br>";
    }
    h += Row({std::to_string(id), E(p.raised_at), E(p.session), E(p.skill), Fixed(p.p_known),
              answers.empty() ? "<span class=\"bad\">unanswered</span>" : answers, retractions});
  }
  h += "</table>\n";

  h += "<h2>Every request_assistance</h2>\n<table id=\"assistance\">" +
       Head({"time", "session", "decided by", "competence", "because"});
  for (const Assessed& a : assessed) {
    if (a.action != "request_assistance") continue;
    h += Row({E(a.time), E(a.session), E(a.source), Fixed(a.competence), E(Because(a))});
  }
  h += "</table>\n";

  h += "<h2>Knowledge and settings changes</h2>\n<table id=\"changes\">" +
       Head({"time", "by", "change", "entity"});
  for (const ontology::AuditRecord& c : in.changes) {
    h += Row({E(c.time), E(c.actor), E(c.action), E(c.entity + " " + c.entity_id)});
  }
  h += "</table>\n</body></html>\n";
  return h;
}

}  // namespace kenning::cli
