// track_sequence: tracks a region through an image sequence (a folder of frames, a glob, or a
// video file) with the hierarchical tracker (section 2.1), and writes one CSV row per frame:
//   frame,x,y,scale,status,zncc,iterations,time_us
//
//   track_sequence INPUT --init x,y,w,h [--levels K] [--csv FILE] [--overlay DIR]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/v4l2/sequence_camera.hpp"
#include "activesense/vision/hierarchical_tracker.hpp"
#include "program.hpp"


namespace {

int run(int argc, char** argv) {
  CLI::App app{"Track a region through an image sequence with the hierarchical region tracker"};
  std::string input, init, csv, overlay;
  int levels = 3;
  app.add_option("input", input, "folder of frames, a glob such as 'dir/*.png', or a video file")->required();
  app.add_option("--init", init, "the region in the first frame: x,y,w,h (pixels)")->required();
  app.add_option("--levels", levels, "pyramid levels k")->check(CLI::Range(1, 6));
  app.add_option("--csv", csv, "write the CSV here instead of standard output");
  app.add_option("--overlay", overlay, "write each frame with the tracked region drawn into this folder");
  if (const auto status = program::parse(app, argc, argv)) return *status;

  cv::Rect2d region;
  if (std::sscanf(init.c_str(), "%lf,%lf,%lf,%lf", &region.x, &region.y, &region.width, &region.height) != 4) {
    std::cerr << "track_sequence: --init must be x,y,w,h, got '" << init << "'\n";
    return program::usage_error;
  }
  // The frames through the recording camera of the v4l2 component (grey, any folder, glob or video).
  activesense::v4l2::SequenceCamera source({input});
  if (activesense::hw::bring_up(source) != activesense::hw::DeviceStatus::ok) {
    std::cerr << "track_sequence: " << source.last_error() << "\n";
    return 1;
  }
  activesense::hw::Frame grabbed;
  const auto next = [&](cv::Mat& image) {
    const auto status = source.grab(grabbed, std::chrono::seconds(1));
    if (status == activesense::hw::DeviceStatus::ok) image = grabbed.image;
    if (status != activesense::hw::DeviceStatus::ok && status != activesense::hw::DeviceStatus::end_of_stream) {
      std::cerr << "track_sequence: frame " << grabbed.sequence << ": " << source.last_error() << "\n";
    }
    return status == activesense::hw::DeviceStatus::ok;
  };
  std::ofstream file;
  if (!csv.empty()) file.open(csv);
  std::ostream& out = csv.empty() ? std::cout : file;
  if (!overlay.empty()) std::filesystem::create_directories(overlay);

  activesense::vision::TrackerParameters parameters;
  parameters.levels = levels;
  activesense::vision::HierarchicalTracker tracker(parameters);
  cv::Mat frame;
  if (!next(frame) || !tracker.initialise(frame, region)) {
    std::cerr << "track_sequence: cannot initialise on the region " << init << " of the first frame\n";
    return 1;
  }
  out << "frame,x,y,scale,status,zncc,iterations,time_us\n";
  out << "0," << tracker.position().x() << "," << tracker.position().y() << ",1,initialised,1,0,0\n";
  int index = 0, lost = 0;
  while (next(frame)) {
    ++index;
    const auto start = std::chrono::steady_clock::now();
    const auto r = tracker.track(frame);
    const auto us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    int iterations = 0;
    for (int i : r.iterations) iterations += i;
    out << index << "," << r.position.x() << "," << r.position.y() << "," << r.scale << ","
        << std::string(to_string(r.status)) << "," << r.zncc << "," << iterations << "," << us << "\n";
    lost += !r.tracking();
    if (!overlay.empty()) {
      cv::Mat shown;
      cv::cvtColor(frame, shown, cv::COLOR_GRAY2BGR);
      const double w = r.scale * tracker.template_width(), h = r.scale * tracker.template_height();
      cv::rectangle(shown, cv::Rect2d(r.position.x() - w / 2, r.position.y() - h / 2, w, h),
                    r.tracking() ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255), 1);
      char name[32];
      std::snprintf(name, sizeof name, "/%05d.png", index);
      cv::imwrite(overlay + name, shown);
    }
  }
  std::cerr << "track_sequence: " << index << " frames tracked, " << lost << " with a loss status\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return program::guarded("track_sequence", [&] { return run(argc, argv); });
}
