// eval_pose: the pose classifier on real turntable images (issue #7). Trains on the views whose
// angle is a multiple of --train-step-deg and tests on all the others, from a folder of
// obj<O>__<deg>.png files (COIL-20, COIL-100). Prints, and writes with --json, the class
// accuracy, the pose error percentiles (circular, degrees, correct class only, over the objects
// that are not rotationally symmetric), per-object rows and the time per classification.
//
//   eval_pose --data ../shared/data/coil20 [--objects 1-20] [--method wavelet|eigenspace|both]
//             [--train-step-deg 10] [--perturb] [--without shading align] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/classify.hpp"
#include "activesense/classify/parametric_eigenspace.hpp"
#include "program.hpp"

namespace as = activesense;
namespace fs = std::filesystem;

namespace {

struct View {
  int object;
  int degrees;
  cv::Mat image;
};

std::set<int> parse_objects(const std::string& text) {
  std::set<int> objects;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto dash = item.find('-');
    const int a = std::stoi(item.substr(0, dash));
    const int b = dash == std::string::npos ? a : std::stoi(item.substr(dash + 1));
    for (int o = a; o <= b; ++o) objects.insert(o);
  }
  return objects;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double rank = p / 100.0 * double(v.size() - 1);
  const auto lo = std::size_t(std::floor(rank)), hi = std::size_t(std::ceil(rank));
  return v[lo] + (rank - double(lo)) * (v[hi] - v[lo]);
}

// Rotationally symmetric: the training views 90 and 180 degrees apart correlate (ZNCC) at 0.9 or
// more in the median: rotating the object hardly changes its image.
bool looks_symmetric(const std::vector<const View*>& train) {
  std::vector<double> correlations;
  for (const View* a : train) {
    for (const View* b : train) {
      const int d = (b->degrees - a->degrees + 360) % 360;
      if (d != 90 && d != 180) continue;
      cv::Mat r;
      cv::matchTemplate(a->image, b->image, r, cv::TM_CCOEFF_NORMED);
      correlations.push_back(r.at<float>(0, 0));
    }
  }
  return !correlations.empty() && percentile(correlations, 50) >= 0.9;
}

struct Scores {
  std::string method;
  std::size_t n_train = 0, n_test = 0, correct = 0;
  std::vector<double> pose_errors;  // non-symmetric objects, correct class
  double ms_per_classification = 0.0;
  struct Object {
    int object;
    bool symmetric;
    std::size_t tests = 0, correct = 0;
    std::vector<double> errors;
  };
  std::vector<Object> objects;
};

// A test view as a robot's camera would give it (issue #19, item 7; classify::ViewPerturbation's
// defaults: shifted by up to 3 px and scaled by up to 5 % about its centre, its gain changed by up
// to 15 %, pixel noise of sd 3); the same for a view in every run (seeded by its object and angle).
cv::Mat perturbed(const View& v) {
  return as::classify::perturbed_view(v.image, {}, std::uint64_t(v.object) * 1000 + std::uint64_t(v.degrees) + 1);
}

Scores evaluate(as::classify::PoseClassifier& classifier, const std::string& method,
                const std::vector<View>& views, int step, const std::map<int, bool>& symmetric, bool perturb) {
  Scores s;
  s.method = method;
  std::vector<as::classify::TrainingView> training;
  for (const auto& v : views) {
    if (v.degrees % step == 0) training.push_back({v.image, v.object, as::core::deg_to_rad(double(v.degrees)), {}});
  }
  classifier.train(training);
  s.n_train = training.size();
  std::map<int, Scores::Object> per_object;
  double total_ms = 0.0;
  for (const auto& v : views) {
    if (v.degrees % step == 0) continue;
    const cv::Mat image = perturb ? perturbed(v) : v.image;
    const auto start = std::chrono::steady_clock::now();
    const auto result = classifier.classify(image);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    auto& o = per_object[v.object];
    o.object = v.object;
    o.symmetric = symmetric.at(v.object);
    ++o.tests;
    ++s.n_test;
    if (!result.ok() || result.best().object_class != v.object) continue;
    ++o.correct;
    ++s.correct;
    const double error = std::abs(as::core::rad_to_deg(
        as::core::circular_difference(result.best().pose_rad, as::core::deg_to_rad(double(v.degrees)))));
    o.errors.push_back(error);
    if (!o.symmetric) s.pose_errors.push_back(error);
  }
  s.ms_per_classification = total_ms / double(std::max<std::size_t>(1, s.n_test));
  for (auto& [k, o] : per_object) s.objects.push_back(o);
  return s;
}

