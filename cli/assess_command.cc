// `kenning assess`: one image or embedding against a data dir's store, the
// way the service answers a robot's frame: verdict, P(known), explanation and
// action. Read-only unless --record (then audited, and a prompt is raised
// when nobody knows the place).

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "base/paths.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "ontology/skill.h"
#include "ontology/sqlite_store.h"
#include "reasoning/competence_service.h"
#include "reasoning/reference_adapter.h"
#include "references/npy_reader.h"
#include "references/reference_builder.h"
#include "references/reference_set.h"
#include "vision/embedder_factory.h"
#include "vision/image_decoder.h"
#include "wordvec/word_vectors.h"

namespace kenning::cli {
namespace {

namespace fs = std::filesystem;

struct AssessArgs {
  std::string input, data = "var", references, vectors = "var/vectors/wink-100d.kvec";
  std::string embedder = "mobilenetv2", method = "default", robot = "cli", skill;
  bool json = false, record = false;
};

template <typename T>
T OrFail(StatusOr<T> value, const std::string& context) {
  if (!value.ok()) Fail(value.status().WithContext(context));
  return *std::move(value);
}

// An embedding from .npy (one row) or a JSON array (or {"embedding": [...]}).
StatusOr<search::Vector> ReadEmbedding(const fs::path& path) {
  if (path.extension() == ".npy") {
    KENNING_ASSIGN_OR_RETURN(search::Matrix m, references::ReadNpyFloat32(path));
    if (m.rows() != 1) {
      return InvalidArgumentError("'" + path.string() + "' holds " + std::to_string(m.rows()) +
                                  " rows; give one embedding");
    }
    return search::Vector(m.row(0).transpose());
  }
  std::ifstream file(path);
  if (!file) return NotFoundError("cannot open '" + path.string() + "'");
  nlohmann::json j = nlohmann::json::parse(file, nullptr, false);
  if (j.is_object() && j.contains("embedding")) j = j["embedding"];
  if (!j.is_array() || j.empty()) {
    return InvalidArgumentError("'" + path.string() +
                                "' is not a JSON array of numbers (or {\"embedding\": [...]})");
  }
  search::Vector v(static_cast<Eigen::Index>(j.size()));
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) {
      return InvalidArgumentError("'" + path.string() + "': element " + std::to_string(i) +
                                  " is not a number");
    }
    v[static_cast<Eigen::Index>(i)] = j[i].get<float>();
  }
  return v;
}

references::ReferenceSet OpenReferences(const AssessArgs& args,
                                        const vision::VisualEmbedder& embedder) {
  std::string source = args.references;
  if (source.empty()) {
    auto shared = FindSharedData("datasets/scene15/train");
    if (!shared) Fail(NotFoundError("no reference set: pass --references FILE|DIR"));
    source = shared->string();
  }
  if (fs::is_regular_file(source))
    return OrFail(references::LoadReferenceSet(source), "--references");
  if (!fs::is_directory(source)) {
    Fail(NotFoundError("--references '" + source +
                       "' is neither a reference file nor an image folder"));
  }
  references::ReferenceBuildOptions build;
  build.dataset = fs::path(source).lexically_normal().string();
  return OrFail(references::BuildReferenceSet(source, embedder, build), "--references " + source);
}

nlohmann::json Evidence(const reasoning::ExpertEvidence& e) {
  return {{"statement", e.statement},
          {"environment", e.environment},
          {"visual", e.visual},
          {"semantic", e.semantic},
          {"p", e.p},
          {"path", e.path}};
}

