// What an assess request costs before it is admitted, through real HTTP: the
// robot and the skill are checked before any image is decoded or embedded,
// and embedding waits in the assessment gate like an assessment.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/base64.h"
#include "tests/ontology/raw_db.h"
#include "tests/server/server_fixture.h"

namespace kenning::testing {
namespace {

using nlohmann::json;

// The toy world's embedder: an image of one colour is the point (blue, green)
// × 6 / 255 of the plane. It counts its calls and can hold them until
// released, so a test can see what waits for what.
class ToyEmbedder : public vision::VisualEmbedder {
 public:
  std::string name() const override { return "toy-2d"; }
  int dim() const override { return 2; }
  std::string version() const override { return "toy-2d 1"; }
  StatusOr<search::Vector> Embed(const cv::Mat& bgr) const override {
    {
      std::unique_lock<std::mutex> lock(mu_);
      ++calls_;
      cv_.notify_all();
      cv_.wait(lock, [this] { return !held_; });
    }
    const cv::Scalar mean = cv::mean(bgr);
    search::Vector v(2);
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
  //! Whether `n` calls have begun within `seconds`.
  bool CallsWithin(int n, int seconds) const {
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, std::chrono::seconds(seconds), [&] { return calls_ >= n; });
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

// The size of a JPEG the server sent (0 × 0 when it does not decode).
cv::Size JpegSize(const std::string& bytes) {
  cv::Mat m = cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
  return m.empty() ? cv::Size() : m.size();
}

// A 640 × 480 image of the office raises a prompt; the prompt keeps its
// thumbnail, and the robots view shows it as the robot's latest frame: both
// JPEGs with the longer side scaled to 320 (320 × 240). A later frame sent as
// an embedding leaves the latest image as it was.
TEST_F(AssessAdmissionTest, APromptAndTheRobotsViewShowTheFramesThumbnail) {
  cv::Mat office(480, 640, CV_8UC3, cv::Scalar(10, 10, 0));
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", office, png));
  HttpResult r = RawImage("robot=r1", std::string(png.begin(), png.end()));
  ASSERT_EQ(r.status, 200) << r.body;
  ASSERT_EQ(r.json()["action"], "ask_human") << r.body;
  ASSERT_EQ(r.json()["prompt"]["created"], true) << r.body;
  const int64_t id = r.json()["prompt"]["id"];
  HttpResult kept = client().Get("/v1/prompts/" + std::to_string(id) + "/frame", token("expert"));
  ASSERT_EQ(kept.status, 200) << kept.body;
  EXPECT_EQ(kept.header("content-type"), "image/jpeg");
  EXPECT_EQ(JpegSize(kept.body), cv::Size(320, 240));
  ASSERT_EQ(AssessAt(0.2f, 0.2f).status, 200);
  HttpResult latest = client().Get("/v1/robots/r1/frame", token("expert"));
  ASSERT_EQ(latest.status, 200) << latest.body;
  EXPECT_EQ(JpegSize(latest.body), cv::Size(320, 240));
}

// A frame that asks waits for its prompt's store write without its slot: the
// gate admits work for the cores, not waits for the disk. Another connection
// holds the database's write lock, so the office frame (nobody knows the
// office: ask_human, a new prompt) waits in the store; meanwhile a forest
// frame, stopped by the statement about nature with no prompt to write, is
// assessed and answered through the one slot.
TEST_F(AssessAdmissionTest, AFrameWaitingForTheStoreLeavesItsSlotToTheNext) {
  ASSERT_EQ(client()
                .Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"))
                .status,
            201);
  ontology::RawDb lock(store_->path());
  lock.Exec("BEGIN IMMEDIATE");
  auto office = std::async(std::launch::async, [&] { return AssessAt(0.2f, 0.2f); });
  while (Received("POST", "/v1/assess") < 1) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // assessed; now writing
  auto forest = std::async(std::launch::async, [&] { return AssessAt(6.0f, 0.1f); });
  const bool answered = forest.wait_for(std::chrono::seconds(3)) == std::future_status::ready;
  const bool office_waited =
      office.wait_for(std::chrono::seconds(0)) == std::future_status::timeout;
  lock.Exec("COMMIT");
  EXPECT_TRUE(answered) << "the forest frame waited for the office frame's store write";
  EXPECT_TRUE(office_waited) << "the office frame's write passed the lock";
  HttpResult f = forest.get();
  ASSERT_EQ(f.status, 200) << f.body;
  EXPECT_EQ(f.json()["action"], "request_assistance");
  HttpResult o = office.get();
  ASSERT_EQ(o.status, 200) << o.body;
  EXPECT_EQ(o.json()["action"], "ask_human");
  EXPECT_EQ(o.json()["prompt"]["created"], true) << o.body;
}

// With two cores and two slots, a batch's images are embedded two at a time:
// both calls begin while neither may finish. Each answer is still its own
// frame's: a statement about nature stops the forest images, (255, 0) × 6/255
// = (6, 0), and asks about the office ones, (0, 0), which nobody knows yet.
TEST_F(AssessAdmissionTest, ABatchsImagesAreEmbeddedSideBySideAndAnsweredInOrder) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs two cores";
  server::ApiLimits limits;
  limits.assess_slots = 2;
  StartServer(limits);
  ASSERT_EQ(client()
                .Post("/v1/statements", {{"text", "not competent in nature"}}, token("expert"))
                .status,
            201);
  const std::string office = Base64Encode(Png(0, 0)), forest = Base64Encode(Png(255, 0));
  json frames = json::array();
  for (const std::string& image : {office, forest, forest, office}) {
    frames.push_back({{"robot", "r1"}, {"image", image}});
  }
  toy_.Hold(true);
  auto batch = std::async(std::launch::async, [&] {
    return client().Post("/v1/assess/batch", {{"frames", frames}}, token("robot"));
  });
  const bool side_by_side = toy_.CallsWithin(2, 20);
  toy_.Hold(false);
  EXPECT_TRUE(side_by_side) << "the second image waited for the first";
  HttpResult r = batch.get();
  ASSERT_EQ(r.status, 200) << r.body;
  const json answers = r.json()["assessments"];
  ASSERT_EQ(answers.size(), 4u);
  const char* expected[] = {"ask_human", "request_assistance", "request_assistance", "ask_human"};
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(answers[i]["action"], expected[i]) << i;
  EXPECT_EQ(toy_.calls(), 4);
}

// A batch with two unreadable images names the first of them, and records
// none of its frames: the robot may fix it and send it again whole.
TEST_F(AssessAdmissionTest, ABatchWithABadImageNamesTheFirstAndAssessesNone) {
  const std::string good = Base64Encode(Png(10, 10));
  const std::string bad = Base64Encode("not a picture");
  json frames = json::array();
  for (const std::string& image : {good, good, bad, good, bad}) {
    frames.push_back({{"robot", "r1"}, {"image", image}});
  }
  HttpResult r = client().Post("/v1/assess/batch", {{"frames", frames}}, token("robot"));
  ASSERT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(r.json()["field"], "frames[2].image");
  const std::string detail = r.json()["detail"];
  EXPECT_EQ(detail.rfind("frame 2: ", 0), 0u) << detail;
  EXPECT_NE(detail.find("no frame of this batch was assessed"), std::string::npos) << detail;
  // Assessed, the first frame would have raised a prompt (nobody knows it).
  EXPECT_TRUE(client().Get("/v1/prompts", token("expert")).json()["prompts"].empty());
  // Fixed, the same batch is answered whole.
  frames[2]["image"] = good;
  frames[4]["image"] = good;
  r = client().Post("/v1/assess/batch", {{"frames", frames}}, token("robot"));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["assessments"].size(), 5u);
}

}  // namespace
}  // namespace kenning::testing
