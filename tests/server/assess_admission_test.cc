// What an assess request costs before it is admitted, through real HTTP: the
// robot and the skill are checked before any image is decoded or embedded,
// and embedding waits in the assessment gate like an assessment.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/base64.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

// The toy world's embedder: an image of one colour is the point (blue, green)
// × 6 / 255 of the plane. It counts its calls and can hold them until
// released, so a test can see what waits for what.
class ToyEmbedder : public VisualEmbedder {
 public:
  std::string name() const override { return "toy-2d"; }
  int dim() const override { return 2; }
  std::string version() const override { return "toy-2d 1"; }
  StatusOr<Vector> Embed(const cv::Mat& bgr) const override {
    {
      std::unique_lock<std::mutex> lock(mu_);
      ++calls_;
      cv_.notify_all();
      cv_.wait(lock, [this] { return !held_; });
    }
    const cv::Scalar mean = cv::mean(bgr);
    Vector v(2);
    v << static_cast<float>(mean[0] * 6 / 255), static_cast<float>(mean[1] * 6 / 255);
    return v;
  }
  void Hold(bool held) {
    std::lock_guard<std::mutex> lock(mu_);
    held_ = held;
    cv_.notify_all();
  }
  void WaitForCalls(int n) const {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return calls_ >= n; });
  }
  int calls() const {
    std::lock_guard<std::mutex> lock(mu_);
    return calls_;
  }

 private:
  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  mutable int calls_ = 0;
  bool held_ = false;
};

// A PNG of one colour (BGR), which ToyEmbedder maps to (b, g) × 6 / 255.
std::string Png(int b, int g) {
  cv::Mat m(24, 32, CV_8UC3, cv::Scalar(b, g, 0));
  std::vector<uchar> out;
  EXPECT_TRUE(cv::imencode(".png", m, out));
  return std::string(out.begin(), out.end());
}

class AssessAdmissionTest : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    embedder_ = &toy_;
    server::ApiLimits limits;
    limits.assess_slots = 1;
    StartServer(limits);
  }
  HttpResult RawImage(const std::string& query, const std::string& png) {
    return client().Request("POST", "/v1/assess?" + query, png,
                            {"Content-Type: image/png", "Authorization: Bearer " + token("robot")});
  }
  ToyEmbedder toy_;
};

TEST_F(AssessAdmissionTest, AnImageIsEmbeddedForItsOwnRobotAndAnExistingSkillOnly) {
  // The office, (0.24, 0.24): a good image for r1 is embedded and assessed.
  HttpResult ok = RawImage("robot=r1", Png(10, 10));
  ASSERT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(toy_.calls(), 1);
  // As another robot, or for a skill nobody created: refused before decoding.
  HttpResult other = RawImage("robot=r2", Png(10, 10));
  EXPECT_EQ(other.status, 403) << other.body;
  EXPECT_EQ(other.json()["field"], "robot");
  EXPECT_EQ(RawImage("robot=r2", "not an image").status, 403);
  EXPECT_EQ(RawImage("robot=r1&skill=nope", Png(10, 10)).status, 404);
  HttpResult json_image = client().Post(
      "/v1/assess", {{"robot", "r2"}, {"image", Base64Encode(Png(10, 10))}}, token("robot"));
  EXPECT_EQ(json_image.status, 403) << json_image.body;
  // A batch whose second frame is another robot's decodes none of its images.
  HttpResult batch = client().Post("/v1/assess/batch",
                                   {{"frames",
                                     {{{"robot", "r1"}, {"image", Base64Encode(Png(10, 10))}},
                                      {{"robot", "r2"}, {"embedding", {0.2, 0.2}}}}}},
                                   token("robot"));
  EXPECT_EQ(batch.status, 403) << batch.body;
  EXPECT_EQ(batch.json()["field"], "frames[1].robot");
  // A form with the image part, for a skill nobody created.
  const std::string form =
      "--kb\r\nContent-Disposition: form-data; name=\"robot\"\r\n\r\nr1\r\n"
      "--kb\r\nContent-Disposition: form-data; name=\"skill\"\r\n\r\nNope\r\n"
      "--kb\r\nContent-Disposition: form-data; name=\"image\"; "
      "filename=\"f.png\"\r\nContent-Type: image/png\r\n\r\n" +
      Png(10, 10) + "\r\n--kb--\r\n";
  HttpResult multipart = client().Request("POST", "/v1/assess", form,
                                          {"Content-Type: multipart/form-data; boundary=kb",
                                           "Authorization: Bearer " + token("robot")});
  EXPECT_EQ(multipart.status, 404) << multipart.body;
  EXPECT_EQ(toy_.calls(), 1);  // only the first image was ever embedded
}

TEST_F(AssessAdmissionTest, EmbeddingAnImageHoldsASlotOfTheAssessmentGate) {
  FifoGate* gate = api_->state().assess_gate.get();
  ASSERT_NE(gate, nullptr);
  ASSERT_EQ(gate->slots(), 1u);
  toy_.Hold(true);
  auto image = std::async(std::launch::async, [&] { return RawImage("robot=r1", Png(10, 10)); });
  toy_.WaitForCalls(1);  // the image is being embedded now
  std::atomic<bool> done{false};
  auto frame = std::async(std::launch::async, [&] {
    HttpResult r = AssessAt(0.2f, 0.2f);
    done = true;
    return r;
  });
  // The embedding frame either queues behind the image's slot or, if the
  // embedder held none, is assessed at once.
  while (gate->waiting() == 0 && !done) std::this_thread::yield();
  EXPECT_FALSE(done) << "an assessment ran while an image was being embedded";
  EXPECT_EQ(gate->waiting(), 1u);
  toy_.Hold(false);
  EXPECT_EQ(image.get().status, 200);
  EXPECT_EQ(frame.get().status, 200);
}

}  // namespace
}  // namespace kenning::testing
