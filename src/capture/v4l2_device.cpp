#include "embedded_stereo/capture/v4l2_device.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>

#include "embedded_stereo/capture/capture_clock.h"

namespace embedded_stereo {
namespace {

int xioctl(int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

std::string errnoText(int err) { return std::string(std::strerror(err)); }

uint32_t fourccOf(PixelFormat format, const std::string& bayer) {
  switch (format) {
    case PixelFormat::kGrey: return V4L2_PIX_FMT_GREY;
    case PixelFormat::kYuyv: return V4L2_PIX_FMT_YUYV;
    case PixelFormat::kMjpeg: return V4L2_PIX_FMT_MJPEG;
    case PixelFormat::kBayer:
      if (bayer == "rggb") return V4L2_PIX_FMT_SRGGB8;
      if (bayer == "bggr") return V4L2_PIX_FMT_SBGGR8;
      if (bayer == "gbrg") return V4L2_PIX_FMT_SGBRG8;
      return V4L2_PIX_FMT_SGRBG8;
  }
  return 0;
}

std::string fourccText(uint32_t f) {
  std::string s;
  for (int i = 0; i < 4; ++i) s += char((f >> (8 * i)) & 0xff);
  return s;
}

}  // namespace

Status waitForFrame(int fd, double timeout_s, const std::string& path) {
  pollfd p{};
  p.fd = fd;
  p.events = POLLIN;
  const int timeout_ms = timeout_s > 0 ? int(timeout_s * 1000.0 + 0.5) : 0;
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r == -1 && errno == EINTR);
  if (r < 0) return Status::Error("device " + path + ": poll failed: " + errnoText(errno));
  if (r == 0) {
    return Status::Error("no frame from " + path + " within " + std::to_string(timeout_s) + " s");
  }
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    return Status::Error("device " + path + " went away (poll reports " +
                         std::string(p.revents & POLLNVAL ? "an invalid descriptor"
                                     : p.revents & POLLHUP ? "a hang-up" : "an error") +
                         "; unplugged?)");
  }
  return Status::Ok();
}

Status V4l2Device::fail(const std::string& message) {
  close();
  return Status::Error(message);
}

Status V4l2Device::open(const V4l2DeviceSettings& settings) {
  close();
  settings_ = settings;
  const std::string& path = settings.path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return Status::Error("no such device " + path + " (" + errnoText(errno) + ")");
  }
  if (!S_ISCHR(st.st_mode)) {
    return Status::Error(path + " is not a video capture device (not a character device)");
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return fail("cannot open " + path + ": " + errnoText(errno));

  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) {
    return fail(path + " is not a video capture device (VIDIOC_QUERYCAP: " + errnoText(errno) + ")");
  }
  const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) {
    return fail(path + " (" + reinterpret_cast<const char*>(cap.card) +
                ") is not a video capture device (a V4L2 device without single-planar capture)");
  }
  if (!(caps & V4L2_CAP_STREAMING)) {
    return fail(path + " (" + reinterpret_cast<const char*>(cap.card) + ") does not support streaming I/O");
  }

  const uint32_t fourcc = fourccOf(settings.format, settings.bayer_pattern);
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = uint32_t(settings.width);
  fmt.fmt.pix.height = uint32_t(settings.height);
  fmt.fmt.pix.pixelformat = fourcc;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) {
    return fail(path + ": format " + fourccText(fourcc) + " " + std::to_string(settings.width) + "x" +
                std::to_string(settings.height) + " refused (VIDIOC_S_FMT: " + errnoText(errno) + ")");
  }
  if (fmt.fmt.pix.pixelformat != fourcc || int(fmt.fmt.pix.width) != settings.width ||
      int(fmt.fmt.pix.height) != settings.height) {
    return fail(path + " offers " + fourccText(fmt.fmt.pix.pixelformat) + " " +
                std::to_string(fmt.fmt.pix.width) + "x" + std::to_string(fmt.fmt.pix.height) +
                " instead of the requested " + fourccText(fourcc) + " " + std::to_string(settings.width) +
                "x" + std::to_string(settings.height) + " (check width, height, pixel_format)");
  }
  bytes_per_line_ = settings.format == PixelFormat::kMjpeg ? 0 : fmt.fmt.pix.bytesperline;

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (settings.rate > 0) {
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = uint32_t(settings.rate * 1000.0 + 0.5);
    xioctl(fd_, VIDIOC_S_PARM, &parm);  // drivers without frame-rate control refuse: keep theirs
  }
  rate_ = 0.0;
  parm = v4l2_streamparm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator > 0) {
    rate_ = double(parm.parm.capture.timeperframe.denominator) / parm.parm.capture.timeperframe.numerator;
  }

  v4l2_requestbuffers req{};
  req.count = uint32_t(settings.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) != 0) {
    return fail(path + ": no mmap streaming buffers (VIDIOC_REQBUFS: " + errnoText(errno) + ")");
  }
  if (req.count < 2) return fail(path + ": the driver grants " + std::to_string(req.count) + " buffer(s), 2 needed");
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) != 0) {
      return fail(path + ": VIDIOC_QUERYBUF failed: " + errnoText(errno));
    }
    void* start = ::mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
    if (start == MAP_FAILED) return fail(path + ": mmap of a driver buffer failed: " + errnoText(errno));
    mappings_.push_back({start, buf.length});
    if (xioctl(fd_, VIDIOC_QBUF, &buf) != 0) return fail(path + ": VIDIOC_QBUF failed: " + errnoText(errno));
  }
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) {
    return fail(path + ": VIDIOC_STREAMON failed: " + errnoText(errno));
  }
  streaming_ = true;
  return Status::Ok();
}

