// The two ways to open a protocol link: a TCP connection and a serial device.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "visatec/robot/line_protocol_robot.hpp"

namespace visatec::robot {

namespace {

int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(left + 1);
}

class TcpTransport : public Transport {
 public:
  explicit TcpTransport(const std::string& host_port) : host_port_(host_port) {
    const auto colon = host_port.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size())
      throw RobotError(ErrorCode::Config, "tcp connection \"" + host_port + "\" is not host:port");
    std::string host = host_port.substr(0, colon);
    if (host == "localhost") host = "127.0.0.1";
    const std::string port = host_port.substr(colon + 1);
    int port_number = 0;
    const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), port_number);
    if (error != std::errc() || end != port.data() + port.size() || port_number <= 0 || port_number > 65535)
      throw RobotError(ErrorCode::Config, "tcp connection \"" + host_port + "\": port must be 1..65535");
    address_.sin_family = AF_INET;
    address_.sin_port = htons(static_cast<std::uint16_t>(port_number));
    if (::inet_pton(AF_INET, host.c_str(), &address_.sin_addr) != 1)
      throw RobotError(ErrorCode::Config, "tcp connection \"" + host_port + "\": host must be an IPv4 address or localhost");
  }

  UniqueFd open(Clock::time_point deadline) override {
    UniqueFd fd(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
    if (!fd.valid()) throw RobotError(ErrorCode::LinkLost, describe() + ": socket failed: " + std::strerror(errno));
    const int one = 1;
    ::setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // small request lines go out at once
    if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&address_), sizeof address_) != 0) {
      if (errno != EINPROGRESS) throw RobotError(ErrorCode::LinkLost, describe() + ": connect failed: " + std::strerror(errno));
      pollfd p{fd.get(), POLLOUT, 0};
      int ready = 0;
      do {  // a signal handled meanwhile (SIGINT's, a timer's) is no link failure
        ready = ::poll(&p, 1, milliseconds_until(deadline));
      } while (ready < 0 && errno == EINTR);
      if (ready == 0) throw RobotError(ErrorCode::Timeout, describe() + ": connect timed out");
      int error = 0;
      socklen_t length = sizeof error;
      ::getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &error, &length);
      if (ready < 0 || error != 0)
        throw RobotError(ErrorCode::LinkLost, describe() + ": connect failed: " + std::strerror(error ? error : errno));
    }
    return fd;
  }

  std::string describe() const override { return "tcp " + host_port_; }

 private:
  std::string host_port_;
  sockaddr_in address_{};
};

class SerialTransport : public Transport {
 public:
  explicit SerialTransport(std::string device) : device_(std::move(device)) {
    if (device_.empty()) throw RobotError(ErrorCode::Config, "serial connection needs a device path");
  }

  UniqueFd open(Clock::time_point /*deadline*/) override {
    UniqueFd fd(::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
    if (!fd.valid()) throw RobotError(ErrorCode::LinkLost, describe() + ": cannot open: " + std::strerror(errno));
    if (!::isatty(fd.get())) throw RobotError(ErrorCode::Config, describe() + ": not a terminal device");
    termios settings{};
    if (::tcgetattr(fd.get(), &settings) != 0)
      throw RobotError(ErrorCode::LinkLost, describe() + ": tcgetattr failed: " + std::strerror(errno));
    // Raw 8N1 without flow control: no echo, no line editing, no CR/LF
    // translation, so the bytes on the wire are exactly the protocol's.
    ::cfmakeraw(&settings);
    settings.c_cflag |= CLOCAL | CREAD;
    settings.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
    settings.c_cc[VMIN] = 0;
    settings.c_cc[VTIME] = 0;
    ::cfsetispeed(&settings, B115200);
    ::cfsetospeed(&settings, B115200);
    if (::tcsetattr(fd.get(), TCSANOW, &settings) != 0)
      throw RobotError(ErrorCode::LinkLost, describe() + ": tcsetattr failed: " + std::strerror(errno));
    ::tcflush(fd.get(), TCIOFLUSH);
    return fd;
  }

  std::string describe() const override { return "serial " + device_; }

 private:
  std::string device_;
};

}  // namespace

std::unique_ptr<Transport> make_tcp_transport(const std::string& host_port) {
  return std::make_unique<TcpTransport>(host_port);
}
std::unique_ptr<Transport> make_serial_transport(const std::string& device) {
  return std::make_unique<SerialTransport>(device);
}

}  // namespace visatec::robot