void Print(const reasoning::Assessment& a, bool json) {
  const reasoning::ExpertEvidence& why = a.expert.explanation;
  if (json) {
    nlohmann::json out = {{"verdict", reasoning::VerdictName(a.decision.verdict)},
                          {"action", reasoning::ActionName(a.decision.action)},
                          {"competence", a.decision.competence},
                          {"source", a.decision.source},
                          {"p_known", a.known.p_known},
                          {"known_threshold", a.known_threshold},
                          {"known_by", a.known.source},
                          {"method", a.versions.method}};
    if (a.known.has_nearest) {
      out["nearest"] = {{"experience", a.known.nearest_id}, {"distance", a.known.distance}};
    }
    if (a.expert.has_statements) out["explanation"] = Evidence(why);
    if (a.prompt) out["prompt"] = {{"id", a.prompt->id}, {"created", a.prompt->created}};
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::printf("verdict     %s (competence %+.3f, from %s)\n",
              reasoning::VerdictName(a.decision.verdict), a.decision.competence,
              a.decision.source.c_str());
  std::printf("P(known)    %.3f (threshold %.2f, by %s)\n", a.known.p_known, a.known_threshold,
              a.known.source.c_str());
  if (a.expert.has_statements) {
    std::printf("explanation '%s': looks like %s %.2f x %s relates %.2f = %.2f%s%s\n",
                why.statement.c_str(), why.environment.c_str(), why.visual, why.environment.c_str(),
                why.semantic, why.p, why.path.empty() ? "" : "; ", why.path.c_str());
  } else {
    std::printf("explanation no competence statements for this skill\n");
  }
  std::printf("action      %s\n", reasoning::ActionName(a.decision.action));
  if (a.prompt) std::printf("prompt      %lld\n", static_cast<long long>(a.prompt->id));
}

void Run(const AssessArgs& args) {
  const reasoning::MethodConfig method = OrFail(reasoning::MethodByName(args.method), "--method");
  auto vectors = OrFail(wordvec::WordVectors::Load(args.vectors), "--vectors " + args.vectors);
  reasoning::SemanticSpace semantic(vectors);
  std::unique_ptr<vision::VisualEmbedder> embedder =
      OrFail(vision::MakeEmbedder(args.embedder), "--embedder");
  const fs::path input(args.input);
  if (!fs::is_regular_file(input)) Fail(NotFoundError("no file '" + args.input + "'"));
  const std::string ext = input.extension().string();
  search::Vector embedding =
      ext == ".npy" || ext == ".json"
          ? OrFail(ReadEmbedding(input), args.input)
          : OrFail(embedder->Embed(OrFail(vision::ReadImageFile(input), args.input)), args.input);
  auto store = OrFail(ontology::SqliteStore::OpenDataDir(args.data), "--data " + args.data);
  // The skill's name by the one rule (ontology/skill.h), and a skill that exists.
  const std::string skill =
      args.skill.empty() ? "" : OrFail(ontology::SkillName(args.skill), "--skill");
  if (!skill.empty()) (void)OrFail(store->GetSkill(skill), "--skill");
  references::ReferenceSet refs = OpenReferences(args, *embedder);
  reasoning::ServiceOptions options;
  options.method = method;
  options.references = reasoning::ToEnvironments(refs);
  options.references_name = refs.dataset;
  options.embedder = embedder->name() + " " + embedder->version();
  options.semantic = &semantic;
  options.audit_assessments = args.record;
  options.raise_prompts = args.record;
  auto service = OrFail(reasoning::CompetenceService::Create(*store, std::move(options)), "");
  reasoning::Frame frame;
  frame.robot = args.robot;
  frame.skill = skill;
  frame.embedding = std::move(embedding);
  Print(OrFail(service->Assess(frame, ontology::LocalOperator()), args.input), args.json);
}

CommandRegistration reg(Command("assess").order, [](CLI::App& root) {
  auto args = std::make_shared<AssessArgs>();
  CLI::App* sub = AddCommand(root, "assess");
  sub->add_option("input", args->input, "Image file, .npy (one row) or .json embedding")
      ->required();
  sub->add_option("--data", args->data, "Folder of the store")->capture_default_str();
  sub->add_option("--references", args->references,
                  "Reference file or image folder (default: the shared scene15 train split)");
  sub->add_option("--vectors", args->vectors, "Word vectors")->capture_default_str();
  sub->add_option("--embedder", args->embedder, "mobilenetv2, gist or an ONNX config")
      ->capture_default_str();
  sub->add_option("--method", args->method, "default or paper")->capture_default_str();
  sub->add_option("--skill", args->skill, "Skill (default: the default skill)");
  sub->add_option("--robot", args->robot, "Robot name recorded with --record")
      ->capture_default_str();
  sub->add_flag("--record", args->record,
                "Audit the assessment and raise a prompt when unknown (default: read-only)");
  sub->add_flag("--json", args->json, "Print the assessment as JSON");
  sub->callback([args] { Run(*args); });
});

}  // namespace
}  // namespace kenning::cli
