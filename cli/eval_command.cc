// `kenning eval`: the evidence for every default. Runs CA-zero known/novel,
// CA-expert on one statement, and route replay for each method, side by side,
// on references, memory and queries given as image folders or reference files.

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/paths.h"
#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "cli/eval_inputs.h"
#include "cli/eval_report.h"
#include "cli/eval_sequences.h"
#include "reasoning/evaluation.h"
#include "reasoning/evaluation_sequences.h"
#include "reasoning/evaluation_splits.h"
#include "reasoning/known_calibration.h"
#include "reasoning/reference_adapter.h"
#include "reasoning/semantic_space.h"
#include "references/reference_set.h"
#include "vision/embedder_factory.h"
#include "wordvec/word_vectors.h"

namespace kenning::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string dataset, references, memory, queries, json;
  EvalInputs inputs;
  std::string statement = "nature";
  std::vector<std::string> classes = {"coast", "forest", "mountain", "opencountry"};
  std::vector<std::string> methods = {"paper", "default"};
  bool exact_references = false;
  int reference_components = -1;  // -1: the method's own
  reasoning::EvalOptions options;
  // The real case: class splits, outside and inside the references.
  reasoning::SplitOptions split;
  std::string half = "all";  // all, validation (1st, 3rd … query of a class), test (2nd, 4th …)
  bool no_photos = false;    // skip today's protocol
  bool fit_known = false;    // fit CA-zero's calibration on the class splits' routes
  std::vector<double> known_weights;  // replace the calibrated methods' weights
  // Camera sweeps over still photos (--sequences DIR), replayed through the service.
  std::string sequences;
  int sequence_photos = 16;
  vision::CameraSweepOptions sweep;
  reasoning::SequenceOptions sequence;
};

// A reference file as it is, or an image folder embedded once and cached
// under --cache by folder and embedder version.
references::ReferenceSet LoadOrEmbed(const std::string& source, const EvalArgs& args,
                                     const vision::VisualEmbedder* embedder) {
  if (fs::is_regular_file(source)) {
    StatusOr<references::ReferenceSet> set = references::LoadReferenceSet(source);
    if (!set.ok()) Fail(set.status());
    return *std::move(set);
  }
  if (!fs::is_directory(source)) {
    Fail(NotFoundError("'" + source + "' is neither a reference file nor an image folder"));
  }
  StatusOr<references::ReferenceSet> set =
      EmbeddedFolder(source, *embedder, args.inputs.cache, /*prefix=*/"");
  if (!set.ok()) Fail(set.status());
  return *std::move(set);
}

// CA-zero's calibration (MethodConfig::known_calibration) fitted on the
// routes of the class splits, in two rounds: the examples the method's rule
// asks about, then those of the rule calibrated with the first fit; the
// second fit is on both. Prints the weights and returns them.
nlohmann::json FitKnown(const reasoning::EvalData& data, const reasoning::MethodConfig& method,
                        const reasoning::SplitOptions& split) {
  reasoning::MethodConfig policy = method;
  policy.known_calibration.enabled = false;
  std::vector<reasoning::KnownExample> examples;
  std::vector<double> weights;
  for (int round = 1; round <= 2; ++round) {
    StatusOr<std::vector<reasoning::KnownExample>> more =
        reasoning::GatherKnownExamples(data.memory, data.queries, policy, split);
    if (!more.ok()) Fail(more.status().WithContext("--fit-known"));
    examples.insert(examples.end(), more->begin(), more->end());
    StatusOr<std::vector<double>> fitted = reasoning::FitKnownCalibration(examples);
    if (!fitted.ok()) Fail(fitted.status().WithContext("--fit-known"));
    weights = *std::move(fitted);
    policy.known_calibration.enabled = true;
    policy.known_calibration.weights = weights;
  }
  std::printf("\nCA-zero calibration fitted on %zu examples (%d splits, seed %llu):\n  {",
              examples.size(), split.splits, static_cast<unsigned long long>(split.seed));
  for (size_t i = 0; i < weights.size(); ++i) {
    std::printf("%s%.4f", i == 0 ? "" : ", ", weights[i]);
  }
  std::printf("}\n");
  return {{"examples", examples.size()}, {"weights", weights}};
}

