#include "visatec/robot/line_channel.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "visatec/robot/protocol.hpp"
#include "visatec/robot/robot_error.hpp"

namespace visatec::robot {

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) reset(other.release());
  return *this;
}

void UniqueFd::reset(int fd) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

Clock::time_point deadline_after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

namespace {
int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  if (left <= 0) return 0;
  return static_cast<int>(std::min<long long>(left + 1, 60'000));
}
}  // namespace

LineChannel::LineChannel(UniqueFd fd, std::string name) : fd_(std::move(fd)), name_(std::move(name)) {}

void LineChannel::close() {
  fd_.reset();
  buffer_.clear();
  skipping_long_line_ = false;
}

bool LineChannel::has_buffered_line() const { return buffer_.find('\n') != std::string::npos; }

bool LineChannel::fill(Clock::time_point deadline, bool* timed_out) {
  *timed_out = false;
  pollfd p{fd_.get(), POLLIN, 0};
  const int ready = ::poll(&p, 1, milliseconds_until(deadline));
  if (ready < 0) {
    if (errno == EINTR) return true;
    throw RobotError(ErrorCode::LinkLost, name_ + ": poll failed: " + std::strerror(errno));
  }
  if (ready == 0) {
    *timed_out = true;
    return true;
  }
  char chunk[1024];
  const ssize_t n = ::read(fd_.get(), chunk, sizeof chunk);
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return true;
    // A pty master reads EIO once the last slave closed: the peer is gone.
    if (errno == EIO || errno == ECONNRESET) return false;
    throw RobotError(ErrorCode::LinkLost, name_ + ": read failed: " + std::strerror(errno));
  }
  if (n == 0) return false;
  buffer_.append(chunk, static_cast<std::size_t>(n));
  return true;
}

std::optional<std::string> LineChannel::read_line(Clock::time_point deadline) {
  if (!fd_.valid()) throw RobotError(ErrorCode::LinkLost, name_ + ": the link is closed");
  for (;;) {
    const auto newline = buffer_.find('\n');
    if (newline != std::string::npos) {
      std::string line = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      if (skipping_long_line_) {
        skipping_long_line_ = false;
        continue;
      }
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.size() > protocol::kMaxLineLength)
        throw RobotError(ErrorCode::Protocol, name_ + ": a line longer than " + std::to_string(protocol::kMaxLineLength) + " bytes");
      return line;
    }
    if (buffer_.size() > protocol::kMaxLineLength) {
      // Never buffer an endless frame: drop it and resynchronise at the next LF.
      buffer_.clear();
      skipping_long_line_ = true;
      throw RobotError(ErrorCode::Protocol, name_ + ": a line longer than " + std::to_string(protocol::kMaxLineLength) + " bytes");
    }
    bool timed_out = false;
    if (!fill(deadline, &timed_out)) throw RobotError(ErrorCode::LinkLost, name_ + ": the peer closed the link");
    if (timed_out) return std::nullopt;
  }
}

void LineChannel::write(std::string_view bytes, Clock::time_point deadline) {
  if (!fd_.valid()) throw RobotError(ErrorCode::LinkLost, name_ + ": the link is closed");
  while (!bytes.empty()) {
    pollfd p{fd_.get(), POLLOUT, 0};
    const int ready = ::poll(&p, 1, milliseconds_until(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) throw RobotError(ErrorCode::LinkLost, name_ + ": poll failed: " + std::strerror(errno));
    if (ready == 0) throw RobotError(ErrorCode::Timeout, name_ + ": the link accepted no data before the timeout");
    // send() with MSG_NOSIGNAL: a closed socket must give an error, not SIGPIPE.
    ssize_t n = ::send(fd_.get(), bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == ENOTSOCK) n = ::write(fd_.get(), bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw RobotError(ErrorCode::LinkLost, name_ + ": write failed: " + std::strerror(errno));
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

bool LineChannel::peer_closed() {
  if (!fd_.valid()) return true;
  for (;;) {
    pollfd p{fd_.get(), POLLIN, 0};
    const int ready = ::poll(&p, 1, 0);
    if (ready <= 0) return false;
    if ((p.revents & (POLLERR | POLLNVAL)) != 0) return true;
    bool timed_out = false;
    if (!fill(Clock::now(), &timed_out)) return true;
    if (timed_out) return false;
    if ((p.revents & POLLHUP) != 0 && !(p.revents & POLLIN)) return true;
  }
}

void LineChannel::discard_input() {
  buffer_.clear();
  skipping_long_line_ = false;
  if (!fd_.valid()) return;
  ::tcflush(fd_.get(), TCIFLUSH);  // a no-op on sockets
  char chunk[1024];
  for (;;) {
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0 || !(p.revents & POLLIN)) return;
    if (::read(fd_.get(), chunk, sizeof chunk) <= 0) return;
  }
}

}  // namespace visatec::robot
