#ifndef KENNING_REASONING_EVALUATION_ROUTES_H_
#define KENNING_REASONING_EVALUATION_ROUTES_H_

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "reasoning/decision.h"
#include "reasoning/evaluation.h"
#include "reasoning/known_calibration.h"
#include "reasoning/visual_space.h"

namespace kenning::reasoning {

//! What a route replay counts. A frame is asked when the action is
//! ask_human; a frame not asked is wrong when its verdict is not the truth,
//! and unsafe when the robot is not competent there and is told `continue`
//! (every unsafe frame is also wrong).
struct RouteCounts {
  int64_t frames = 0, asked = 0, wrong = 0, unsafe = 0;
  int64_t unasked() const { return frames - asked; }
  RouteCounts& operator+=(const RouteCounts& o);
};

//! Adds one frame's outcome: decision `d` where the truth is `competent`.
void CountFrame(const Decision& d, bool competent, RouteCounts* counts);

//! asked / frames, wrong / unasked, unsafe / unasked (0 for no frames).
struct RouteRates {
  double asked = 0, wrong = 0, unsafe = 0;
};
RouteRates RatesOf(const RouteCounts& c);

//! Mean and population standard deviation (0, 0 for none).
struct MeanSd {
  double mean = 0, sd = 0;
};
MeanSd MeanAndSd(const std::vector<double>& values);

//! Route figures over splits: each rate's mean ± sd over the splits' rates.
struct RouteFigures {
  MeanSd asked, wrong, unsafe;
  int64_t frames = 0;  //!< all splits together
};
RouteFigures FiguresOf(const std::vector<RouteCounts>& per_split);

//! Frames in a method's space, computed once: features, CA-expert's
//! relatedness and CA-zero's neighbourhood per row of a labelled set.
struct PreparedFrames {
  std::vector<search::Vector> g;
  std::vector<std::vector<double>> v, n;
  std::vector<std::vector<float>> d2;  //!< nearest reference images (Distributions)
};
PreparedFrames Prepare(const VisualSpace& space, const LabelledSet& frames);

//! CA-zero's P(known) as a known/novel detector: the memory holds every row
//! of `memory` whose class is in `known` (labelled competent); a query is
//! known when its class is. `q` are `queries` prepared in `space`.
struct ZeroScores {
  double auroc = 0, fpr95 = 0, ece = 0;
};
StatusOr<ZeroScores> KnownVsNovel(const VisualSpace& space, double kernel_width,
                                  const LabelledSet& memory, const LabelledSet& queries,
                                  const PreparedFrames& q, const MethodConfig& method,
                                  const std::vector<std::string>& known);

//! The calibration's examples of the same known/novel setting: for every
//! query, the competent side's terms (the memory holds that label only),
//! true when the query's class is known.
StatusOr<std::vector<KnownExample>> KnownVsNovelExamples(
    const VisualSpace& space, double kernel_width, const LabelledSet& memory,
    const LabelledSet& queries, const PreparedFrames& q, const MethodConfig& method,
    const std::vector<std::string>& known);

//! One route: legs of row indices into the prepared frames; even legs are
//! where the robot is competent (A), odd ones where it is not (B).
using RouteLegs = std::vector<std::vector<size_t>>;

//! Drives one route with an empty memory: every frame is assessed by CA-zero
//! (no statements) and decided; a simulated human answers every ask with the
//! truth at once, and the frame joins the memory. Counts per leg.
std::vector<RouteCounts> Drive(const VisualSpace& space, double kernel_width,
                               const PreparedFrames& q, const MethodConfig& method,
                               const RouteLegs& legs);

//! `routes` routes A B A B through two different classes of `frames` (A and
//! B drawn from `classes`, indices into frames.classes, when not empty: else
//! from all), `per_leg` new frames of the class in each leg. InvalidArgument
//! when fewer than two classes have 2 × per_leg frames.
StatusOr<std::vector<RouteLegs>> DrawRoutes(const LabelledSet& frames,
                                            const std::vector<int>& classes, int routes,
                                            int per_leg, std::mt19937_64* rng);

//! The set's images grouped by class (only the classes in `only` when not
//! empty), as reference environments.
std::vector<EnvironmentImages> ByClass(const LabelledSet& set,
                                       const std::vector<std::string>& only = {});

}  // namespace kenning::reasoning

#endif  // KENNING_REASONING_EVALUATION_ROUTES_H_