void print(const Scores& s) {
  std::printf("\n%s: %zu training views, %zu test views, %.3f ms per classification\n", s.method.c_str(), s.n_train,
              s.n_test, s.ms_per_classification);
  std::printf("class accuracy %.4f; pose error of the correct class (not symmetric): p50 %.2f, p75 %.2f, p90 %.2f deg\n",
              double(s.correct) / double(s.n_test), percentile(s.pose_errors, 50), percentile(s.pose_errors, 75),
              percentile(s.pose_errors, 90));
  std::printf("%7s %10s %9s %8s %8s %8s\n", "object", "symmetric", "accuracy", "p50_deg", "p75_deg", "p90_deg");
  for (const auto& o : s.objects) {
    std::printf("%7d %10s %9.3f %8.2f %8.2f %8.2f\n", o.object, o.symmetric ? "yes" : "no",
                double(o.correct) / double(o.tests), percentile(o.errors, 50), percentile(o.errors, 75),
                percentile(o.errors, 90));
  }
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string json_percentiles(const std::vector<double>& e) {
  return "{\"p50\": " + json_number(percentile(e, 50)) + ", \"p75\": " + json_number(percentile(e, 75)) +
         ", \"p90\": " + json_number(percentile(e, 90)) + "}";
}

std::string json(const Scores& s) {
  std::string out = "{\"method\": \"" + s.method + "\", \"n_train\": " + std::to_string(s.n_train) +
                    ", \"n_test\": " + std::to_string(s.n_test) +
                    ", \"class_accuracy\": " + json_number(double(s.correct) / double(s.n_test)) +
                    ", \"pose_error_deg\": " + json_percentiles(s.pose_errors) +
                    ", \"ms_per_classification\": " + json_number(s.ms_per_classification) + ", \"objects\": [";
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const auto& o = s.objects[i];
    out += std::string(i ? ", " : "") + "{\"object\": " + std::to_string(o.object) +
           ", \"symmetric\": " + (o.symmetric ? "true" : "false") +
           ", \"class_accuracy\": " + json_number(double(o.correct) / double(o.tests)) +
           ", \"pose_error_deg\": " + json_percentiles(o.errors) + "}";
  }
  return out + "]}";
}

int run(int argc, char** argv) {
  CLI::App app{"Pose classification on turntable images (obj<O>__<deg>.png)"};
  std::string data, objects_text, method = "wavelet", json_file;
  int step = 10;
  app.add_option("--data", data, "folder of obj<O>__<deg>.png files")->required()->check(CLI::ExistingDirectory);
  app.add_option("--objects", objects_text, "objects to use, e.g. 1-20 or 1,3,5 (default: all in the folder)");
  app.add_option("--method", method, "wavelet, eigenspace, or both (the eigenspace as the peer)")
      ->check(CLI::IsMember({"wavelet", "eigenspace", "both"}));
  app.add_option("--train-step-deg", step, "train on the views at multiples of this angle")->check(CLI::Range(1, 180));
  app.add_option("--json", json_file, "write the results as JSON");
  bool perturb = false;
  std::vector<std::string> without;
  app.add_flag("--perturb", perturb,
               "test views as a robot's camera gives them: shifted up to 3 px, scaled up to 5 %, gain up to 15 %, "
               "noise sd 3 (the same per view in every run)");
  app.add_option("--without", without,
                 "our additions to the wavelet classifier switched off: shading (the features' normalisation against "
                 "shading: the paper's features), align (the search over small shifts and scales of the region); both: "
                 "the paper's classifier")
      ->check(CLI::IsMember({"shading", "align"}));
  if (const auto status = program::parse(app, argc, argv)) return *status;

  const std::set<int> wanted = objects_text.empty() ? std::set<int>{} : parse_objects(objects_text);
  const std::regex name(R"(obj(\d+)__(\d+)\.png)");
  std::vector<View> views;
  for (const auto& entry : fs::directory_iterator(data)) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (!std::regex_match(file, m, name)) continue;
    const int object = std::stoi(m[1]), degrees = std::stoi(m[2]);
    if (!wanted.empty() && !wanted.count(object)) continue;
    cv::Mat image = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      std::fprintf(stderr, "eval_pose: %s cannot be read\n", entry.path().c_str());
      return 1;
    }
    if (image.size() != cv::Size(128, 128)) cv::resize(image, image, cv::Size(128, 128), 0, 0, cv::INTER_AREA);
    views.push_back({object, degrees, image});
  }
  if (views.empty()) {
    std::fprintf(stderr, "eval_pose: no obj<O>__<deg>.png files for the chosen objects in %s\n", data.c_str());
    return 1;
  }
  std::sort(views.begin(), views.end(),
            [](const View& a, const View& b) { return std::tie(a.object, a.degrees) < std::tie(b.object, b.degrees); });
  std::map<int, bool> symmetric;
  {
    std::map<int, std::vector<const View*>> train;
    for (const auto& v : views) {
      if (v.degrees % step == 0) train[v.object].push_back(&v);
    }
    for (auto& [object, list] : train) symmetric[object] = looks_symmetric(list);
  }
  std::printf("eval_pose: %zu views of %zu objects from %s, training every %d degrees%s\n", views.size(),
              symmetric.size(), data.c_str(), step, perturb ? ", test views perturbed" : "");

  std::vector<Scores> results;
  if (method != "eigenspace") {
    as::classify::WaveletClassifierParameters parameters;
    const auto off = [&](const char* part) { return std::find(without.begin(), without.end(), part) != without.end(); };
    std::string label = "wavelet";
    if (off("shading")) parameters.normalise_shading = false, label += ", the paper's features";
    if (off("align")) parameters.alignment = as::classify::AlignmentSearch::none(), label += ", no alignment search";
    as::classify::WaveletPoseClassifier wavelet(parameters);
    results.push_back(evaluate(wavelet, label, views, step,
                               symmetric, perturb));
    print(results.back());
  }
  if (method != "wavelet") {
    as::classify::ParametricEigenspace eigenspace;
    results.push_back(evaluate(eigenspace, "eigenspace", views, step, symmetric, perturb));
    print(results.back());
  }
  if (!json_file.empty()) {
    std::ofstream out(json_file);
    std::string text = json(results.front());
    if (results.size() > 1) text = text.substr(0, text.size() - 1) + ", \"peer\": " + json(results[1]) + "}";
    out << text << '\n';
    if (!out) {
      std::fprintf(stderr, "eval_pose: cannot write %s\n", json_file.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("eval_pose", [&] { return run(argc, argv); });
}
