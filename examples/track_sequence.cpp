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
#include <opencv2/videoio.hpp>

#include "activesense/vision/hierarchical_tracker.hpp"

namespace {

// The frames of INPUT: a folder (its image files in name order), a glob, or a video file.
class FrameSource {
 public:
  explicit FrameSource(const std::string& input) {
    namespace fs = std::filesystem;
    if (fs::is_directory(input)) {
      for (const auto& entry : fs::directory_iterator(input)) {
        const std::string ext = entry.path().extension().string();
        if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".ppm" || ext == ".bmp" ||
            ext == ".tif" || ext == ".tiff") {
          files_.push_back(entry.path().string());
        }
      }
      std::sort(files_.begin(), files_.end());
    } else if (input.find('*') != std::string::npos) {
      std::vector<cv::String> found;
      cv::glob(input, found, false);
      files_.assign(found.begin(), found.end());
    } else {
      video_.open(input);
    }
  }

  bool ok() const { return !files_.empty() || video_.isOpened(); }

  bool next(cv::Mat& gray) {
    cv::Mat image;
    if (!files_.empty()) {
      if (index_ >= files_.size()) return false;
      image = cv::imread(files_[index_++], cv::IMREAD_GRAYSCALE);
      if (image.empty()) return false;
      gray = image;
      return true;
    }
    if (!video_.read(image) || image.empty()) return false;
    if (image.channels() == 3) {
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    } else {
      gray = image;
    }
    return true;
  }

 private:
  std::vector<std::string> files_;
  std::size_t index_ = 0;
  cv::VideoCapture video_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Track a region through an image sequence with the hierarchical region tracker"};
  std::string input, init, csv, overlay;
  int levels = 3;
  app.add_option("input", input, "folder of frames, a glob such as 'dir/*.png', or a video file")->required();
  app.add_option("--init", init, "the region in the first frame: x,y,w,h (pixels)")->required();
  app.add_option("--levels", levels, "pyramid levels k")->check(CLI::Range(1, 6));
  app.add_option("--csv", csv, "write the CSV here instead of standard output");
  app.add_option("--overlay", overlay, "write each frame with the tracked region drawn into this folder");
  CLI11_PARSE(app, argc, argv);

  cv::Rect2d region;
  if (std::sscanf(init.c_str(), "%lf,%lf,%lf,%lf", &region.x, &region.y, &region.width, &region.height) != 4) {
    std::cerr << "track_sequence: --init must be x,y,w,h, got '" << init << "'\n";
    return 2;
  }
  FrameSource source(input);
  if (!source.ok()) {
    std::cerr << "track_sequence: no frames in '" << input << "'\n";
    return 1;
  }
  std::ofstream file;
  if (!csv.empty()) file.open(csv);
  std::ostream& out = csv.empty() ? std::cout : file;
  if (!overlay.empty()) std::filesystem::create_directories(overlay);

  activesense::vision::TrackerParameters parameters;
  parameters.levels = levels;
  activesense::vision::HierarchicalTracker tracker(parameters);
  cv::Mat frame;
  if (!source.next(frame) || !tracker.initialise(frame, region)) {
    std::cerr << "track_sequence: cannot initialise on the region " << init << " of the first frame\n";
    return 1;
  }
  out << "frame,x,y,scale,status,zncc,iterations,time_us\n";
  out << "0," << tracker.position().x() << "," << tracker.position().y() << ",1,initialised,1,0,0\n";
  int index = 0, lost = 0;
  while (source.next(frame)) {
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