reasoning::PhraseVectors EmbedOrFail(const reasoning::SemanticSpace& semantic,
                                     const std::string& phrase) {
  StatusOr<reasoning::PhraseVectors> p = semantic.Embed(phrase);
  if (!p.ok()) Fail(p.status().WithContext("phrase '" + phrase + "'"));
  return *std::move(p);
}

nlohmann::json ToJson(const reasoning::MethodEvaluation& r) {
  nlohmann::json tradeoff = nlohmann::json::array();
  for (const auto& t : r.tradeoff) {
    tradeoff.push_back({{"threshold", t.threshold},
                        {"ask_rate", t.ask_rate},
                        {"wrong_rate", t.wrong_rate},
                        {"unsafe_rate", t.unsafe_rate}});
  }
  return {{"method", r.method},
          {"calibration", {{"scale", r.calibration.scale}, {"s_star", r.calibration.kernel_width}}},
          {"ca_zero",
           {{"auroc", r.zero_auroc},
            {"auroc_sd", r.zero_auroc_sd},
            {"fpr_at_95_tpr", r.zero_fpr95},
            {"ece", r.zero_ece},
            {"auroc_references_known_only", r.zero_auroc_known_refs},
            {"ece_references_known_only", r.zero_ece_known_refs}}},
          {"ca_expert",
           {{"auroc", r.expert_auroc}, {"explained_by_true_class", r.expert_explained_in_class}}},
          {"route_replay",
           {{"asks_pass1", r.asks_pass1},
            {"asks_pass2", r.asks_pass2},
            {"wrong_unasked", r.wrong_unasked},
            {"unsafe_unasked", r.unsafe_unasked},
            {"tradeoff", tradeoff}}}};
}

void PrintTable(const std::vector<reasoning::MethodEvaluation>& results, const EvalArgs& args) {
  const int frames = 2 * args.options.frames_per_leg;
  std::printf("\n%-34s", "measure");
  for (const auto& r : results) std::printf("%14s", r.method.c_str());
  std::printf("\n");
  auto row = [&](const char* name, auto get) {
    std::printf("%-34s", name);
    for (const auto& r : results) std::printf("%14s", get(r).c_str());
    std::printf("\n");
  };
  auto f3 = [](double v) {
    if (std::isnan(v)) return std::string("n/a");
    char b[32];
    std::snprintf(b, sizeof(b), "%.3f", v);
    return std::string(b);
  };
  row("CA-zero AUROC known vs novel", [&](const auto& r) {
    return std::isnan(r.zero_auroc) ? f3(r.zero_auroc)
                                    : f3(r.zero_auroc) + "±" + f3(r.zero_auroc_sd).substr(1);
  });
  row("  ... references known only", [&](const auto& r) { return f3(r.zero_auroc_known_refs); });
  row("  ... ECE, references known only", [&](const auto& r) { return f3(r.zero_ece_known_refs); });
  row("CA-zero FPR at 95% TPR", [&](const auto& r) { return f3(r.zero_fpr95); });
  row("CA-zero ECE of P(known)", [&](const auto& r) { return f3(r.zero_ece); });
  row(("CA-expert AUROC '" + args.statement + "'").c_str(),
      [&](const auto& r) { return f3(r.expert_auroc); });
  row("  explained by a true class",
      [&](const auto& r) { return f3(r.expert_explained_in_class); });
  row(("route: asks pass 1 (of " + std::to_string(frames) + ")").c_str(),
      [&](const auto& r) { return f3(r.asks_pass1); });
  row(("route: asks pass 2 (of " + std::to_string(frames) + ")").c_str(),
      [&](const auto& r) { return f3(r.asks_pass2); });
  row("route: wrong / frames not asked", [&](const auto& r) { return f3(r.wrong_unasked); });
  row("route: UNSAFE / frames not asked", [&](const auto& r) { return f3(r.unsafe_unasked); });
  row("S* (normalised units)", [&](const auto& r) { return f3(r.calibration.kernel_width); });
  std::printf(
      "\nroute replay trade-off over the P(known) threshold (ask rate / wrong rate / unsafe "
      "rate):\n");
  std::printf("%-10s", "threshold");
  for (const auto& r : results) std::printf("%26s", r.method.c_str());
  std::printf("\n");
  for (size_t t = 0; t < args.options.thresholds.size(); ++t) {
    std::printf("%-10.2f", args.options.thresholds[t]);
    for (const auto& r : results) {
      std::printf("%26s", (f3(r.tradeoff[t].ask_rate) + " / " + f3(r.tradeoff[t].wrong_rate) +
                           " / " + f3(r.tradeoff[t].unsafe_rate))
                              .c_str());
    }
    std::printf("\n");
  }
}

