#ifndef KENNING_TESTS_SERVER_RAW_SOCKET_H_
#define KENNING_TESTS_SERVER_RAW_SOCKET_H_

#include <string>

namespace kenning::testing {

//! One TCP connection to 127.0.0.1:port that sends and reads raw bytes, for
//! tests of HTTP framing that no HTTP client library would produce.
class RawSocket {
 public:
  explicit RawSocket(int port);
  ~RawSocket();
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  bool connected() const { return fd_ >= 0; }
  //! Sends all of `bytes`; false when the peer has gone.
  bool Send(const std::string& bytes);
  //! Reads until the peer closes the connection or `timeout_ms` passes
  //! without a byte; returns what arrived. `closed()` tells which.
  std::string ReadUntilClosed(int timeout_ms);
  //! Reads until one whole response (headers and a Content-Length or chunked
  //! body) has arrived, the peer closes, or `timeout_ms` passes.
  std::string ReadResponse(int timeout_ms);
  //! True once a read saw the end of the stream or a reset.
  bool closed() const { return closed_; }
  void Close();

 private:
  // Reads what is there within timeout_ms into buffer_; false on end/timeout.
  bool ReadSome(int timeout_ms);
  int fd_ = -1;
  bool closed_ = false;
  std::string buffer_;
};

//! Status lines ("HTTP/1.1 NNN") at the start of a line in `bytes`: the
//! number of responses a connection carried.
int CountResponses(const std::string& bytes);
//! The status of the first response in `bytes`, 0 when there is none.
int FirstStatus(const std::string& bytes);

}  // namespace kenning::testing

#endif  // KENNING_TESTS_SERVER_RAW_SOCKET_H_
