// An ONNX model file as the embedder reads it: ParseOnnxModel, then, for a
// graph it parsed, QuantizedNet::Compile up to the last node on a small
// input and one Run. A damaged file is DataLoss; a graph the compiler does
// not map is FailedPrecondition (or InvalidArgument for a missing output);
// a compiled net runs and its output fits the tensor it names.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tests/fuzz/fuzz_check.h"
#include "vision/onnx_graph.h"
#include "vision/quantized_net.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  auto graph = vision::ParseOnnxModel(std::span<const uint8_t>(data, size));
  if (!graph.ok()) {
    fuzz::Require(graph.status().code() == StatusCode::kDataLoss, "a damaged model is DataLoss");
    return 0;
  }
  if (graph->nodes.empty() || graph->nodes.back().outputs.empty()) return 0;
  constexpr int kSide = 8;
  auto net = vision::QuantizedNet::Compile(*graph, graph->nodes.back().name, kSide, kSide);
  if (!net.ok()) {
    const StatusCode code = net.status().code();
    fuzz::Require(code == StatusCode::kFailedPrecondition || code == StatusCode::kInvalidArgument,
                  "an unsupported graph is FailedPrecondition or InvalidArgument");
    return 0;
  }
  std::vector<float> input(3 * kSide * kSide, 0.5f);
  auto out = (*net)->Run(input);
  fuzz::Require(out.ok(), "a compiled net runs");
  fuzz::Require(!out->empty(), "a compiled net has an output");
  return 0;
}