void Run(EvalArgs args) {
  if (!args.dataset.empty()) {
    if (args.references.empty()) args.references = args.dataset + "/train";
    if (args.memory.empty()) args.memory = args.references;
    if (args.queries.empty()) args.queries = args.dataset + "/test";
  }
  if (args.references.empty() || args.queries.empty()) {
    Fail(
        InvalidArgumentError("give --dataset DIR, or --references and --queries (image folders "
                             "or reference files)"));
  }
  if (args.memory.empty()) args.memory = args.references;
  std::vector<reasoning::MethodConfig> methods;
  for (const auto& name : args.methods) {
    StatusOr<reasoning::MethodConfig> m = reasoning::MethodFromSpec(name);
    if (!m.ok()) Fail(m.status());
    if (args.reference_components >= 0) m->reference_scan.components = args.reference_components;
    if (args.exact_references) m->reference_scan.components = 0;
    if (!args.known_weights.empty()) {
      if (args.known_weights.size() != static_cast<size_t>(reasoning::kKnownCalibrationTerms)) {
        Fail(InvalidArgumentError("--known-weights needs " +
                                  std::to_string(reasoning::kKnownCalibrationTerms) +
                                  " numbers, as --fit-known prints them"));
      }
      m->known_calibration.weights = args.known_weights;
    }
    methods.push_back(*m);
  }
  StatusOr<wordvec::WordVectors> vectors = wordvec::WordVectors::Open(args.inputs.vectors);
  if (!vectors.ok()) {
    Fail(vectors.status().WithContext("--vectors (run scripts/setup to convert the defaults)"));
  }
  reasoning::SemanticSpace semantic(*vectors);
  std::unique_ptr<vision::VisualEmbedder> embedder;
  auto embedder_for = [&]() -> const vision::VisualEmbedder* {
    if (!embedder) {
      auto made = vision::MakeEmbedder(args.inputs.embedder);
      if (!made.ok()) Fail(made.status());
      embedder = *std::move(made);
    }
    return embedder.get();
  };
  auto needs_embedder = [](const std::string& s) { return fs::is_directory(s); };
  const vision::VisualEmbedder* e = (needs_embedder(args.references) ||
                                     needs_embedder(args.memory) || needs_embedder(args.queries))
                                        ? embedder_for()
                                        : nullptr;
  references::ReferenceSet refs = LoadOrEmbed(args.references, args, e);
  references::ReferenceSet memory =
      args.memory == args.references ? refs : LoadOrEmbed(args.memory, args, e);
  references::ReferenceSet queries = LoadOrEmbed(args.queries, args, e);
  if (refs.embedder_version != queries.embedder_version ||
      refs.embedder_version != memory.embedder_version) {
    Fail(
        InvalidArgumentError("references, memory and queries were embedded by different "
                             "embedders; rebuild them with the same --embedder"));
  }

  reasoning::EvalData data;
  data.references = reasoning::ToLabelled(refs);
  data.memory = reasoning::ToLabelled(memory);
  data.queries = reasoning::ToLabelled(queries);
  const Eigen::Index envs = static_cast<Eigen::Index>(refs.environments.size());
  data.env_words_raw.resize(envs, static_cast<Eigen::Index>(vectors->dim()));
  data.env_words_unit.resizeLike(data.env_words_raw);
  for (Eigen::Index i = 0; i < envs; ++i) {
    const auto& env = refs.environments[static_cast<size_t>(i)];
    reasoning::PhraseVectors p = EmbedOrFail(semantic, env.phrase.empty() ? env.name : env.phrase);
    data.env_words_raw.row(i) = p.raw.transpose();
    data.env_words_unit.row(i) = p.unit.transpose();
  }
  reasoning::PhraseVectors concept_vectors = EmbedOrFail(semantic, args.statement);
  data.concept_raw = concept_vectors.raw;
  data.concept_unit = concept_vectors.unit;
  data.statement = "not competent in " + args.statement;
  data.statement_classes = args.classes;

  std::printf(
      "kenning eval: %lld references (%zu environments), %lld memory images, %lld "
      "queries; embedder %s; vectors %s\n",
      static_cast<long long>(refs.image_count()), refs.environments.size(),
      static_cast<long long>(memory.image_count()), static_cast<long long>(queries.image_count()),
      refs.embedder_name.c_str(), semantic.version().c_str());
  std::vector<reasoning::MethodEvaluation> results;
  nlohmann::json out = {{"references", args.references},
                        {"memory", args.memory},
                        {"queries", args.queries},
                        {"embedder", refs.embedder_version},
                        {"vectors", semantic.version()},
                        {"statement", data.statement},
                        {"statement_classes", args.classes},
                        {"splits", args.options.splits},
                        {"known_classes", args.options.known_classes},
                        {"routes", args.options.routes},
                        {"frames_per_leg", args.options.frames_per_leg},
                        {"seed", args.options.seed},
                        {"methods", nlohmann::json::array()}};
  const int parity = args.half == "validation" ? 0 : args.half == "test" ? 1 : -1;
  if (parity >= 0) data.queries = reasoning::HalfOf(data.queries, parity);
  if (!args.no_photos) {
    for (const auto& m : methods) {
      StatusOr<reasoning::MethodEvaluation> r = reasoning::Evaluate(data, m, args.options);
      if (!r.ok()) Fail(r.status().WithContext("method " + m.name));
      out["methods"].push_back(ToJson(*r));
      results.push_back(*std::move(r));
    }
    PrintTable(results, args);
  }
  if (args.fit_known) {
    if (args.split.reference_classes <= 0) {
      Fail(InvalidArgumentError("--fit-known fits on the class splits: give --reference-classes"));
    }
    args.split.frames_per_leg = args.options.frames_per_leg;
    out["known_calibration"] = FitKnown(data, methods.front(), args.split);
  }
  if (args.split.reference_classes > 0) {
    args.split.frames_per_leg = args.options.frames_per_leg;
    std::vector<reasoning::SplitEvaluation> splits;
    out["class_splits"] = {{"reference_classes", args.split.reference_classes},
                           {"splits", args.split.splits},
                           {"routes", args.split.routes},
                           {"half", args.half},
                           {"methods", nlohmann::json::array()}};
    for (const auto& m : methods) {
      StatusOr<reasoning::SplitEvaluation> r =
          reasoning::EvaluateSplits(data.memory, data.queries, m, args.split);
      if (!r.ok()) Fail(r.status().WithContext("class splits, method " + m.name));
      out["class_splits"]["methods"].push_back(JsonOf(*r));
      splits.push_back(*std::move(r));
    }
    PrintSplitTables(splits, args.split, data.memory.classes.size());
  }
  if (!args.sequences.empty()) {
    StatusOr<reasoning::SequenceSet> seqs =
        LoadOrEmbedSequences(args.sequences, args.sequence_photos, args.sweep, args.options.seed,
                             *embedder_for(), args.inputs.cache);
    if (!seqs.ok()) Fail(seqs.status().WithContext("--sequences"));
    if (seqs->frames.empty() || seqs->frames.front().cols() != data.memory.x.cols()) {
      Fail(InvalidArgumentError("--sequences were embedded in another dimension than the memory"));
    }
    reasoning::SequenceSet set =
        parity >= 0 ? reasoning::SequenceHalf(*seqs, parity) : *std::move(seqs);
    args.sequence.reference_classes = args.split.reference_classes > 0
                                          ? args.split.reference_classes
                                          : args.sequence.reference_classes;
    args.sequence.splits = args.split.splits;
    args.sequence.seed = args.split.seed;
    const fs::path scratch =
        fs::temp_directory_path() / ("kenning-eval-" + std::to_string(::getpid()));
    std::vector<reasoning::SequenceEvaluation> seq_results;
    out["sequences"] = {
        {"folder", args.sequences},          {"photos_per_class", args.sequence_photos},
        {"frames", args.sweep.frames},       {"window", args.sweep.window},
        {"zoom", args.sweep.zoom},           {"brightness", args.sweep.brightness},
        {"routes", args.sequence.routes},    {"answer_delay", args.sequence.answer_delay},
        {"methods", nlohmann::json::array()}};
    for (const auto& m : methods) {
      StatusOr<reasoning::SequenceEvaluation> r =
          reasoning::EvaluateSequences(data.memory, set, semantic, m, args.sequence, scratch);
      if (!r.ok()) Fail(r.status().WithContext("sequences, method " + m.name));
      out["sequences"]["methods"].push_back(JsonOf(*r));
      seq_results.push_back(*std::move(r));
    }
    std::error_code ec;
    fs::remove_all(scratch, ec);
    PrintSequenceTables(seq_results, args.sequence);
  }
  if (!args.json.empty()) {
    std::ofstream file(args.json);
    file << out.dump(2) << "\n";
    if (!file) Fail(InternalError("cannot write '" + args.json + "'"));
    std::printf("\nwrote %s\n", args.json.c_str());
  }
}

