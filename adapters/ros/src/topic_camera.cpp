#include "activesense/ros/topic_camera.hpp"

#include <array>
#include <utility>

#include <boost/bind/bind.hpp>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"
#include "activesense/ros/callback_wait.hpp"
#include "activesense/ros/conversions.hpp"

namespace activesense::ros {

namespace {

// A decoded frame, or the reason it could not be decoded.
template <typename Message>
std::optional<hw::Frame> decode(const Message& message, std::uint64_t sequence, std::string& error) {
  try {
    hw::Frame frame;
    frame.image = to_image(message);
    frame.stamp = to_stamp(message.header.stamp);
    frame.sequence = sequence;
    return frame;
  } catch (const core::InvalidArgument& e) {
    error = e.what();
    return std::nullopt;
  }
}

// The latest valid camera_info, as intrinsics and distortion.
void take_calibration(const sensor_msgs::CameraInfo& info, std::optional<CameraCalibration>& calibration,
                      std::size_t& errors, std::string& error) {
  try {
    calibration = CameraCalibration{to_intrinsics(info), to_distortion(info), to_stamp(info.header.stamp)};
  } catch (const core::InvalidArgument& e) {
    ++errors;
    error = std::string("camera_info: ") + e.what();
  }
}

// Messages roscpp keeps until grab() serves them: the frames kept, and a few for the matching.
std::uint32_t subscription_depth(std::size_t queue_size) { return std::uint32_t(queue_size + 4); }

template <typename Frames>
void push_bounded(Frames& frames, hw::Frame frame, std::size_t queue_size, std::size_t& dropped) {
  frames.push_back(std::move(frame));
  while (frames.size() > queue_size) {
    frames.pop_front();
    ++dropped;
  }
}

}  // namespace

// ---- one camera ---------------------------------------------------------------------------

struct TopicCamera::Subscriptions {
  ::ros::Subscriber image, info;
};

TopicCamera::TopicCamera(const ::ros::NodeHandle& node, CameraTopics topics, std::size_t queue_size)
    : topics_(std::move(topics)), queue_size_(queue_size), node_(node) {
  core::require(queue_size_ >= 1, "queue_size", queue_size_, "must be at least 1");
  node_.setCallbackQueue(&queue_);
}

TopicCamera::~TopicCamera() = default;

hw::DeviceStatus TopicCamera::on_activate() {
  auto subscriptions = std::make_unique<Subscriptions>();
  const auto on_frame = [this](const auto& message) {
    std::optional<hw::Frame> frame = decode(*message, sequence_++, last_error_);
    if (!frame) {
      ++errors_;
      ++image_errors_;
      return;
    }
    push_bounded(frames_, std::move(*frame), queue_size_, dropped_);
  };
  if (topics_.transport == ImageTransport::raw) {
    subscriptions->image = node_.subscribe<sensor_msgs::Image>(
        topics_.image, subscription_depth(queue_size_), [on_frame](const sensor_msgs::ImageConstPtr& m) { on_frame(m); });
  } else {
    subscriptions->image = node_.subscribe<sensor_msgs::CompressedImage>(
        topics_.image, subscription_depth(queue_size_),
        [on_frame](const sensor_msgs::CompressedImageConstPtr& m) { on_frame(m); });
  }
  subscriptions->info = node_.subscribe<sensor_msgs::CameraInfo>(
      topics_.camera_info, 4,
      [this](const sensor_msgs::CameraInfoConstPtr& m) { take_calibration(*m, calibration_, errors_, last_error_); });
  subscriptions_ = std::move(subscriptions);
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus TopicCamera::on_deactivate() {
  subscriptions_.reset();
  frames_.clear();
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus TopicCamera::grab(hw::Frame& frame, std::chrono::nanoseconds timeout) {
  if (!active()) return hw::DeviceStatus::not_active;
  const std::size_t errors_before = image_errors_;
  if (!serve_until(queue_, std::chrono::steady_clock::now() + timeout,
                   [&] { return !frames_.empty() || image_errors_ != errors_before; })) {
    return hw::DeviceStatus::timeout;
  }
  if (frames_.empty()) return hw::DeviceStatus::invalid_reading;
  frame = std::move(frames_.front());
  frames_.pop_front();
  return hw::DeviceStatus::ok;
}

// ---- a stereo pair ------------------------------------------------------------------------

class StereoTopicCameras::Impl {
 public:
  // One side: a hw::Camera that delivers the side's half of the matched pairs.
  class Side final : public hw::Camera {
   public:
    Side(Impl& pair, int index) : pair_(pair), index_(index) {}
    hw::DeviceStatus grab(hw::Frame& frame, std::chrono::nanoseconds timeout) override {
      if (!active()) return hw::DeviceStatus::not_active;
      return pair_.grab(index_, frame, timeout);
    }

   protected:
    hw::DeviceStatus on_activate() override { return pair_.start(); }
    hw::DeviceStatus on_deactivate() override {
      pair_.stop_unless_active(1 - index_);
      return hw::DeviceStatus::ok;
    }

   private:
    Impl& pair_;
    int index_;
  };

  Impl(const ::ros::NodeHandle& node, std::array<CameraTopics, 2> topics, std::chrono::nanoseconds slop,
       std::size_t queue_size)
      : topics_(std::move(topics)), slop_(slop), queue_size_(queue_size), node_(node) {
    core::require(topics_[0].transport == topics_[1].transport, "transport", 0,
                  "must be the same for both cameras of a stereo pair");
    core::require(slop.count() >= 0, "slop_ns", double(slop.count()), "must not be negative");
    core::require(queue_size_ >= 1, "queue_size", queue_size_, "must be at least 1");
    node_.setCallbackQueue(&queue_);
  }

  hw::DeviceStatus start() {
    if (subscriptions_) return hw::DeviceStatus::ok;
    if (topics_[0].transport == ImageTransport::raw) {
      subscriptions_ = std::make_unique<Subscriptions<sensor_msgs::Image>>(*this);
    } else {
      subscriptions_ = std::make_unique<Subscriptions<sensor_msgs::CompressedImage>>(*this);
    }
    return hw::DeviceStatus::ok;
  }

  // Called while one side deactivates: the subscriptions end unless the other side is active.
  void stop_unless_active(int other) {
    if (sides_[std::size_t(other)].active()) return;
    subscriptions_.reset();
    frames_[0].clear();
    frames_[1].clear();
  }

  hw::DeviceStatus grab(int index, hw::Frame& frame, std::chrono::nanoseconds timeout) {
    const std::size_t errors_before = image_errors_;
    auto& frames = frames_[std::size_t(index)];
    if (!serve_until(queue_, std::chrono::steady_clock::now() + timeout,
                     [&] { return !frames.empty() || image_errors_ != errors_before; })) {
      return hw::DeviceStatus::timeout;
    }
    if (frames.empty()) return hw::DeviceStatus::invalid_reading;
    frame = std::move(frames.front());
    frames.pop_front();
    return hw::DeviceStatus::ok;
  }

  std::array<Side, 2> sides_{{Side(*this, 0), Side(*this, 1)}};
  std::array<std::optional<CameraCalibration>, 2> calibrations_;
  std::size_t pairs_ = 0, dropped_ = 0, errors_ = 0, image_errors_ = 0;
  std::string last_error_;

 private:
  struct SubscriptionsBase {
    virtual ~SubscriptionsBase() = default;
  };

  // The image subscribers, the synchroniser and the camera_info subscribers of one transport.
  template <typename Message>
  struct Subscriptions final : SubscriptionsBase {
    using Policy = message_filters::sync_policies::ApproximateTime<Message, Message>;
    explicit Subscriptions(Impl& pair)
        : left(pair.node_, pair.topics_[0].image, subscription_depth(pair.queue_size_)),
          right(pair.node_, pair.topics_[1].image, subscription_depth(pair.queue_size_)),
          synchroniser(Policy(std::uint32_t(std::max<std::size_t>(10, pair.queue_size_ + 4))), left, right) {
      synchroniser.getPolicy()->setMaxIntervalDuration(
          ::ros::Duration(double(pair.slop_.count()) * 1e-9));
      synchroniser.registerCallback(
          boost::bind(&Impl::on_pair<Message>, &pair, boost::placeholders::_1, boost::placeholders::_2));
      for (int i = 0; i < 2; ++i) {
        info[std::size_t(i)] = pair.node_.subscribe<sensor_msgs::CameraInfo>(
            pair.topics_[std::size_t(i)].camera_info, 4, [&pair, i](const sensor_msgs::CameraInfoConstPtr& m) {
              take_calibration(*m, pair.calibrations_[std::size_t(i)], pair.errors_, pair.last_error_);
            });
      }
    }
    message_filters::Subscriber<Message> left, right;
    message_filters::Synchronizer<Policy> synchroniser;
    std::array<::ros::Subscriber, 2> info;
  };

  template <typename Message>
  void on_pair(const boost::shared_ptr<const Message>& left, const boost::shared_ptr<const Message>& right) {
    std::optional<hw::Frame> l = decode(*left, pairs_, last_error_);
    std::optional<hw::Frame> r = decode(*right, pairs_, last_error_);
    if (!l || !r) {
      ++errors_;
      ++image_errors_;
      return;
    }
    ++pairs_;
    std::size_t dropped_left = 0, dropped_right = 0;
    push_bounded(frames_[0], std::move(*l), queue_size_, dropped_left);
    push_bounded(frames_[1], std::move(*r), queue_size_, dropped_right);
    dropped_ += std::max(dropped_left, dropped_right);
  }

  std::array<CameraTopics, 2> topics_;
  std::chrono::nanoseconds slop_;
  std::size_t queue_size_;
  ::ros::CallbackQueue queue_;
  ::ros::NodeHandle node_;
  std::unique_ptr<SubscriptionsBase> subscriptions_;
  std::array<std::deque<hw::Frame>, 2> frames_;
};

StereoTopicCameras::StereoTopicCameras(const ::ros::NodeHandle& node, CameraTopics left, CameraTopics right,
                                       std::chrono::nanoseconds slop, std::size_t queue_size)
    : impl_(std::make_unique<Impl>(node, std::array<CameraTopics, 2>{std::move(left), std::move(right)}, slop,
                                   queue_size)) {}

StereoTopicCameras::~StereoTopicCameras() = default;

hw::Camera& StereoTopicCameras::left() { return impl_->sides_[0]; }
hw::Camera& StereoTopicCameras::right() { return impl_->sides_[1]; }
const std::optional<CameraCalibration>& StereoTopicCameras::left_calibration() const { return impl_->calibrations_[0]; }
const std::optional<CameraCalibration>& StereoTopicCameras::right_calibration() const {
  return impl_->calibrations_[1];
}
std::size_t StereoTopicCameras::pairs() const { return impl_->pairs_; }
std::size_t StereoTopicCameras::dropped() const { return impl_->dropped_; }
std::size_t StereoTopicCameras::errors() const { return impl_->errors_; }
const std::string& StereoTopicCameras::last_error() const { return impl_->last_error_; }

}  // namespace activesense::ros
