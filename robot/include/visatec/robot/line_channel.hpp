#pragma once
// LineChannel: newline-framed reads and writes on a file descriptor (a TCP
// socket or a pseudo-terminal), with deadlines. Frames split over several
// reads are reassembled; several frames in one read are kept for later calls.
#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace visatec::robot {

using Clock = std::chrono::steady_clock;

// Owns a file descriptor; closes it once.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() { reset(); }
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset(int fd = -1);

 private:
  int fd_ = -1;
};

Clock::time_point deadline_after(double seconds);

class LineChannel {
 public:
  LineChannel() = default;
  explicit LineChannel(UniqueFd fd, std::string name);

  bool is_open() const { return fd_.valid(); }
  int fd() const { return fd_.get(); }
  const std::string& name() const { return name_; }
  void close();

  // The next line (without LF or CR), or nullopt when the deadline passed
  // first. Throws RobotError(LinkLost) when the peer closed the link or a read
  // failed, RobotError(Protocol) for a line over the maximum length (the
  // channel then skips to the next LF).
  std::optional<std::string> read_line(Clock::time_point deadline);
  // True when a complete line is already buffered.
  bool has_buffered_line() const;
  // Writes every byte before the deadline; RobotError(LinkLost) or (Timeout).
  void write(std::string_view bytes, Clock::time_point deadline);
  // Non-blocking: true when the peer has closed (EOF or an error is pending).
  // Buffers any bytes that arrived.
  bool peer_closed();
  // Drops buffered and pending input (stale replies after a reconnect).
  void discard_input();

 private:
  // Reads what is available into the buffer; false on EOF.
  bool fill(Clock::time_point deadline, bool* timed_out);

  UniqueFd fd_;
  std::string name_;
  std::string buffer_;
  bool skipping_long_line_ = false;
};

}  // namespace visatec::robot