Status V4l2Device::dequeueOne(V4l2Buffer* buffer, bool* ready) {
  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  *ready = false;
  if (xioctl(fd_, VIDIOC_DQBUF, &buf) != 0) {
    if (errno == EAGAIN) return Status::Ok();
    if (errno == ENODEV) return Status::Error("device " + settings_.path + " went away (unplugged?)");
    return Status::Error("device " + settings_.path + ": VIDIOC_DQBUF failed: " + errnoText(errno));
  }
  if (buf.index >= mappings_.size()) {
    return Status::Error("device " + settings_.path + ": driver returned unknown buffer " + std::to_string(buf.index));
  }
  const int64_t driver_ns = int64_t(buf.timestamp.tv_sec) * 1000000000LL + int64_t(buf.timestamp.tv_usec) * 1000LL;
  const uint32_t clock = buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK;
  if (driver_ns == 0) {
    buffer->stamp_ns = wallTimeNowNs();  // the driver gives none: the time of dequeuing
  } else if (clock == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
    buffer->stamp_ns = wallTimeOfMonotonicNs(driver_ns);
  } else {
    buffer->stamp_ns = driver_ns;  // copied from elsewhere / unknown: taken as wall time
  }
  buffer->index = int(buf.index);
  buffer->data = static_cast<const uint8_t*>(mappings_[buf.index].start);
  buffer->bytes = buf.bytesused;
  buffer->bytes_per_line = bytes_per_line_;
  buffer->sequence = buf.sequence;
  *ready = true;
  if (buf.flags & V4L2_BUF_FLAG_ERROR) {  // a corrupted frame: back to the driver, none ready
    requeue(*buffer);
    *ready = false;
  }
  return Status::Ok();
}

Status V4l2Device::dequeue(double timeout_s, V4l2Buffer* buffer) {
  if (!streaming_) return Status::Error("device " + settings_.path + " is not open");
  const int64_t deadline = monotonicTimeNowNs() + int64_t(timeout_s * 1e9);
  bool ready = false;
  while (!ready) {
    const double left_s = double(deadline - monotonicTimeNowNs()) * 1e-9;
    Status status = waitForFrame(fd_, left_s > 0 ? left_s : 0.0, settings_.path);
    if (!status) return status;
    status = dequeueOne(buffer, &ready);
    if (!status) return status;
  }
  // Newer frames already waiting: keep the newest, older ones back to the driver.
  for (;;) {
    V4l2Buffer newer;
    bool more = false;
    Status status = dequeueOne(&newer, &more);
    if (!status) {
      requeue(*buffer);
      return status;
    }
    if (!more) break;
    requeue(*buffer);
    *buffer = newer;
  }
  return Status::Ok();
}

Status V4l2Device::requeue(const V4l2Buffer& buffer) {
  if (fd_ < 0 || buffer.index < 0) return Status::Error("device " + settings_.path + ": nothing to requeue");
  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  buf.index = uint32_t(buffer.index);
  if (xioctl(fd_, VIDIOC_QBUF, &buf) != 0) {
    if (errno == ENODEV) return Status::Error("device " + settings_.path + " went away (unplugged?)");
    return Status::Error("device " + settings_.path + ": VIDIOC_QBUF failed: " + errnoText(errno));
  }
  return Status::Ok();
}

void V4l2Device::close() {
  if (fd_ >= 0 && streaming_) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  streaming_ = false;
  for (const Mapping& m : mappings_) ::munmap(m.start, m.length);
  mappings_.clear();
  if (fd_ >= 0) {
    v4l2_requestbuffers req{};  // free the driver's buffers
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    xioctl(fd_, VIDIOC_REQBUFS, &req);
    ::close(fd_);
  }
  fd_ = -1;
}

}  // namespace embedded_stereo
