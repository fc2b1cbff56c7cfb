// The README's C++ example: the hierarchical region tracker on an image sequence.
//   quick_start ../shared/data/visp-mire2/image.%04d.pgm 184 165 32 32
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "activesense/vision.hpp"

int main(int argc, char** argv) {
  if (argc != 6) return std::fprintf(stderr, "usage: quick_start PATTERN X Y W H\n"), 2;
  namespace vision = activesense::vision;
  const auto frame = [&](int i) { return cv::imread(cv::format(argv[1], i), cv::IMREAD_GRAYSCALE); };
  const cv::Rect2d region(std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4]), std::atof(argv[5]));
  vision::HierarchicalTracker tracker(vision::TrackerParameters{});  // 3 levels, translation + scale
  if (!tracker.initialise(frame(1), region)) return std::fprintf(stderr, "no template in frame 1\n"), 1;
  cv::Mat image;
  for (int i = 2; !(image = frame(i)).empty(); ++i) {
    const vision::TrackResult r = tracker.track(image);  // position: the region's centre, pixels
    std::printf("%d %.2f %.2f %.3f %s %.3f\n", i, r.position.x(), r.position.y(), r.scale,
                std::string(vision::to_string(r.status)).c_str(), r.zncc);
  }
  return 0;
}