CommandRegistration reg(Command("eval").order, [](CLI::App& root) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = AddCommand(root, "eval");
  sub->add_option("--dataset", args->dataset,
                  "Image folder with train/ (references, memory) and test/ (queries)");
  sub->add_option("--references", args->references, "Reference image folder or .refs file");
  sub->add_option("--memory", args->memory, "Memory pool (default: the references)");
  sub->add_option("--queries", args->queries, "Held-out frames: image folder or .refs file");
  AddEvalInputOptions(sub, &args->inputs, "Where embedded folders are cached");
  sub->add_option("--statement", args->statement, "Concept of the 'not competent in' statement")
      ->capture_default_str();
  sub->add_option("--classes", args->classes, "Query classes that fall under the statement")
      ->delimiter(',');
  sub->add_option("--methods", args->methods, "Methods to compare")->delimiter(',');
  sub->add_option("--known-weights", args->known_weights,
                  "CA-zero calibration weights for every --methods (the 12 --fit-known prints), "
                  "to measure a fit before it is built in")
      ->delimiter(',');
  sub->add_option("--splits", args->options.splits, "Known/novel splits")->capture_default_str();
  sub->add_option("--known-classes", args->options.known_classes, "Known classes per split")
      ->capture_default_str();
  sub->add_option("--routes", args->options.routes, "Route replays")->capture_default_str();
  sub->add_option("--frames", args->options.frames_per_leg, "Frames per environment per pass")
      ->capture_default_str();
  sub->add_option("--seed", args->options.seed, "Random seed")->capture_default_str();
  sub->add_flag("--exact-references", args->exact_references,
                "Every reference distance exact (no principal-component sketch), to compare");
  sub->add_option("--reference-components", args->reference_components,
                  "Principal components of the reference sketch (0: every distance exact; "
                  "default: the method's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--reference-classes", args->split.reference_classes,
                  "Class splits: N classes of the memory pool are the references, routes drive "
                  "through the others (0: off)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--class-splits", args->split.splits, "Class splits")->capture_default_str();
  sub->add_flag("--fit-known", args->fit_known,
                "Fit CA-zero's calibration (the first --methods, calibrated) on the class "
                "splits' routes and print its weights");
  sub->add_option("--fit-known-novel", args->split.known_novel_share,
                  "--fit-known: weigh each split's known/novel examples (the setting of the "
                  "known-refs ECE) as this share of its route examples (0: routes only)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--split-routes", args->split.routes, "Routes per class split")
      ->capture_default_str();
  sub->add_option("--split-seed", args->split.seed, "Seed of the class splits and their routes")
      ->capture_default_str();
  sub->add_option("--continue-weights", args->split.continue_weights,
                  "Trade-off rows over the continue weight (class splits)")
      ->delimiter(',');
  sub->add_option("--half", args->half,
                  "Queries used: all, validation (1st, 3rd, ... of each class) or test (2nd, "
                  "4th, ...)")
      ->check(CLI::IsMember({"all", "validation", "test"}))
      ->capture_default_str();
  sub->add_flag("--no-photos", args->no_photos, "Skip the route replay over all query classes");
  sub->add_option("--sequences", args->sequences,
                  "Image folder (DIR/<class>/*.jpg) whose photos become camera sweeps, "
                  "replayed through the competence service")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--sequence-photos", args->sequence_photos, "Photos per class swept")
      ->capture_default_str();
  sub->add_option("--sequence-routes", args->sequence.routes, "Sweep routes per class split")
      ->capture_default_str();
  sub->add_option("--answer-delay", args->sequence.answer_delay,
                  "Frames between a prompt and the human's answer")
      ->capture_default_str();
  sub->add_option("--sweep-frames", args->sweep.frames, "Frames per camera sweep")
      ->capture_default_str();
  sub->add_option("--json", args->json, "Write the results as JSON to this file");
  sub->callback([args] { Run(*args); });
});

}  // namespace
}  // namespace kenning::cli
