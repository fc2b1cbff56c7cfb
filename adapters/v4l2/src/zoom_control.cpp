#include "activesense/v4l2/zoom_control.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace activesense::v4l2 {

hw::DeviceStatus V4l2ZoomControl::open(ZoomRange& range) {
  close();
  fd_ = ::open(device_.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    last_error_ = device_ + ": no V4L2 device (" + std::strerror(errno) + ")";
    return hw::DeviceStatus::fault;
  }
  v4l2_queryctrl query{};
  query.id = V4L2_CID_ZOOM_ABSOLUTE;
  if (::ioctl(fd_, VIDIOC_QUERYCTRL, &query) != 0 || (query.flags & V4L2_CTRL_FLAG_DISABLED) != 0) {
    last_error_ = device_ + ": the device has no absolute zoom control";
    close();
    return hw::DeviceStatus::unsupported;
  }
  range = {query.minimum, query.maximum, query.step > 0 ? query.step : 1};
  last_error_.clear();
  return hw::DeviceStatus::ok;
}

void V4l2ZoomControl::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

hw::DeviceStatus V4l2ZoomControl::set(std::int32_t value) {
  if (fd_ < 0) return hw::DeviceStatus::not_active;
  v4l2_control control{};
  control.id = V4L2_CID_ZOOM_ABSOLUTE;
  control.value = value;
  if (::ioctl(fd_, VIDIOC_S_CTRL, &control) != 0) {
    last_error_ = device_ + ": setting the zoom to " + std::to_string(value) + " failed (" + std::strerror(errno) + ")";
    return errno == ERANGE || errno == EINVAL ? hw::DeviceStatus::invalid_argument : hw::DeviceStatus::fault;
  }
  return hw::DeviceStatus::ok;
}

hw::DeviceStatus V4l2ZoomControl::get(std::int32_t& value) {
  if (fd_ < 0) return hw::DeviceStatus::not_active;
  v4l2_control control{};
  control.id = V4L2_CID_ZOOM_ABSOLUTE;
  if (::ioctl(fd_, VIDIOC_G_CTRL, &control) != 0) {
    last_error_ = device_ + ": reading the zoom failed (" + std::strerror(errno) + ")";
    return hw::DeviceStatus::fault;
  }
  value = control.value;
  return hw::DeviceStatus::ok;
}

}  // namespace activesense::v4l2
