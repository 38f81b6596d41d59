#include "tests/server/raw_socket.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace kenning::testing {

RawSocket::RawSocket(int port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd_ < 0) return;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) Close();
}

RawSocket::~RawSocket() { Close(); }

void RawSocket::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool RawSocket::Send(const std::string& bytes) {
  size_t sent = 0;
  while (fd_ >= 0 && sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<size_t>(n);
  }
  return fd_ >= 0;
}

bool RawSocket::ReadSome(int timeout_ms) {
  if (fd_ < 0 || closed_) return false;
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return false;
  char buf[4096];
  const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
  if (n <= 0) {
    closed_ = true;  // end of stream, or a reset
    return false;
  }
  buffer_.append(buf, static_cast<size_t>(n));
  return true;
}

std::string RawSocket::ReadUntilClosed(int timeout_ms) {
  while (ReadSome(timeout_ms)) {
  }
  std::string out;
  out.swap(buffer_);
  return out;
}

namespace {

// The length of the first whole response in `b`, or 0 while it is partial.
size_t WholeResponse(const std::string& b) {
  const size_t head = b.find("\r\n\r\n");
  if (head == std::string::npos) return 0;
  std::string headers = b.substr(0, head);
  for (char& c : headers) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const size_t cl = headers.find("\r\ncontent-length:");
  if (cl != std::string::npos) {
    const size_t length = std::strtoul(headers.c_str() + cl + 17, nullptr, 10);
    return b.size() >= head + 4 + length ? head + 4 + length : 0;
  }
  if (headers.find("\r\ntransfer-encoding: chunked") != std::string::npos) {
    const size_t end = b.find("\r\n0\r\n\r\n", head);
    return end == std::string::npos ? 0 : end + 7;
  }
  return head + 4;
}

}  // namespace

std::string RawSocket::ReadResponse(int timeout_ms) {
  while (WholeResponse(buffer_) == 0 && ReadSome(timeout_ms)) {
  }
  const size_t n = WholeResponse(buffer_);
  std::string out = n ? buffer_.substr(0, n) : buffer_;
  buffer_.erase(0, n ? n : buffer_.size());
  return out;
}

int CountResponses(const std::string& bytes) {
  int count = 0;
  for (size_t at = 0; (at = bytes.find("HTTP/1.", at)) != std::string::npos; ++at) {
    if (at == 0 || bytes[at - 1] == '\n') ++count;
  }
  return count;
}

int FirstStatus(const std::string& bytes) {
  if (bytes.rfind("HTTP/1.", 0) != 0 || bytes.size() < 12) return 0;
  return std::atoi(bytes.c_str() + 9);
}

}  // namespace kenning::testing
