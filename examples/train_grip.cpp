// train_grip: the grip-training phase of section 3.1 alone, in the simulated world. The robot
// stands in front of the object, classifies its pose, moves around it by a random amount, and
// the rating oracle (the paper's human judge) rates the result 0..10; the trials are saved as a
// sample file (grip/sample_file.hpp), and with --models DIR as the models grip_demo --models DIR
// loads.
//
//   train_grip [--seed N] [--object bottle|can|flask] [--trials N] [--object-yaw-deg D] [--classifier FILE] [--out FILE]
//              [--models DIR] [--trace]
//              [--processing-s S] [--ideal head,lens,time,light,operator,judge,bodies] [--without confirm,height,...|all]
//
// The world's options are grip_demo's: trained here with the same options, the models are the ones
// grip_demo trains for itself, and `--models DIR` keeps them (with what they were trained with)
// where `grip_demo --models DIR` loads them.
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "grip_common.hpp"
#include "program.hpp"

namespace as = activesense;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Grip training with the rating oracle (the paper's section 3.1)"};
  std::uint64_t seed = 1;
  int trials = 30;
  double object_yaw_deg = 30.0;
  bool trace = false;
  std::string classifier_file, models, out = "grip_samples.txt";
  app.add_option("--seed", seed, "random seed of the world and the exploration");
  app.add_option("--trials", trials, "rated trials")->check(CLI::Range(1, 1000));
  app.add_option("--object-yaw-deg", object_yaw_deg, "the object's rotation in the world");
  app.add_option("--classifier", classifier_file, "a saved classifier to use (trained on the turntable otherwise)");
  app.add_option("--out", out, "the sample file to write");
  app.add_option("--models", models, "also keep the classifier, the sample file and the settings here, for grip_demo --models");
  app.add_flag("--trace", trace, "print every frame: phase, estimate against the truth, focal lengths, tracker positions");
  demo::WorldOptions options;
  options.add_to(app);
  if (const auto status = program::parse(app, argc, argv)) return *status;

  as::sim::WorldParameters world;
  world.seed = seed;
  world.object_pose = {0.0, 0.0, as::core::deg_to_rad(object_yaw_deg)};
  options.apply(world);
  const auto ideal = options.ideal();
  const auto without = options.without();
  demo::TrainedModels trained;
  if (!classifier_file.empty()) {
    trained.classifier.load(classifier_file);
  } else {
    demo::train_classifier(trained.classifier, world, demo::task_parameters(world, without), without);
  }
  trained.learner = demo::train_grip(world, trained.classifier, trials, seed + 100, true, trace,
                                     ideal.judge_parameters(), ideal.click, without, options.training_restarts);
  const auto& learner = trained.learner;
  if (const auto folder = std::filesystem::path(out).parent_path(); !folder.empty()) std::filesystem::create_directories(folder);
  as::grip::save_learner(learner, out);
  if (!models.empty()) {
    const std::string source = classifier_file.empty() ? "turntable" : std::filesystem::absolute(classifier_file).string();
    demo::save_trained(models, demo::training_settings(world, trials, seed + 100, options, source), trained);
    std::printf("train_grip: the models and their settings kept in %s\n", models.c_str());
  }
  std::printf("train_grip: %zu rated trials saved to %s; kernel width by leave-one-out %.1f deg\n",
              learner.episodes().size(), out.c_str(), as::core::rad_to_deg(learner.parameters().kernel.width_rad));
  return learner.episodes().size() == std::size_t(trials) ? program::success : program::run_failed;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("train_grip", [&] { return run(argc, argv); });
}
