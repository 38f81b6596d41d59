// A robot's loop with kenning: assess each image of a folder in order, stop
// when told to, wait for the human when asked.
//
//   build/kenning-client-example http://127.0.0.1:8080 "$ROBOT_TOKEN" r1 frames/

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "clients/cpp/kenning_client.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s URL ROBOT_TOKEN ROBOT FOLDER\n", argv[0]);
    return 2;
  }
  kenning::client::ClientOptions options;
  options.url = argv[1];
  options.token = argv[2];
  options.robot = argv[3];
  const kenning::client::Client k(options);
  std::vector<std::filesystem::path> images;
  for (const auto& e : std::filesystem::directory_iterator(argv[4])) {
    const std::string ext = e.path().extension().string();
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png") images.push_back(e.path());
  }
  std::sort(images.begin(), images.end());
  try {
    for (const auto& file : images) {
      std::ifstream in(file, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      const nlohmann::json a = k.AssessImage(bytes, "example");
      const std::string action = a["action"];
      std::printf("%s: %s (P(known) %.2f)\n", file.filename().c_str(), action.c_str(),
                  a["known"]["p"].get<double>());
      if (action == "request_assistance") return 0;  // the robot stops and calls for help
      if (action != "ask_human") continue;
      const nlohmann::json p = k.WaitForAnswer(a["prompt"]["id"].get<int64_t>());
      if (p.value("timed_out", false)) {
        const std::string fallback = p["fallback"];
        std::printf("nobody answered in time: the skill says %s\n", fallback.c_str());
        if (fallback != "continue") return 0;
      } else if (p["status"] != "answered") {
        std::printf("no answer within 60 s: stopping\n");
        return 0;
      } else {
        std::printf("  the human says: %s\n",
                    p["answer"]["competent"].get<bool>() ? "competent" : "not competent");
      }
    }
  } catch (const kenning::client::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
