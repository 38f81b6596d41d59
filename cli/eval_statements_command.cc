// `kenning eval-statements`: what competence statements do on a fresh store,
// with and without the default knowledge graph. Fits the word-similarity
// calibration on validation concepts (never the table's) and the reference
// images (leave-one-out), then measures each table statement on the held-out
// images: the share of frames under its concept sent to request_assistance,
// and of the others.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/paths.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "cli/eval_inputs.h"
#include "ontology/default_graph.h"
#include "ontology/sqlite_store.h"
#include "reasoning/ca_expert.h"
#include "reasoning/reference_adapter.h"
#include "reasoning/statement_evaluation.h"
#include "references/reference_set.h"
#include "vision/embedder_factory.h"
#include "wordvec/word_vectors.h"

namespace kenning::cli {
namespace {

namespace fs = std::filesystem;

struct Args {
  std::string dataset, places365, json;
  EvalInputs inputs;
  bool similarities = false;
  std::vector<std::string> statements = {"nature", "indoors",   "streets", "kitchens",
                                         "water",  "buildings", "home",    "traffic"};
  std::vector<std::string> validation = {
      "outdoors", "man-made", "city",        "vegetation", "rooms",       "workplace", "beach",
      "woods",    "downtown", "skyscrapers", "shops",      "countryside", "motorway",  "factory"};
};

// The split's embeddings, cached under --cache by folder and embedder.
references::ReferenceSet Embedded(const fs::path& folder, const Args& args,
                                  const vision::VisualEmbedder& embedder) {
  auto set = EmbeddedFolder(folder, embedder, args.inputs.cache, "split-");
  if (!set.ok()) Fail(set.status());
  return *std::move(set);
}

// The graph of a fresh store: one concept per reference environment, no edges.
ontology::KnowledgeGraph FreshGraph(const std::vector<std::string>& environments) {
  std::vector<ontology::Concept> concepts;
  for (size_t e = 0; e < environments.size(); ++e) {
    concepts.push_back({static_cast<int64_t>(e + 1),
                        environments[e],
                        environments[e],
                        {},
                        ontology::ConceptKind::kReference,
                        "kenning",
                        ""});
  }
  auto graph = ontology::KnowledgeGraph::Build(concepts, {});
  if (!graph.ok()) Fail(graph.status());
  return *std::move(graph);
}

// The graph of a fresh store once seeded (ontology/default_graph.h).
ontology::KnowledgeGraph SeededGraph(const std::vector<std::string>& environments,
                                     const Args& args) {
  const fs::path dir =
      fs::temp_directory_path() / ("kenning-eval-statements-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  StatusOr<ontology::KnowledgeGraph> graph = [&]() -> StatusOr<ontology::KnowledgeGraph> {
    KENNING_ASSIGN_OR_RETURN(auto store, ontology::SqliteStore::OpenDataDir(dir));
    ontology::DefaultGraphSources sources;
    if (!args.places365.empty()) sources.places365 = args.places365;
    sources.environments = environments;
    KENNING_RETURN_IF_ERROR(ontology::SeedDefaultGraphOnce(*store, sources).status());
    return store->LoadGraph();
  }();
  fs::remove_all(dir);
  if (!graph.ok()) Fail(graph.status().WithContext("seeding the default graph"));
  return *std::move(graph);
}

std::string Percent(int64_t part, int64_t whole) {
  char text[48];
  std::snprintf(text, sizeof(text), "%5.1f%% (%lld/%lld)", whole ? 100.0 * part / whole : 0.0,
                static_cast<long long>(part), static_cast<long long>(whole));
  return text;
}

nlohmann::json ToJson(const reasoning::StatementRates& r) {
  return {{"under", r.under},
          {"under_frames", r.under_frames},
          {"under_acted", r.under_acted},
          {"other_frames", r.other_frames},
          {"other_acted", r.other_acted}};
}

// Each concept's cosine with every environment's name, and the calibrated
// weight q_e it gets.
void PrintSimilarities(const Args& args, const reasoning::StatementWorld& world,
                       const reasoning::WordCalibration& fit) {
  reasoning::MethodConfig plain = world.method;
  plain.word_calibration.enabled = false;
  auto words =
      reasoning::ExpertModel::Build(world.environment_words, world.environments, {}, plain);
  if (!words.ok()) Fail(words.status());
  std::printf("\n%-12s", "cosine (q)");
  for (const std::string& e : world.environments) std::printf(" %12.12s", e.c_str());
  std::printf("\n");
  std::vector<std::string> concepts = args.validation;
  concepts.insert(concepts.end(), args.statements.begin(), args.statements.end());
  for (const std::string& c : concepts) {
    auto p = world.semantic->Embed(c);
    if (!p.ok()) Fail(p.status());
    const std::vector<double> s =
        words->SemanticRelatedness(reasoning::SemanticSpace::For(*p, plain));
    const std::vector<double> z = reasoning::StandardisedSimilarity(s);
    std::printf("%-12.12s", c.c_str());
    for (size_t e = 0; e < s.size(); ++e) {
      std::printf("  %.2f (%.2f)", s[e], reasoning::CalibratedWordWeight(fit, z[e], s[e]));
    }
    std::printf("\n");
  }
}

void Run(const Args& args) {
  if (args.dataset.empty()) Fail(InvalidArgumentError("give --dataset DIR (with train/, test/)"));
  auto vectors = wordvec::WordVectors::Open(args.inputs.vectors);
  if (!vectors.ok()) {
    Fail(vectors.status().WithContext("--vectors (run scripts/setup to convert the defaults)"));
  }
  reasoning::SemanticSpace semantic(*vectors);
  auto embedder = vision::MakeEmbedder(args.inputs.embedder);
  if (!embedder.ok()) Fail(embedder.status());
  const references::ReferenceSet train =
      Embedded(fs::path(args.dataset) / "train", args, **embedder);
  const references::ReferenceSet test = Embedded(fs::path(args.dataset) / "test", args, **embedder);

  const std::vector<reasoning::EnvironmentImages> envs = reasoning::ToEnvironments(train);
  reasoning::StatementWorld world;
  world.method = reasoning::DefaultMethod();
  world.semantic = &semantic;
  world.environment_words.resize(static_cast<Eigen::Index>(envs.size()),
                                 static_cast<Eigen::Index>(semantic.dim()));
  for (size_t e = 0; e < envs.size(); ++e) {
    world.environments.push_back(envs[e].name);
    auto p = semantic.Embed(envs[e].phrase.empty() ? envs[e].name : envs[e].phrase);
    if (!p.ok()) Fail(p.status().WithContext("environment '" + envs[e].name + "'"));
    world.environment_words.row(static_cast<Eigen::Index>(e)) =
        reasoning::SemanticSpace::For(*p, world.method).transpose();
  }
  auto cal = reasoning::CalibrateSpace(envs, world.method);
  if (!cal.ok()) Fail(cal.status());
  auto visual = reasoning::VisualSpace::Build(envs, world.method, cal->scale, cal->kernel_width);
  if (!visual.ok()) Fail(visual.status());
  const ontology::KnowledgeGraph fresh = FreshGraph(world.environments);
  const ontology::KnowledgeGraph seeded = SeededGraph(world.environments, args);

  // 1. The word calibration, fitted on the validation concepts.
  auto fitted = reasoning::FitWordCalibration(args.validation, seeded, world);
  if (!fitted.ok()) Fail(fitted.status());
  const reasoning::WordCalibration& shipped = world.method.word_calibration;
  std::printf(
      "word calibration fitted on %zu validation concepts x %zu environments:\n"
      "  fitted:  z_slope %.3f  cosine_slope %.3f  intercept %.3f\n"
      "  shipped: z_slope %.3f  cosine_slope %.3f  intercept %.3f (%s)\n",
      args.validation.size(), world.environments.size(), fitted->z_slope, fitted->cosine_slope,
      fitted->intercept, shipped.z_slope, shipped.cosine_slope, shipped.intercept,
      shipped.enabled ? "enabled" : "disabled");

  nlohmann::json out = {{"dataset", args.dataset},
                        {"embedder", train.embedder_version},
                        {"vectors", semantic.version()},
                        {"threshold", world.method.expert_threshold},
                        {"fitted",
                         {{"z_slope", fitted->z_slope},
                          {"cosine_slope", fitted->cosine_slope},
                          {"intercept", fitted->intercept}}},
                        {"validation", nlohmann::json::object()},
                        {"table", nlohmann::json::object()}};
  if (args.similarities) PrintSimilarities(args, world, *fitted);
  // 2. Validation: the reference images as frames (leave-one-out), the
  // validation concepts, no graph, the fitted calibration.
  reasoning::StatementWorld validation_world = world;
  validation_world.method.word_calibration = *fitted;
  const reasoning::ReferenceFrames train_frames = reasoning::ReferenceFrames::Build(*visual);
  std::printf("\nvalidation (train images leave-one-out, no graph, fitted calibration):\n");
  std::printf("%-14s %-22s %-22s  under\n", "concept", "under it: acted", "others: acted");
  for (const std::string& c : args.validation) {
    auto r = reasoning::RateStatement(c, fresh, seeded, validation_world, train_frames);
    if (!r.ok()) Fail(r.status());
    std::printf("%-14s %-22s %-22s\n", c.c_str(), Percent(r->under_acted, r->under_frames).c_str(),
                Percent(r->other_acted, r->other_frames).c_str());
    out["validation"][c] = ToJson(*r);
  }

  // 3. The table: held-out images, the shipped method, with and without the
  // default graph, and without it under the paper's uncalibrated max.
  auto test_frames = reasoning::QueryFrames(*visual, reasoning::ToLabelled(test));
  if (!test_frames.ok()) Fail(test_frames.status());
  reasoning::StatementWorld uncalibrated = world;
  uncalibrated.method.word_calibration.enabled = false;
  std::printf("\ntest (%zu held-out images; request_assistance at P >= %.2f):\n",
              test_frames->environment.size(), world.method.expert_threshold);
  std::printf("%-10s %-22s %-22s %-22s %-22s %-22s %-22s\n", "statement", "graph: under",
              "graph: others", "words: under", "words: others", "uncalibrated: under",
              "uncalibrated: others");
  for (const std::string& c : args.statements) {
    auto with = reasoning::RateStatement(c, seeded, seeded, world, *test_frames);
    auto without = reasoning::RateStatement(c, fresh, seeded, world, *test_frames);
    auto plain = reasoning::RateStatement(c, fresh, seeded, uncalibrated, *test_frames);
    for (const auto* r : {&with, &without, &plain}) {
      if (!r->ok()) Fail(r->status());
    }
    std::printf("%-10s %-22s %-22s %-22s %-22s %-22s %-22s\n", c.c_str(),
                Percent(with->under_acted, with->under_frames).c_str(),
                Percent(with->other_acted, with->other_frames).c_str(),
                Percent(without->under_acted, without->under_frames).c_str(),
                Percent(without->other_acted, without->other_frames).c_str(),
                Percent(plain->under_acted, plain->under_frames).c_str(),
                Percent(plain->other_acted, plain->other_frames).c_str());
    out["table"][c] = {{"with_graph", ToJson(*with)},
                       {"without_graph", ToJson(*without)},
                       {"without_graph_uncalibrated", ToJson(*plain)}};
  }
  if (!args.json.empty()) {
    std::ofstream file(args.json);
    file << out.dump(2) << "\n";
    if (!file) Fail(InternalError("cannot write '" + args.json + "'"));
  }
}

CommandRegistration reg(Command("eval-statements").order, [](CLI::App& root) {
  auto args = std::make_shared<Args>();
  if (auto places = FindSharedData("places365")) args->places365 = places->string();
  CLI::App* sub = AddCommand(root, "eval-statements");
  sub->add_option("--dataset", args->dataset,
                  "Image folder with train/ (references, validation) and test/ (the table)")
      ->required();
  AddEvalInputOptions(sub, &args->inputs, "Where embedded splits are cached");
  sub->add_option("--places365", args->places365, "Places365 label folder for the default graph")
      ->capture_default_str();
  sub->add_option("--statements", args->statements, "Concepts of the table's statements")
      ->delimiter(',');
  sub->add_option("--validation", args->validation, "Concepts the calibration is fitted on")
      ->delimiter(',');
  sub->add_flag("--similarities", args->similarities,
                "Print each concept's cosine with every environment and its calibrated weight");
  sub->add_option("--json", args->json, "Write the results as JSON to this file");
  sub->callback([args] { Run(*args); });
});

}  // namespace
}  // namespace kenning::cli
